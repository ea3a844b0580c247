// Internal to the projective stage (not installed): the space conditioning shared by the resection
// DLT and projective bundle adjustment (defined in multi_view.cc); the image one is
// base/homogeneous.h's TryHartleyNormalization.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "stratview/base/types.h"

namespace stratview::projective_internal {

// The whitening of unit-norm homogeneous space points (a projective change of frame, for points
// that may lie at or across a frame's plane at infinity): W = (Σ X Xᵀ / n)^(−1/2) and its inverse,
// the eigenvalues of Σ X Xᵀ / n (ascending) raised to at least floor · the largest first.
struct SpaceWhitening {
  Eigen::Matrix4d W, W_inverse;
  Eigen::Vector4d eigenvalues;  // before the floor
};
SpaceWhitening WhitenPoints(const Vector4dList& unit_points, double floor);

}  // namespace stratview::projective_internal
