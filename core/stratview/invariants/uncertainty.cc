#include "stratview/invariants/uncertainty.h"

#include <algorithm>
#include <cmath>

#include "stratview/base/check.h"

namespace stratview {

Eigen::MatrixXd NumericJacobian(const FlatFunction& f, const Eigen::VectorXd& x) {
  CheckFinite(x, "input");
  const Eigen::VectorXd y0 = f(x);
  CheckFinite(y0, "invariant value");
  const double scale = std::max(1e-300, x.cwiseAbs().mean());
  Eigen::MatrixXd J(y0.size(), x.size());
  Eigen::VectorXd xp = x;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double h = 1e-6 * std::max(std::abs(x(i)), scale);
    xp(i) = x(i) + h;
    const Eigen::VectorXd yp = f(xp);
    xp(i) = x(i) - h;
    const Eigen::VectorXd ym = f(xp);
    xp(i) = x(i);
    STRATVIEW_CHECK(yp.allFinite() && ym.allFinite(),
                    "the invariant is not differentiable at this input (coordinate " << i << ")");
    J.col(i) = (yp - ym) / (2.0 * h);
  }
  return J;
}

Uncertain PropagateCovariance(const FlatFunction& f, const Eigen::VectorXd& x,
                              const Eigen::MatrixXd& input_covariance) {
  STRATVIEW_CHECK(input_covariance.rows() == x.size() && input_covariance.cols() == x.size(),
                  "input covariance must be " << x.size() << "×" << x.size() << ", got "
                                              << input_covariance.rows() << "×"
                                              << input_covariance.cols());
  CheckFinite(input_covariance, "input covariance");
  STRATVIEW_CHECK((input_covariance - input_covariance.transpose()).norm() <=
                      1e-9 * std::max(1.0, input_covariance.norm()),
                  "input covariance must be symmetric");
  Uncertain u;
  u.value = f(x);
  CheckFinite(u.value, "invariant value");
  const Eigen::MatrixXd J = NumericJacobian(f, x);
  u.covariance = J * input_covariance * J.transpose();
  u.covariance = 0.5 * (u.covariance + u.covariance.transpose()).eval();
  return u;
}

Eigen::MatrixXd IsotropicCovariance(int n, double sigma) {
  STRATVIEW_CHECK(n > 0, "covariance size must be positive");
  STRATVIEW_CHECK(std::isfinite(sigma) && sigma >= 0.0,
                  "sigma must be finite and ≥ 0, got " << sigma);
  return Eigen::MatrixXd::Identity(n, n) * sigma * sigma;
}

}  // namespace stratview
