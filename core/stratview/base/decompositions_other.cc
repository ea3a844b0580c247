// Explicit instantiations declared in decompositions.h.
#include <Eigen/Dense>

template class Eigen::EigenSolver<Eigen::Matrix3d>;
template class Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>;
template class Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>;
template class Eigen::ColPivHouseholderQR<Eigen::MatrixXd>;
template class Eigen::HouseholderQR<Eigen::MatrixXd>;
template class Eigen::FullPivLU<Eigen::Matrix4d>;
