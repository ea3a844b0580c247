// Internal to the projective stage (not installed): the conditioning transforms shared by the
// resection DLT and projective bundle adjustment (defined in multi_view.cc).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "stratview/base/types.h"

namespace stratview::projective_internal {

// Hartley's similarity of pixel points: centroid to the origin, mean distance √2;
// nullopt when the points coincide.
std::optional<Eigen::Matrix3d> ImageNormalization(const std::vector<Eigen::Vector2d>& x);

// The whitening of unit-norm homogeneous space points (a projective change of frame, for points
// that may lie at or across a frame's plane at infinity): W = (Σ X Xᵀ / n)^(−1/2) and its inverse,
// the eigenvalues of Σ X Xᵀ / n (ascending) raised to at least floor · the largest first.
struct SpaceWhitening {
  Eigen::Matrix4d W, W_inverse;
  Eigen::Vector4d eigenvalues;  // before the floor
};
SpaceWhitening WhitenPoints(const Vector4dList& unit_points, double floor);

}  // namespace stratview::projective_internal
