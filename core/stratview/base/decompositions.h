// The dense decompositions stratview uses, compiled once — explicitly instantiated in
// base/decompositions_*.cc — instead of in every file that uses them: one Eigen SVD costs ≈ 8 s of
// compilation at -O3 and ≈ 25 s under the sanitizers per translation unit. Include this header
// wherever one of these types is used. Other sizes are instantiated where they are used, as
// usual: prefer Eigen::MatrixXd for a size used once and off the hot paths.
#pragma once

#include <Eigen/Dense>

#include "stratview/base/types.h"

// decompositions_svd.cc
extern template class Eigen::JacobiSVD<Eigen::MatrixXd>;
extern template class Eigen::JacobiSVD<Eigen::MatrixXcd>;
// decompositions_svd_fixed.cc
extern template class Eigen::JacobiSVD<Eigen::Matrix2d>;
extern template class Eigen::JacobiSVD<Eigen::Matrix3d>;
extern template class Eigen::JacobiSVD<Eigen::Matrix4d>;
extern template class Eigen::JacobiSVD<stratview::Matrix3x4d>;
extern template class Eigen::JacobiSVD<Eigen::Matrix<double, 9, 9>>;
// decompositions_other.cc
extern template class Eigen::EigenSolver<Eigen::Matrix3d>;
extern template class Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>;
extern template class Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>;
extern template class Eigen::ColPivHouseholderQR<Eigen::MatrixXd>;
extern template class Eigen::HouseholderQR<Eigen::MatrixXd>;
extern template class Eigen::FullPivLU<Eigen::Matrix4d>;
