#include "stratview/invariants/uncertainty.h"

#include <algorithm>
#include <cmath>

#include "stratview/base/check.h"

namespace stratview {

namespace {

// ∂f/∂x at x by central differences; none if f is not finite at x or near it (failing names the
// coordinate whose step left f's domain, -1 for x itself).
std::optional<Eigen::MatrixXd> CentralDifferences(const FlatFunction& f, const Eigen::VectorXd& x,
                                                  Eigen::Index* failing,
                                                  Eigen::VectorXd* value = nullptr) {
  const Eigen::VectorXd y0 = f(x);
  if (value) *value = y0;
  *failing = -1;
  if (!y0.allFinite()) return std::nullopt;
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
    if (!(yp.allFinite() && ym.allFinite())) {
      *failing = i;
      return std::nullopt;
    }
    J.col(i) = (yp - ym) / (2.0 * h);
  }
  return J;
}

void CheckInputCovariance(const Eigen::VectorXd& x, const Eigen::MatrixXd& input_covariance) {
  CheckFinite(x, "input");
  STRATVIEW_CHECK(input_covariance.rows() == x.size() && input_covariance.cols() == x.size(),
                  "input covariance must be " << x.size() << "×" << x.size() << ", got "
                                              << input_covariance.rows() << "×"
                                              << input_covariance.cols());
  CheckFinite(input_covariance, "input covariance");
  STRATVIEW_CHECK((input_covariance - input_covariance.transpose()).norm() <=
                      1e-9 * std::max(1.0, input_covariance.norm()),
                  "input covariance must be symmetric");
}

Uncertain Propagated(Eigen::VectorXd value, const Eigen::MatrixXd& J, const Eigen::MatrixXd& cov) {
  Uncertain u;
  u.value = std::move(value);
  u.covariance = J * cov * J.transpose();
  u.covariance = 0.5 * (u.covariance + u.covariance.transpose()).eval();
  return u;
}

// CentralDifferences, throwing where f is not finite at x or near it.
Eigen::MatrixXd CheckedJacobian(const FlatFunction& f, const Eigen::VectorXd& x,
                                Eigen::VectorXd* value = nullptr) {
  Eigen::Index failing = -1;
  std::optional<Eigen::MatrixXd> J = CentralDifferences(f, x, &failing, value);
  STRATVIEW_CHECK(failing >= 0 || J, "invariant value contains NaN or Inf");
  STRATVIEW_CHECK(J.has_value(), "the invariant is not differentiable at this input (coordinate "
                                     << failing << ")");
  return *std::move(J);
}

}  // namespace

Eigen::MatrixXd NumericJacobian(const FlatFunction& f, const Eigen::VectorXd& x) {
  CheckFinite(x, "input");
  return CheckedJacobian(f, x);
}

std::optional<Uncertain> TryPropagateCovariance(const FlatFunction& f, const Eigen::VectorXd& x,
                                                const Eigen::MatrixXd& input_covariance) {
  CheckInputCovariance(x, input_covariance);
  Eigen::Index failing = -1;
  Eigen::VectorXd value;
  const std::optional<Eigen::MatrixXd> J = CentralDifferences(f, x, &failing, &value);
  if (!J) return std::nullopt;
  return Propagated(std::move(value), *J, input_covariance);
}

Uncertain PropagateCovariance(const FlatFunction& f, const Eigen::VectorXd& x,
                              const Eigen::MatrixXd& input_covariance) {
  CheckInputCovariance(x, input_covariance);
  Eigen::VectorXd value;
  const Eigen::MatrixXd J = CheckedJacobian(f, x, &value);
  return Propagated(std::move(value), J, input_covariance);
}

Eigen::MatrixXd IsotropicCovariance(int n, double sigma) {
  STRATVIEW_CHECK(n > 0, "covariance size must be positive");
  STRATVIEW_CHECK(std::isfinite(sigma) && sigma >= 0.0,
                  "sigma must be finite and ≥ 0, got " << sigma);
  return Eigen::MatrixXd::Identity(n, n) * sigma * sigma;
}

}  // namespace stratview
