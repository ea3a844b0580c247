#include "stratview/projective/bundle_adjustment.h"

#include <ceres/ceres.h>
#include <ceres/manifold.h>

#include <cmath>

#include "stratview/base/ceres_solver.h"
#include "stratview/base/check.h"
#include "stratview/base/decompositions.h"
#include "stratview/base/homogeneous.h"
#include "stratview/base/quiet_ceres.h"
#include "stratview/camera/camera.h"
#include "stratview/projective/normalization.h"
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

// A camera P_j (unit norm, column-major ℝ¹²) that also takes up the projective gauge left by a
// fixed first camera P_1 with centre C_1: {H : P_1 H ∼ P_1} = {λI + C_1 aᵀ} moves P_j along
// P_j (the sphere's normal) and along e eₖᵀ (k = 0…3), e = P_j C_1 the epipole. The tangent
// space is the 7-dimensional orthogonal complement of those five directions at the start,
// so Levenberg–Marquardt meets a non-singular JᵀJ instead of creeping along the gauge.
// Plus(x, δ) = (x + Bδ)/‖x + Bδ‖.
class GaugeFixedCameraManifold final : public ceres::Manifold {
 public:
  GaugeFixedCameraManifold(const Matrix3x4d& P, const Eigen::Vector4d& C1) {
    Eigen::Matrix<double, 12, 5> N;
    N.col(0) = Eigen::Map<const Eigen::Matrix<double, 12, 1>>(P.data());
    const Eigen::Vector3d e = P * C1;
    for (int k = 0; k < 4; ++k) {
      Matrix3x4d D = Matrix3x4d::Zero();
      D.col(k) = e;
      N.col(1 + k) = Eigen::Map<const Eigen::Matrix<double, 12, 1>>(D.data());
    }
    // The complement: the last 7 left singular vectors of N (full U of a 12 × 5 matrix).
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Eigen::MatrixXd(N), Eigen::ComputeFullU);
    B_ = svd.matrixU().rightCols<7>();
  }
  int AmbientSize() const override { return 12; }
  int TangentSize() const override { return 7; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override {
    const Eigen::Map<const Eigen::Matrix<double, 12, 1>> X(x);
    const Eigen::Matrix<double, 12, 1> y = X + B_ * Eigen::Map<const Vec7>(delta);
    Eigen::Map<Eigen::Matrix<double, 12, 1>> out(x_plus_delta);
    out = y / y.norm();
    return true;
  }
  bool PlusJacobian(const double* x, double* jacobian) const override {
    const Eigen::Map<const Eigen::Matrix<double, 12, 1>> X(x);
    const double n = X.norm();
    const Eigen::Matrix<double, 12, 1> u = X / n;
    Eigen::Map<Eigen::Matrix<double, 12, 7, Eigen::RowMajor>> J(jacobian);
    J = (B_ - u * (u.transpose() * B_)) / n;
    return true;
  }
  bool Minus(const double* y, const double* x, double* y_minus_x) const override {
    const Eigen::Map<const Eigen::Matrix<double, 12, 1>> X(x), Y(y);
    // y ∼ x + Bδ: δ = Bᵀ(y s − x) with s chosen so that y s − x ⊥ x.
    const double s = X.squaredNorm() / X.dot(Y);
    Eigen::Map<Vec7> out(y_minus_x);
    out = B_.transpose() * (Y * s - X);
    return true;
  }
  bool MinusJacobian(const double* x, double* jacobian) const override {
    const Eigen::Map<const Eigen::Matrix<double, 12, 1>> X(x);
    Eigen::Map<Eigen::Matrix<double, 7, 12, Eigen::RowMajor>> J(jacobian);
    J = B_.transpose() * X.norm();
    return true;
  }

 private:
  using Vec7 = Eigen::Matrix<double, 7, 1>;
  Eigen::Matrix<double, 12, 7> B_;
};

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
  CheckPositive(initial_trust_region_radius, "initial_trust_region_radius");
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

  // Solved in normalised image coordinates x′ = s (x − c) (centroid c, mean distance √2, one
  // scale for both axes: the same minimiser, the cost scaled by s²) with cameras T P: in pixels
  // the camera entries span six orders of magnitude and Levenberg–Marquardt creeps.
  std::vector<Eigen::Vector2d> pixels;
  pixels.reserve(observations.size());
  for (const auto& o : observations) pixels.push_back(o.x);
  const Eigen::Matrix3d T = TryHartleyNormalization(pixels).value_or(Eigen::Matrix3d::Identity());
  const double scale = T(0, 0);
  // And in a whitened space frame X′ = W X (Σ X′X′ᵀ ∝ I for the unit points), cameras P W⁻¹: an
  // arbitrary projective frame can squeeze the points towards a plane.
  const projective_internal::SpaceWhitening wh = projective_internal::WhitenPoints(r.points, 1e-12);
  const Eigen::Matrix4d &W = wh.W, &Wi = wh.W_inverse;
  for (auto& X : r.points) X = W * X, X /= X.norm();
  for (auto& P : r.cameras) P = T * P * Wi, P /= P.norm();

  ceres::Problem problem;
  for (const auto& o : observations) {
    problem.AddResidualBlock(
        new ProjectiveReprojectionAnalytic((T * o.x.homogeneous()).head<2>()),
        options.huber_delta > 0.0 ? new ceres::HuberLoss(scale * options.huber_delta) : nullptr,
        r.cameras[o.camera].data(), r.points[o.point].data());
  }
  // With the first camera the only fixed one, the camera seen most often besides it (its centre
  // distinct from the first's) also fixes the remaining gauge.
  int gauge = -1;
  if (options.fix_first_camera && options.constant_cameras.empty()) {
    const Eigen::Vector4d C1 = OpticalCenterHomogeneous(r.cameras[0]);
    for (size_t c = 1; c < cameras.size(); ++c)
      if ((r.cameras[c] * C1).norm() > 1e-6 * C1.norm() &&
          (gauge < 0 || per_camera[c] > per_camera[gauge]))
        gauge = static_cast<int>(c);
    if (gauge > 0)
      problem.SetManifold(r.cameras[gauge].data(),
                          new GaugeFixedCameraManifold(r.cameras[gauge], C1));
  }
  for (size_t c = 0; c < r.cameras.size(); ++c)
    if (static_cast<int>(c) != gauge)
      problem.SetManifold(r.cameras[c].data(), new ceres::SphereManifold<12>());
  for (auto& X : r.points) problem.SetManifold(X.data(), new ceres::SphereManifold<4>());
  if (options.fix_first_camera) problem.SetParameterBlockConstant(r.cameras[0].data());
  for (int c : options.constant_cameras) problem.SetParameterBlockConstant(r.cameras[c].data());
  ceres::Solver::Options so;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = options.function_tolerance;
  so.initial_trust_region_radius = options.initial_trust_region_radius;
  ChooseSchurSolver(static_cast<int>(cameras.size()), options.dense_schur_max_cameras, &so);
  so.logging_type = ceres::SILENT;
  so.num_threads = CeresThreads(options.num_threads, static_cast<int>(observations.size()));
  ceres::Solver::Summary summary;
  {
    // A gauge left free (no second camera with a distinct centre) makes JᵀJ singular;
    // Levenberg–Marquardt recovers from the Cholesky failures by raising its damping, but Ceres
    // reports each one as a glog WARNING. Silence those during the solve only.
    const ScopedQuietCeresLog quiet;
    ceres::Solve(so, &problem, &summary);
  }
  r.iterations = static_cast<int>(summary.iterations.size());
  const Eigen::Matrix3d Ti = T.inverse();
  for (auto& P : r.cameras) P = Ti * P * W, P /= P.norm();
  for (auto& X : r.points) X = Wi * X, X /= X.norm();
  r.final_rms = Rms(r.cameras, r.points, observations);
  STRATVIEW_CHECK(std::isfinite(r.final_rms), "bundle adjustment diverged");
  return r;
}

}  // namespace stratview
