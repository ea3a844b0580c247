// Explicit instantiations declared in decompositions.h.
#include <Eigen/Dense>

#include "stratview/base/types.h"

template class Eigen::JacobiSVD<Eigen::Matrix2d>;
template class Eigen::JacobiSVD<Eigen::Matrix3d>;
template class Eigen::JacobiSVD<Eigen::Matrix4d>;
template class Eigen::JacobiSVD<stratview::Matrix3x4d>;
template class Eigen::JacobiSVD<Eigen::Matrix<double, 9, 9>>;
