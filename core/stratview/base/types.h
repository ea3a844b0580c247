// Fixed-size Eigen types used across stratview.
// Convention: a camera is a 3×4 matrix P̃ = [P | p] mapping homogeneous world points X (4-vectors)
// to homogeneous image points x = P̃ X (seed 000 eq. 2–3). Points in images are homogeneous
// 3-vectors; pixel coordinates are (x/w, y/w).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products, hnormalized
#include <vector>

namespace stratview {

using Matrix3x4d = Eigen::Matrix<double, 3, 4>;
using Matrix34dList = std::vector<Matrix3x4d>;
using Vector2dList = std::vector<Eigen::Vector2d>;
using Vector3dList = std::vector<Eigen::Vector3d>;
using Vector4dList = std::vector<Eigen::Vector4d>;

}  // namespace stratview
