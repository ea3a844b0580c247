// The residuals of the metric bundle adjustment (bundle_adjustment.cc; internal, not installed).
// Intrinsics block: [f = α_u, aspect = α_v/α_u, u0, v0, γ]; distortion block [k1, k2, p1, p2]
// (camera/distortion.h); pose block [angle-axis ω of R, t] (world → camera); pixel residuals
// x̂ − x with x̂ = A · distort(π(R X + t)).
#pragma once

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Core>

#include "stratview/camera/distortion.h"

namespace stratview {

// With lens distortion (autodiff).
struct MetricReprojectionCost {
  explicit MetricReprojectionCost(const Eigen::Vector2d& x) : x_(x) {}
  template <typename T>
  bool operator()(const T* K, const T* dist, const T* pose, const T* X, T* r) const {
    T p[3];
    ceres::AngleAxisRotatePoint(pose, X, p);
    p[0] += pose[3];
    p[1] += pose[4];
    p[2] += pose[5];
    T u, v;
    Distort(dist, p[0] / p[2], p[1] / p[2], &u, &v);
    r[0] = K[0] * u + K[4] * v + K[2] - T(x_(0));
    r[1] = K[1] * K[0] * v + K[3] - T(x_(1));
    return true;
  }
  static ceres::CostFunction* Create(const Eigen::Vector2d& x) {
    return new ceres::AutoDiffCostFunction<MetricReprojectionCost, 2, 5, 4, 6, 3>(
        new MetricReprojectionCost(x));
  }
  Eigen::Vector2d x_;
};

// The same without lens distortion (a pinhole camera model): three fewer derivative
// dimensions per residual and no distortion block in the Schur complement.
struct PinholeReprojectionCost {
  explicit PinholeReprojectionCost(const Eigen::Vector2d& x) : x_(x) {}
  template <typename T>
  bool operator()(const T* K, const T* pose, const T* X, T* r) const {
    T p[3];
    ceres::AngleAxisRotatePoint(pose, X, p);
    p[0] += pose[3];
    p[1] += pose[4];
    p[2] += pose[5];
    const T u = p[0] / p[2], v = p[1] / p[2];
    r[0] = K[0] * u + K[4] * v + K[2] - T(x_(0));
    r[1] = K[1] * K[0] * v + K[3] - T(x_(1));
    return true;
  }
  static ceres::CostFunction* Create(const Eigen::Vector2d& x) {
    return new ceres::AutoDiffCostFunction<PinholeReprojectionCost, 2, 5, 6, 3>(
        new PinholeReprojectionCost(x));
  }
  Eigen::Vector2d x_;
};

// Soft focal prior: weight · (f − f0).
struct FocalPriorCost {
  FocalPriorCost(double f0, double weight) : f0_(f0), weight_(weight) {}
  template <typename T>
  bool operator()(const T* K, T* r) const {
    r[0] = T(weight_) * (K[0] - T(f0_));
    return true;
  }
  static ceres::CostFunction* Create(double f0, double weight) {
    return new ceres::AutoDiffCostFunction<FocalPriorCost, 1, 5>(new FocalPriorCost(f0, weight));
  }
  double f0_, weight_;
};

// PinholeReprojectionCost with analytic derivatives (its autodiff form is the reference of the
// tests): ∂x̂/∂p from the projection, ∂p/∂X = R, ∂p/∂t = I and ∂p/∂ω = −R [X]ₓ J_r(ω) with the
// right Jacobian of SO(3), J_r(ω) = I − (1 − cos θ)/θ² [ω]ₓ + (θ − sin θ)/θ³ [ω]ₓ², θ = ‖ω‖.
class PinholeReprojectionAnalytic : public ceres::SizedCostFunction<2, 5, 6, 3> {
 public:
  explicit PinholeReprojectionAnalytic(const Eigen::Vector2d& x) : x_(x) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Eigen::Vector2d x_;
};

// MetricReprojectionCost with analytic derivatives: as the pinhole one, with ∂x̂/∂p through the
// distortion's 2×2 Jacobian (camera/distortion.h) and the block of (k1, k2, p1, p2).
class MetricReprojectionAnalytic : public ceres::SizedCostFunction<2, 5, 4, 6, 3> {
 public:
  explicit MetricReprojectionAnalytic(const Eigen::Vector2d& x) : x_(x) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Eigen::Vector2d x_;
};

}  // namespace stratview
