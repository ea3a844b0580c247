#include "stratview/invariants/primitives.h"

#include <Eigen/Dense>
#include <Eigen/SVD>
#include <cmath>

#include "stratview/base/check.h"
#include "stratview/base/homogeneous.h"
#include "stratview/projective/plane_homography.h"

namespace stratview {

std::string StratumName(Stratum s) {
  switch (s) {
    case Stratum::projective: return "projective";
    case Stratum::affine: return "affine";
    case Stratum::similarity: return "similarity";
    case Stratum::euclidean: return "euclidean";
  }
  return "?";
}

Stratum StratumFromName(const std::string& name) {
  for (Stratum s : {Stratum::projective, Stratum::affine, Stratum::similarity, Stratum::euclidean})
    if (StratumName(s) == name) return s;
  STRATVIEW_CHECK(false, "unknown level '" << name << "' (projective, affine, similarity, euclidean)");
  return Stratum::projective;
}

Eigen::Vector3d LineThrough(const Eigen::Vector3d& p, const Eigen::Vector3d& q) { return p.cross(q); }
Eigen::Vector3d Meet(const Eigen::Vector3d& l, const Eigen::Vector3d& m) { return l.cross(m); }

namespace {
void CheckInvertible(const Eigen::Matrix3d& T) {
  CheckFinite(T, "T");
  STRATVIEW_CHECK(InverseConditionNumber(T) > 1e-14, "T is singular (not a plane transformation)");
}
}  // namespace

Eigen::Vector3d TransformPoint2D(const Eigen::Matrix3d& T, const Eigen::Vector3d& x) {
  CheckInvertible(T);
  return T * x;
}

Eigen::Vector3d TransformLine2D(const Eigen::Matrix3d& T, const Eigen::Vector3d& l) {
  CheckInvertible(T);
  return T.inverse().transpose() * l;
}

Eigen::Matrix3d TransformConic(const Eigen::Matrix3d& T, const Eigen::Matrix3d& C) {
  CheckInvertible(T);
  const Eigen::Matrix3d Ti = T.inverse();
  return Ti.transpose() * C * Ti;
}

Eigen::Matrix3d DualConic(const Eigen::Matrix3d& C) {
  Eigen::Matrix3d adj;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const int r0 = (j + 1) % 3, r1 = (j + 2) % 3, c0 = (i + 1) % 3, c1 = (i + 2) % 3;
      adj(i, j) = C(r0, c0) * C(r1, c1) - C(r0, c1) * C(r1, c0);
    }
  return adj;
}

Eigen::Matrix3d FitConic(const Vector3dList& x) {
  STRATVIEW_CHECK(x.size() >= 5, "a conic needs at least 5 points, got " << x.size());
  for (const auto& p : x) CheckFinite(p, "point");
  const Eigen::Matrix3d T = HartleyNormalization(x);
  Eigen::MatrixXd A(x.size(), 6);
  for (size_t i = 0; i < x.size(); ++i) {
    const Eigen::Vector3d p = (T * x[i]).normalized();
    A.row(i) << p(0) * p(0), p(0) * p(1), p(1) * p(1), p(0) * p(2), p(1) * p(2), p(2) * p(2);
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const Eigen::VectorXd sv = svd.singularValues();
  // Unique conic: the null space (least-squares) must be one-dimensional.
  STRATVIEW_CHECK(sv(4) > 1e-9 * sv(0),
                  "degenerate point set for a conic (four collinear or coincident points): not unique");
  const Eigen::VectorXd c = svd.matrixV().col(5);
  Eigen::Matrix3d Cn;
  Cn << c(0), c(1) / 2, c(3) / 2, c(1) / 2, c(2), c(4) / 2, c(3) / 2, c(4) / 2, c(5);
  Eigen::Matrix3d C = T.transpose() * Cn * T;  // xᵀCx = (Tx)ᵀ Cn (Tx)
  return C / C.norm();
}

Stratum ClassifyTransform(const Eigen::Matrix3d& T_in, double tol, bool allow_reflection) {
  CheckInvertible(T_in);
  const Eigen::Matrix3d T = T_in / T_in.norm();
  if (std::abs(T(2, 0)) > tol || std::abs(T(2, 1)) > tol || std::abs(T(2, 2)) <= tol) return Stratum::projective;
  const Eigen::Matrix3d A3 = T / T(2, 2);
  const Eigen::Matrix2d A = A3.topLeftCorner<2, 2>();
  const Eigen::Matrix2d AtA = A.transpose() * A;
  const double s2 = 0.5 * AtA.trace();
  const bool conformal = (AtA - s2 * Eigen::Matrix2d::Identity()).norm() <= tol * std::max(1.0, s2) &&
                         (allow_reflection || A.determinant() > 0);
  if (!conformal) return Stratum::affine;
  // T is only defined up to scale: s·[R | t] and [R | t] differ by the scale of T. Euclidean
  // means the 2×2 block is a rotation when T₃₃ = 1.
  if (std::abs(std::sqrt(s2) - 1.0) <= tol) return Stratum::euclidean;
  return Stratum::similarity;
}

Eigen::Matrix3d EstimateTransform2D(const Vector3dList& x1, const Vector3dList& x2, Stratum stratum) {
  STRATVIEW_CHECK(x1.size() == x2.size(), "x1 and x2 must have the same length (" << x1.size() << " vs "
                                                                                   << x2.size() << ")");
  for (size_t i = 0; i < x1.size(); ++i) {
    CheckFinite(x1[i], "x1");
    CheckFinite(x2[i], "x2");
  }
  const size_t n = x1.size();
  if (stratum == Stratum::projective) return EstimateHomography(x1, x2);
  const size_t need = stratum == Stratum::affine ? 3 : 2;
  STRATVIEW_CHECK(n >= need, StratumName(stratum) << " transformation needs at least " << need << " points, got " << n);
  Eigen::MatrixXd a(2, n), b(2, n);
  for (size_t i = 0; i < n; ++i) {
    STRATVIEW_CHECK(std::abs(x1[i](2)) > 1e-12 * x1[i].norm() && std::abs(x2[i](2)) > 1e-12 * x2[i].norm(),
                    "points must be finite (w ≠ 0)");
    a.col(i) = x1[i].hnormalized();
    b.col(i) = x2[i].hnormalized();
  }
  const Eigen::Vector2d ma = a.rowwise().mean(), mb = b.rowwise().mean();
  const Eigen::MatrixXd ac = a.colwise() - ma, bc = b.colwise() - mb;
  Eigen::Matrix3d T = Eigen::Matrix3d::Identity();
  if (stratum == Stratum::affine) {
    const Eigen::Matrix2d S = ac * ac.transpose();
    STRATVIEW_CHECK(InverseConditionNumber(S) > 1e-12, "degenerate configuration for an affine map (collinear points)");
    const Eigen::Matrix2d A = (bc * ac.transpose()) * S.inverse();
    T.topLeftCorner<2, 2>() = A;
    T.topRightCorner<2, 1>() = mb - A * ma;
    return T;
  }
  // Umeyama: R = U diag(1, det) Vᵀ from the cross-covariance, s = tr(DS)/σa².
  const double va = ac.squaredNorm();
  STRATVIEW_CHECK(va > 0, "degenerate configuration: all points of x1 coincide");
  const Eigen::Matrix2d Sigma = bc * ac.transpose();
  Eigen::JacobiSVD<Eigen::Matrix2d> svd(Sigma, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix2d D = Eigen::Matrix2d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) D(1, 1) = -1;
  const Eigen::Matrix2d R = svd.matrixU() * D * svd.matrixV().transpose();
  const double s = stratum == Stratum::euclidean ? 1.0 : (svd.singularValues().asDiagonal() * D).trace() / va;
  T.topLeftCorner<2, 2>() = s * R;
  T.topRightCorner<2, 1>() = mb - s * R * ma;
  return T;
}

}  // namespace stratview
