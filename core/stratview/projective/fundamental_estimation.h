// Estimating F from point correspondences (seed 001 §4; Hartley's normalised 8-point algorithm).
// Convention x2ᵀ F x1 = 0. Points are homogeneous 3-vectors (w ≠ 0).
#pragma once

#include <Eigen/Core>
#include <optional>

#include "stratview/base/types.h"

namespace stratview {

// Normalised 8-point: translate/scale each image's points to centroid 0 and mean distance √2,
// solve the linear system by SVD, enforce rank 2, denormalise. Throws for < 8 points or a
// degenerate configuration (the solution is not unique).
Eigen::Matrix3d FundamentalEightPoint(const Vector3dList& x1, const Vector3dList& x2);
// The same for minimal samples in robust loops: nullopt for a degenerate configuration (the
// points of a view coincide, or the solution is not unique); throws only for bad input.
std::optional<Eigen::Matrix3d> TryFundamentalEightPoint(const Vector3dList& x1,
                                                        const Vector3dList& x2);

// First-order geometric (Sampson) distance of a correspondence to F, in pixels.
double SampsonDistance(const Eigen::Matrix3d& F, const Eigen::Vector3d& x1,
                       const Eigen::Vector3d& x2);
// The same without validation, for robust loops: +∞ where it is undefined (a point at infinity
// or at an epipole) or F is not finite.
double SampsonError(const Eigen::Matrix3d& F, const Eigen::Vector3d& x1, const Eigen::Vector3d& x2);

}  // namespace stratview
