// Explicit instantiations declared in decompositions.h.
#include <Eigen/Dense>

#include "stratview/base/types.h"

template class Eigen::JacobiSVD<Eigen::MatrixXd>;
template class Eigen::JacobiSVD<Eigen::MatrixXcd>;
