#include "stratview/metric/dual_quadric.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "stratview/base/check.h"
#include "stratview/base/decompositions.h"
#include "stratview/camera/camera.h"

namespace stratview {

namespace {

// Symmetric 4×4 ↔ 10-vector (upper triangle, row by row).
Eigen::Matrix4d FromVec10(const Eigen::Matrix<double, 10, 1>& q) {
  Eigen::Matrix4d Q;
  int k = 0;
  for (int r = 0; r < 4; ++r)
    for (int c = r; c < 4; ++c) Q(r, c) = Q(c, r) = q(k++);
  return Q;
}

// Row of coefficients of (P Q Pᵀ)(a, b) in the 10 entries of Q.
Eigen::Matrix<double, 1, 10> Row(const Matrix3x4d& P, int a, int b) {
  Eigen::Matrix<double, 1, 10> row;
  int k = 0;
  for (int r = 0; r < 4; ++r)
    for (int c = r; c < 4; ++c) {
      row(k++) = r == c ? P(a, r) * P(b, r) : P(a, r) * P(b, c) + P(a, c) * P(b, r);
    }
  return row;
}

}  // namespace

void DualQuadricOptions::Check(int num_views) const {
  STRATVIEW_CHECK(!principal_points.empty(),
                  "the dual quadric needs the principal point(s) (e.g. the image centres)");
  STRATVIEW_CHECK(
      principal_points.size() == 1 || static_cast<int>(principal_points.size()) == num_views,
      "give one principal point or one per view (" << num_views << "), got "
                                                   << principal_points.size());
  for (const auto& p : principal_points) CheckFinite(p, "principal point");
  STRATVIEW_CHECK(std::isfinite(scale), "scale must be finite");
  STRATVIEW_CHECK(std::isfinite(focal_prior_weight) && focal_prior_weight >= 0.0,
                  "focal_prior_weight must be ≥ 0");
  STRATVIEW_CHECK(reweight_iterations >= 0, "reweight_iterations must be ≥ 0");
}

DualQuadricResult SelfCalibrateDualQuadric(const Matrix34dList& Ps,
                                           const DualQuadricOptions& options) {
  const int n = static_cast<int>(Ps.size());
  options.Check(n);
  for (const auto& P : Ps) CheckFiniteCamera(P, "camera");
  const int per_view = 3 + (options.square_pixels ? 1 : 0);
  DualQuadricResult out;
  if (n * per_view < 9) {
    out.outcome = DualQuadricOutcome::kTooFewViews;
    out.status = "too few views: the dual quadric needs ≥ 9 constraints, " +
                 std::to_string(n * per_view) + " available";
    return out;
  }
  const Eigen::Vector2d p0 = options.principal_points[0];
  const double s = options.scale > 0.0 ? options.scale : std::max(1.0, p0.cwiseAbs().sum());
  Matrix34dList Pn;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d pp =
        options.principal_points.size() == 1 ? p0 : options.principal_points[i];
    Eigen::Matrix3d N;
    N << 1.0 / s, 0.0, -pp.x() / s, 0.0, 1.0 / s, -pp.y() / s, 0.0, 0.0, 1.0;
    const Matrix3x4d P = N * Ps[i];
    Pn.push_back(P / P.norm());
  }
  std::vector<double> w(n, 1.0);
  Eigen::Matrix<double, 10, 1> q;
  Eigen::MatrixXd M;
  for (int it = 0; it <= options.reweight_iterations; ++it) {
    const int prior = options.focal_prior_weight > 0.0 ? 1 : 0;
    M.resize(n * (per_view + prior), 10);
    int r = 0;
    for (int i = 0; i < n; ++i) {
      M.row(r++) = w[i] * Row(Pn[i], 0, 1);
      M.row(r++) = w[i] * Row(Pn[i], 0, 2);
      M.row(r++) = w[i] * Row(Pn[i], 1, 2);
      if (options.square_pixels) M.row(r++) = w[i] * (Row(Pn[i], 0, 0) - Row(Pn[i], 1, 1));
      if (prior)
        M.row(r++) = options.focal_prior_weight * w[i] * (Row(Pn[i], 0, 0) - Row(Pn[i], 2, 2));
    }
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(M, Eigen::ComputeFullV);
    q = svd.matrixV().col(9);
    const Eigen::VectorXd sv = svd.singularValues();
    out.condition = sv(8) > 0.0 ? sv(0) / sv(8) : std::numeric_limits<double>::infinity();
    const Eigen::Matrix4d Q = FromVec10(q);
    for (int i = 0; i < n; ++i) {
      const double nu = (Pn[i] * Q * Pn[i].transpose())(2, 2);
      w[i] = std::abs(nu) > 1e-12 ? 1.0 / std::abs(nu) : 1.0;
    }
  }
  Eigen::Matrix4d Q = FromVec10(q);
  out.residual = (M * q).norm() / std::sqrt(static_cast<double>(M.rows()));
  // Nearest rank-3 PSD: the sign of Q* is free; the plane at infinity is the eigenvector of the
  // eigenvalue of least magnitude, the other three must share one sign.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(Q);
  Eigen::Vector4d ev = es.eigenvalues();
  Eigen::Matrix4d U = es.eigenvectors();
  std::array<int, 4> idx = {0, 1, 2, 3};
  std::sort(idx.begin(), idx.end(),
            [&](int a, int b) { return std::abs(ev(a)) > std::abs(ev(b)); });
  for (int k = 0; k < 4; ++k) out.eigenvalues(k) = ev(idx[k]);
  const double sign = (out.eigenvalues.head<3>().sum() >= 0.0) ? 1.0 : -1.0;
  out.eigenvalues *= sign;
  bool clipped = false;
  if (!(out.eigenvalues.head<3>().minCoeff() > 0.0)) {
    if (!options.clip_eigenvalues || !(out.eigenvalues(0) > 0.0)) {
      out.outcome = DualQuadricOutcome::kDegenerate;
      out.status =
          "degenerate: the dual quadric is not positive semi-definite of rank 3 "
          "(eigenvalues of mixed sign; the constraints do not fit this camera model or "
          "the motion is critical)";
      return out;
    }
    for (int k = 1; k < 3; ++k)
      out.eigenvalues(k) = std::max(out.eigenvalues(k), 1e-6 * out.eigenvalues(0));
    clipped = true;
  }
  Eigen::Matrix4d H;
  for (int k = 0; k < 3; ++k) H.col(k) = std::sqrt(out.eigenvalues(k)) * U.col(idx[k]);
  H.col(3) = U.col(idx[3]);
  out.plane_at_infinity = U.col(idx[3]);
  out.Q = H.leftCols<3>() * H.leftCols<3>().transpose();
  out.Q /= out.Q.norm();
  // Dual-quadric frames are ℋ up to Euclidean similarity; the cameras P_i ℋ are finite iff the
  // centres do not lie on the plane at infinity.
  out.H = H;
  for (int i = 0; i < n; ++i) {
    const Matrix3x4d C = Ps[i] * H;
    if (!IsFiniteCamera(C)) {
      out.outcome = DualQuadricOutcome::kDegenerate;
      out.status = "degenerate: an optical centre lies on the recovered plane at infinity";
      out.cameras.clear();
      out.A.clear();
      return out;
    }
    out.cameras.push_back(C);
    out.A.push_back(DecomposeCamera(C).A);
  }
  out.outcome = clipped ? DualQuadricOutcome::kApproximate : DualQuadricOutcome::kOk;
  out.status = clipped ? "approximate: eigenvalues of mixed sign clipped (noisy data; an "
                         "initialisation only)"
                       : "ok";
  return out;
}

}  // namespace stratview
