// First-order uncertainty propagation for invariants: Σ_out = J Σ_in Jᵀ with J the Jacobian of the
// invariant with respect to its flat input vector, by central differences (step 1e-6 of the
// input's scale; truncation error O(h²) ≈ 1e-12 relative, far below any measurement noise).
// The flat input is whatever the caller measures: e.g. the (x, y) pixel coordinates of n points
// stacked point after point, or the 9 entries of a conic (row-major).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <optional>

namespace stratview {

struct Uncertain {
  Eigen::VectorXd value;
  Eigen::MatrixXd covariance;  // value.size() × value.size()
};

using FlatFunction = std::function<Eigen::VectorXd(const Eigen::VectorXd&)>;

// ∂f/∂x at x (rows: outputs, columns: inputs). Throws if f is not finite at x or near it.
Eigen::MatrixXd NumericJacobian(const FlatFunction& f, const Eigen::VectorXd& x);

// f(x) and J Σ Jᵀ. `input_covariance` is x.size() × x.size(), symmetric positive semi-definite.
Uncertain PropagateCovariance(const FlatFunction& f, const Eigen::VectorXd& x,
                              const Eigen::MatrixXd& input_covariance);

// The same for a function that is undefined at some inputs (it returns a non-finite value there):
// none when f is not finite at x or near it (legal but degenerate data); std::invalid_argument only
// for a bad x or covariance.
std::optional<Uncertain> TryPropagateCovariance(const FlatFunction& f, const Eigen::VectorXd& x,
                                                const Eigen::MatrixXd& input_covariance);

// σ² I of size n (isotropic, independent coordinates).
Eigen::MatrixXd IsotropicCovariance(int n, double sigma);

}  // namespace stratview
