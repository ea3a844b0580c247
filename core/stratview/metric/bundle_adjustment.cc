#include "stratview/metric/bundle_adjustment.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <cmath>

#include "stratview/base/check.h"
#include "stratview/base/quiet_ceres.h"
#include "stratview/camera/camera.h"

namespace stratview {

namespace {

// Intrinsics block: [f = α_u, aspect = α_v/α_u, u0, v0, γ].
struct MetricReprojectionCost {
  explicit MetricReprojectionCost(const Eigen::Vector2d& x) : x_(x) {}
  template <typename T>
  bool operator()(const T* K, const T* rot, const T* trans, const T* X, T* r) const {
    T p[3];
    ceres::AngleAxisRotatePoint(rot, X, p);
    p[0] += trans[0];
    p[1] += trans[1];
    p[2] += trans[2];
    const T u = p[0] / p[2], v = p[1] / p[2];
    r[0] = K[0] * u + K[4] * v + K[2] - T(x_(0));
    r[1] = K[1] * K[0] * v + K[3] - T(x_(1));
    return true;
  }
  Eigen::Vector2d x_;
};

double Rms(const MetricBundleResult& r, const std::vector<Observation>& obs) {
  const Matrix34dList P = r.Cameras();
  double sum = 0.0;
  for (const auto& o : obs)
    sum += ((P[o.camera] * r.points[o.point].homogeneous()).hnormalized() - o.x).squaredNorm();
  return std::sqrt(sum / static_cast<double>(obs.size()));
}

}  // namespace

void MetricBundleOptions::Check() const {
  STRATVIEW_CHECK(max_iterations > 0, "max_iterations must be positive");
  STRATVIEW_CHECK(std::isfinite(huber_delta) && huber_delta >= 0.0, "huber_delta must be ≥ 0");
}

Matrix34dList MetricBundleResult::Cameras() const {
  Matrix34dList P;
  for (size_t i = 0; i < R.size(); ++i) P.push_back(ComposeCamera(A[i], R[i], t[i]));
  return P;
}

MetricBundleResult BundleAdjustMetric(const Matrix34dList& cameras, const Vector3dList& points,
                                      const std::vector<Observation>& observations,
                                      const MetricBundleOptions& options) {
  options.Check();
  STRATVIEW_CHECK(!cameras.empty() && !observations.empty(), "no cameras or no observations");
  for (const auto& o : observations) {
    STRATVIEW_CHECK(o.camera >= 0 && o.camera < static_cast<int>(cameras.size()),
                    "observation camera index out of range");
    STRATVIEW_CHECK(o.point >= 0 && o.point < static_cast<int>(points.size()),
                    "observation point index out of range");
    CheckFinite(o.x, "observation");
  }
  for (const auto& X : points) CheckFinite(X, "point");
  MetricBundleResult r;
  const size_t n = cameras.size();
  std::vector<Eigen::Matrix<double, 5, 1>> K(options.shared_intrinsics ? 1 : n);
  std::vector<Eigen::Vector3d> rot(n), trans(n);
  for (size_t i = 0; i < n; ++i) {
    const CameraDecomposition d = DecomposeCamera(cameras[i]);
    r.A.push_back(d.A);
    r.R.push_back(d.R);
    r.t.push_back(d.T);
    ceres::RotationMatrixToAngleAxis(ceres::ColumnMajorAdapter3x3(d.R.data()), rot[i].data());
    trans[i] = d.T;
    if (!options.shared_intrinsics || i == 0)
      K[options.shared_intrinsics ? 0 : i] << d.A(0, 0), d.A(1, 1) / d.A(0, 0), d.A(0, 2), d.A(1, 2),
          d.A(0, 1);
    if (options.square_pixels) K[options.shared_intrinsics ? 0 : i](1) = 1.0;
    if (options.zero_skew) K[options.shared_intrinsics ? 0 : i](4) = 0.0;
  }
  r.points = points;
  for (size_t i = 0; i < n; ++i) {  // the start actually used
    const auto& k = K[options.shared_intrinsics ? 0 : i];
    r.A[i] << k(0), k(4), k(2), 0.0, k(1) * k(0), k(3), 0.0, 0.0, 1.0;
  }
  r.initial_rms = Rms(r, observations);

  ceres::Problem problem;
  ceres::LossFunction* loss = options.huber_delta > 0.0 ? new ceres::HuberLoss(options.huber_delta) : nullptr;
  for (const auto& o : observations) {
    auto* cost = new ceres::AutoDiffCostFunction<MetricReprojectionCost, 2, 5, 3, 3, 3>(
        new MetricReprojectionCost(o.x));
    problem.AddResidualBlock(cost, loss, K[options.shared_intrinsics ? 0 : o.camera].data(),
                             rot[o.camera].data(), trans[o.camera].data(), r.points[o.point].data());
  }
  problem.SetParameterBlockConstant(rot[0].data());
  problem.SetParameterBlockConstant(trans[0].data());
  std::vector<int> fixed;
  if (!options.refine_focal) fixed.push_back(0);
  if (options.square_pixels || !options.refine_aspect) fixed.push_back(1);
  if (!options.refine_principal_point) fixed.insert(fixed.end(), {2, 3});
  if (!options.refine_skew || options.zero_skew) fixed.push_back(4);
  for (auto& k : K) {
    if (!problem.HasParameterBlock(k.data())) continue;
    if (fixed.size() == 5) {
      problem.SetParameterBlockConstant(k.data());
    } else if (!fixed.empty()) {
      problem.SetManifold(k.data(), new ceres::SubsetManifold(5, fixed));
    }
  }
  ceres::Solver::Options so;
  so.max_num_iterations = options.max_iterations;
  so.linear_solver_type = ceres::DENSE_SCHUR;
  so.logging_type = ceres::SILENT;
  so.num_threads = 1;
  ceres::Solver::Summary summary;
  {
    const ScopedQuietCeresLog quiet;  // the scale gauge makes some LM steps fail; they recover
    ceres::Solve(so, &problem, &summary);
  }
  r.iterations = static_cast<int>(summary.iterations.size());
  for (size_t i = 0; i < n; ++i) {
    const auto& k = K[options.shared_intrinsics ? 0 : i];
    Eigen::Matrix3d A;
    A << k(0), k(4), k(2), 0.0, k(1) * k(0), k(3), 0.0, 0.0, 1.0;
    r.A[i] = A;
    ceres::AngleAxisToRotationMatrix(rot[i].data(), ceres::ColumnMajorAdapter3x3(r.R[i].data()));
    r.t[i] = trans[i];
  }
  r.final_rms = Rms(r, observations);
  STRATVIEW_CHECK(std::isfinite(r.final_rms), "metric bundle adjustment diverged");
  return r;
}

}  // namespace stratview
