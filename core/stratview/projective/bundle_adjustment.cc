#include "stratview/projective/bundle_adjustment.h"

#include <ceres/ceres.h>
#include <ceres/manifold.h>

#include <cmath>

#include "stratview/base/ceres_solver.h"
#include "stratview/base/check.h"
#include "stratview/base/quiet_ceres.h"
#include "stratview/camera/camera.h"
#include "stratview/projective/projective_cost.h"

namespace stratview {

namespace {

double Rms(const Matrix34dList& P, const Vector4dList& X, const std::vector<Observation>& obs) {
  double sum = 0.0;
  for (const auto& o : obs) {
    const Eigen::Vector3d p = P[o.camera] * X[o.point];
    sum += (p.hnormalized() - o.x).squaredNorm();
  }
  return std::sqrt(sum / static_cast<double>(obs.size()));
}

}  // namespace

bool ProjectiveReprojectionAnalytic::Evaluate(double const* const* parameters, double* residuals,
                                              double** jacobians) const {
  const Eigen::Map<const Matrix3x4d> P(parameters[0]);  // column-major, as Eigen stores it
  const Eigen::Map<const Eigen::Vector4d> X(parameters[1]);
  const Eigen::Vector3d p = P * X;
  if (!(p.z() != 0.0)) return false;  // the point projects to infinity
  const double iz = 1.0 / p.z(), u = p.x() * iz, v = p.y() * iz;
  residuals[0] = u - x_(0);
  residuals[1] = v - x_(1);
  if (!jacobians) return true;
  Eigen::Matrix<double, 2, 3> dp;  // ∂(u, v)/∂p
  dp << iz, 0.0, -u * iz, 0.0, iz, -v * iz;
  if (jacobians[0]) {
    // ∂p_r/∂P(r, c) = X_c; P(r, c) is parameter r + 3c.
    Eigen::Map<Eigen::Matrix<double, 2, 12, Eigen::RowMajor>> J(jacobians[0]);
    for (int c = 0; c < 4; ++c) J.middleCols<3>(3 * c) = dp * X(c);
  }
  if (jacobians[1]) {
    Eigen::Map<Eigen::Matrix<double, 2, 4, Eigen::RowMajor>> J(jacobians[1]);
    J = dp * P;
  }
  return true;
}

void BundleAdjustmentOptions::Check() const {
  STRATVIEW_CHECK(max_iterations > 0, "max_iterations must be positive");
  CheckPositive(function_tolerance, "function_tolerance");
  STRATVIEW_CHECK(std::isfinite(huber_delta) && huber_delta >= 0.0, "huber_delta must be ≥ 0");
  STRATVIEW_CHECK(num_threads >= 0, "num_threads must be ≥ 0");
  STRATVIEW_CHECK(dense_schur_max_cameras >= 0, "dense_schur_max_cameras must be ≥ 0");
}

BundleAdjustmentResult BundleAdjustProjective(const Matrix34dList& cameras,
                                              const Vector4dList& points,
                                              const std::vector<Observation>& observations,
                                              const BundleAdjustmentOptions& options) {
  options.Check();
  STRATVIEW_CHECK(!observations.empty(), "no observations");
  std::vector<int> per_camera(cameras.size(), 0), per_point(points.size(), 0);
  for (const auto& o : observations) {
    STRATVIEW_CHECK(o.camera >= 0 && o.camera < static_cast<int>(cameras.size()),
                    "observation camera index " << o.camera << " out of range");
    STRATVIEW_CHECK(o.point >= 0 && o.point < static_cast<int>(points.size()),
                    "observation point index " << o.point << " out of range");
    CheckFinite(o.x, "observation");
    ++per_camera[o.camera];
    ++per_point[o.point];
  }
  for (int c : options.constant_cameras)
    STRATVIEW_CHECK(c >= 0 && c < static_cast<int>(cameras.size()),
                    "constant camera index " << c << " out of range");
  for (size_t c = 0; c < cameras.size(); ++c) {
    CheckCameraMatrix(cameras[c], "camera");
    STRATVIEW_CHECK(per_camera[c] > 0, "camera " << c << " has no observations");
  }
  for (size_t p = 0; p < points.size(); ++p) {
    CheckFinite(points[p], "point");
    STRATVIEW_CHECK(points[p].norm() > 0.0, "point " << p << " is the zero vector");
    STRATVIEW_CHECK(per_point[p] > 0, "point " << p << " has no observations");
  }
  BundleAdjustmentResult r;
  r.cameras = cameras;
  r.points = points;
  for (auto& P : r.cameras) P /= P.norm();
  for (auto& X : r.points) X /= X.norm();
  r.initial_rms = Rms(r.cameras, r.points, observations);

  ceres::Problem problem;
  for (const auto& o : observations) {
    problem.AddResidualBlock(
        new ProjectiveReprojectionAnalytic(o.x),
        options.huber_delta > 0.0 ? new ceres::HuberLoss(options.huber_delta) : nullptr,
        r.cameras[o.camera].data(), r.points[o.point].data());
  }
  for (auto& P : r.cameras) problem.SetManifold(P.data(), new ceres::SphereManifold<12>());
  for (auto& X : r.points) problem.SetManifold(X.data(), new ceres::SphereManifold<4>());
  if (options.fix_first_camera) problem.SetParameterBlockConstant(r.cameras[0].data());
  for (int c : options.constant_cameras) problem.SetParameterBlockConstant(r.cameras[c].data());
  ceres::Solver::Options so;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = options.function_tolerance;
  ChooseSchurSolver(static_cast<int>(cameras.size()), options.dense_schur_max_cameras, &so);
  so.logging_type = ceres::SILENT;
  so.num_threads = CeresThreads(options.num_threads, static_cast<int>(observations.size()));
  ceres::Solver::Summary summary;
  {
    // The projective gauge left after fixing the first camera (H = [I 0; aᵀ λ]) makes JᵀJ
    // singular along 4 directions; Levenberg–Marquardt recovers from the resulting Cholesky
    // failures by raising its damping, but Ceres reports each one as a glog WARNING. Silence
    // those during the solve only.
    const ScopedQuietCeresLog quiet;
    ceres::Solve(so, &problem, &summary);
  }
  r.iterations = static_cast<int>(summary.iterations.size());
  r.final_rms = Rms(r.cameras, r.points, observations);
  STRATVIEW_CHECK(std::isfinite(r.final_rms), "bundle adjustment diverged");
  return r;
}

}  // namespace stratview
