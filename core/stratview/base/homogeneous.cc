#include "stratview/base/homogeneous.h"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>

#include "stratview/base/check.h"
#include "stratview/base/decompositions.h"

namespace stratview {

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0.0, -v.z(), v.y(),  //
      v.z(), 0.0, -v.x(),   //
      -v.y(), v.x(), 0.0;
  return s;
}

Eigen::Vector3d Unskew(const Eigen::Matrix3d& m) {
  const Eigen::Matrix3d a = 0.5 * (m - m.transpose());
  return Eigen::Vector3d(a(2, 1), a(0, 2), a(1, 0));
}

Eigen::VectorXd CanonicalSign(const Eigen::VectorXd& v) {
  Eigen::Index i = 0;
  v.cwiseAbs().maxCoeff(&i);
  return v(i) < 0.0 ? Eigen::VectorXd(-v) : v;
}

Eigen::VectorXd NullVector(const Eigen::MatrixXd& m) {
  STRATVIEW_CHECK(m.cols() > 0, "NullVector: empty matrix");
  CheckFinite(m, "NullVector input");
  Eigen::MatrixXd a = m;
  if (a.rows() < a.cols()) {  // pad so that the full V is computed
    a.conservativeResize(a.cols(), Eigen::NoChange);
    a.bottomRows(a.cols() - m.rows()).setZero();
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeFullV);
  return CanonicalSign(svd.matrixV().col(a.cols() - 1));
}

double RelativeErrorUpToScale(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  STRATVIEW_CHECK(a.rows() == b.rows() && a.cols() == b.cols(),
                  "RelativeErrorUpToScale: shape mismatch");
  const double na = a.norm();
  const double nb2 = b.squaredNorm();
  STRATVIEW_CHECK(na > 0.0 && nb2 > 0.0, "RelativeErrorUpToScale: zero matrix");
  const double s = (a.array() * b.array()).sum() / nb2;
  return (a - s * b).norm() / na;
}

double RelativeError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  STRATVIEW_CHECK(a.rows() == b.rows() && a.cols() == b.cols(), "RelativeError: shape mismatch");
  const double n = std::max(a.norm(), b.norm());
  return n == 0.0 ? 0.0 : (a - b).norm() / n;
}

double InverseConditionNumber(const Eigen::MatrixXd& m) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(m);
  const auto& s = svd.singularValues();
  if (s.size() == 0 || s(0) == 0.0) return 0.0;
  return s(s.size() - 1) / s(0);
}

Equilibrated Equilibrate(const Eigen::MatrixXd& m) { return EquilibrateFixed(m); }

double BalancedInverseConditionNumber(const Eigen::MatrixXd& m) {
  return InverseConditionNumber(Equilibrate(m).m);
}

Matrix3x4d TransformCamera(const Matrix3x4d& P, const Eigen::Matrix4d& H) {
  CheckFinite(P, "P");
  CheckFinite(H, "H");
  Eigen::FullPivLU<Eigen::Matrix4d> lu(H);
  STRATVIEW_CHECK(lu.isInvertible() && InverseConditionNumber(H) > 1e-14,
                  "H is singular: a space homography must be invertible");
  return P * lu.inverse();
}

Eigen::Vector4d TransformPoint(const Eigen::Vector4d& X, const Eigen::Matrix4d& H) {
  CheckFinite(X, "X");
  CheckFinite(H, "H");
  return H * X;
}

Eigen::Vector3d Homogenize(const Eigen::Vector2d& x) {
  CheckFinite(x, "image point");
  return Eigen::Vector3d(x.x(), x.y(), 1.0);
}

Eigen::Vector2d Dehomogenize(const Eigen::Vector3d& x) {
  CheckFinite(x, "homogeneous point");
  STRATVIEW_CHECK(std::abs(x.z()) > 1e-300 * x.norm() && x.z() != 0.0,
                  "point at infinity cannot be dehomogenized");
  return x.hnormalized();
}

std::optional<Eigen::Matrix3d> TryHartleyNormalization(const std::vector<Eigen::Vector2d>& x) {
  if (x.empty()) return std::nullopt;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& p : x) c += p;
  c /= static_cast<double>(x.size());
  double d = 0;
  for (const auto& p : x) d += (p - c).norm();
  d /= static_cast<double>(x.size());
  if (!(d > 0)) return std::nullopt;
  const double s = std::sqrt(2.0) / d;
  Eigen::Matrix3d T;
  T << s, 0, -s * c(0), 0, s, -s * c(1), 0, 0, 1;
  return T;
}

Eigen::Matrix3d HartleyNormalization(const Vector3dList& x) {
  STRATVIEW_CHECK(!x.empty(), "no points to normalise");
  std::vector<Eigen::Vector2d> e;
  e.reserve(x.size());
  for (const auto& p : x) {
    CheckFinite(p, "image point");
    STRATVIEW_CHECK(std::abs(p(2)) > 1e-12 * p.norm(), "points must be finite (w ≠ 0)");
    e.push_back(p.hnormalized());
  }
  const std::optional<Eigen::Matrix3d> T = TryHartleyNormalization(e);
  STRATVIEW_CHECK(T.has_value(), "all points coincide");
  return *T;
}

}  // namespace stratview
