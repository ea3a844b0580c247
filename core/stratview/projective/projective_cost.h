// The residual of the projective bundle adjustment (bundle_adjustment.cc; internal, not
// installed): x̂ − x with x̂ the dehomogenised P X, P a 3×4 camera stored column-major (12
// parameters, as Eigen stores Matrix3x4d) and X a homogeneous point (4).
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Core>

#include "stratview/base/types.h"

namespace stratview {

// Automatic differentiation (the reference of the tests).
struct ProjectiveReprojectionCost {
  explicit ProjectiveReprojectionCost(const Eigen::Vector2d& x) : x_(x) {}
  template <typename T>
  bool operator()(const T* P, const T* X, T* residual) const {
    // P stored column-major (Eigen's default for Matrix3x4d).
    T p[3];
    for (int r = 0; r < 3; ++r)
      p[r] = P[r] * X[0] + P[3 + r] * X[1] + P[6 + r] * X[2] + P[9 + r] * X[3];
    residual[0] = p[0] / p[2] - T(x_(0));
    residual[1] = p[1] / p[2] - T(x_(1));
    return true;
  }
  static ceres::CostFunction* Create(const Eigen::Vector2d& x) {
    return new ceres::AutoDiffCostFunction<ProjectiveReprojectionCost, 2, 12, 4>(
        new ProjectiveReprojectionCost(x));
  }
  Eigen::Vector2d x_;
};

// The same with analytic derivatives: ∂x̂/∂p (p = P X) times ∂p/∂P(r, c) = X_c e_r and
// ∂p/∂X = P. Fails (returns false) for a point that projects to infinity.
class ProjectiveReprojectionAnalytic : public ceres::SizedCostFunction<2, 12, 4> {
 public:
  explicit ProjectiveReprojectionAnalytic(const Eigen::Vector2d& x) : x_(x) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Eigen::Vector2d x_;
};

}  // namespace stratview
