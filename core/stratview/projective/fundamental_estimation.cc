#include "stratview/projective/fundamental_estimation.h"

#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <optional>

#include "stratview/base/check.h"
#include "stratview/base/decompositions.h"
#include "stratview/projective/two_view.h"

namespace stratview {

namespace {
// Hartley's normalisation; nullopt when all points coincide (degenerate, not a contract violation).
std::optional<Eigen::Matrix3d> NormalizingTransform(const Vector3dList& x,
                                                    std::vector<Eigen::Vector2d>* out) {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& p : x) {
    CheckFinite(p, "image point");
    STRATVIEW_CHECK(p.z() != 0.0, "points at infinity are not supported");
    out->push_back(p.hnormalized());
    c += out->back();
  }
  c /= static_cast<double>(x.size());
  double d = 0.0;
  for (const auto& p : *out) d += (p - c).norm();
  d /= static_cast<double>(x.size());
  if (!(d > 0.0)) return std::nullopt;
  const double s = std::sqrt(2.0) / d;
  Eigen::Matrix3d T = Eigen::Matrix3d::Identity();
  T(0, 0) = T(1, 1) = s;
  T.topRightCorner<2, 1>() = -s * c;
  return T;
}
}  // namespace

namespace {
// The 8-point solution and σ8/σ1 of its design matrix (0 when the points of a view coincide).
std::optional<Eigen::Matrix3d> EightPoint(const Vector3dList& x1, const Vector3dList& x2,
                                          double* conditioning) {
  STRATVIEW_CHECK(x1.size() == x2.size(), "x1 and x2 have different lengths");
  STRATVIEW_CHECK(x1.size() >= 8,
                  "the 8-point algorithm needs at least 8 correspondences, got " << x1.size());
  *conditioning = 0.0;
  std::vector<Eigen::Vector2d> a, b;
  const std::optional<Eigen::Matrix3d> N1 = NormalizingTransform(x1, &a);
  const std::optional<Eigen::Matrix3d> N2 = NormalizingTransform(x2, &b);
  if (!N1 || !N2) return std::nullopt;
  const Eigen::Matrix3d& T1 = *N1;
  const Eigen::Matrix3d& T2 = *N2;
  const int n = static_cast<int>(x1.size());
  Eigen::MatrixXd A(n, 9);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = T1 * a[i].homogeneous();
    const Eigen::Vector3d q = T2 * b[i].homogeneous();
    // x2ᵀ F x1 = Σ q_r F_rc p_c; F stored row-major in the unknown vector.
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) A(i, 3 * r + c) = q(r) * p(c);
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const auto& s = svd.singularValues();
  *conditioning = s.size() >= 8 && s(0) > 0.0 ? s(7) / s(0) : 0.0;
  if (!(*conditioning > 1e-10)) return std::nullopt;
  const Eigen::Matrix<double, 9, 1> f = svd.matrixV().col(8);
  Eigen::Matrix3d Fn;
  Fn << f(0), f(1), f(2), f(3), f(4), f(5), f(6), f(7), f(8);
  const Eigen::Matrix3d F = T2.transpose() * EnforceRank2(Fn) * T1;
  return F / F.norm();
}
}  // namespace

std::optional<Eigen::Matrix3d> TryFundamentalEightPoint(const Vector3dList& x1,
                                                        const Vector3dList& x2) {
  double c = 0.0;
  return EightPoint(x1, x2, &c);
}

Eigen::Matrix3d FundamentalEightPoint(const Vector3dList& x1, const Vector3dList& x2) {
  double c = 0.0;
  const std::optional<Eigen::Matrix3d> F = EightPoint(x1, x2, &c);
  STRATVIEW_CHECK(F.has_value(),
                  "degenerate configuration for the 8-point algorithm (σ8/σ1 = " << c << ")");
  return *F;
}

double SampsonError(const Eigen::Matrix3d& F, const Eigen::Vector3d& x1,
                    const Eigen::Vector3d& x2) {
  if (x1.z() == 0.0 || x2.z() == 0.0) return std::numeric_limits<double>::infinity();
  const Eigen::Vector3d p = x1 / x1.z(), q = x2 / x2.z();
  const Eigen::Vector3d Fp = F * p, Ftq = F.transpose() * q;
  const double num = q.dot(Fp);
  const double den = Fp.head<2>().squaredNorm() + Ftq.head<2>().squaredNorm();
  const double e = std::abs(num) / std::sqrt(den);
  return den > 0.0 && std::isfinite(e) ? e : std::numeric_limits<double>::infinity();
}

double SampsonDistance(const Eigen::Matrix3d& F, const Eigen::Vector3d& x1,
                       const Eigen::Vector3d& x2) {
  CheckFinite(F, "F");
  STRATVIEW_CHECK(x1.z() != 0.0 && x2.z() != 0.0, "points at infinity are not supported");
  const double e = SampsonError(F, x1, x2);
  STRATVIEW_CHECK(std::isfinite(e), "Sampson distance undefined (point at an epipole)");
  return e;
}

}  // namespace stratview
