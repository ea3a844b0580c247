#include "stratview/invariants/primitives.h"

#include <Eigen/Dense>
#include <Eigen/SVD>
#include <cmath>
#include <optional>
#include <string>

#include "stratview/base/check.h"
#include "stratview/base/decompositions.h"
#include "stratview/base/homogeneous.h"
#include "stratview/projective/plane_homography.h"

namespace stratview {

std::string StratumName(Stratum s) {
  switch (s) {
    case Stratum::projective:
      return "projective";
    case Stratum::affine:
      return "affine";
    case Stratum::similarity:
      return "similarity";
    case Stratum::euclidean:
      return "euclidean";
  }
  return "?";
}

Stratum StratumFromName(const std::string& name) {
  for (Stratum s : {Stratum::projective, Stratum::affine, Stratum::similarity, Stratum::euclidean})
    if (StratumName(s) == name) return s;
  STRATVIEW_CHECK(false,
                  "unknown level '" << name << "' (projective, affine, similarity, euclidean)");
  return Stratum::projective;
}

Eigen::Vector3d LineThrough(const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
  return p.cross(q);
}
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
  STRATVIEW_CHECK(
      sv(4) > 1e-9 * sv(0),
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
  if (std::abs(T(2, 0)) > tol || std::abs(T(2, 1)) > tol || std::abs(T(2, 2)) <= tol)
    return Stratum::projective;
  const Eigen::Matrix3d A3 = T / T(2, 2);
  const Eigen::Matrix2d A = A3.topLeftCorner<2, 2>();
  const Eigen::Matrix2d AtA = A.transpose() * A;
  const double s2 = 0.5 * AtA.trace();
  const bool conformal =
      (AtA - s2 * Eigen::Matrix2d::Identity()).norm() <= tol * std::max(1.0, s2) &&
      (allow_reflection || A.determinant() > 0);
  if (!conformal) return Stratum::affine;
  // T is only defined up to scale: s·[R | t] and [R | t] differ by the scale of T. Euclidean
  // means the 2×2 block is a rotation when T₃₃ = 1.
  if (std::abs(std::sqrt(s2) - 1.0) <= tol) return Stratum::euclidean;
  return Stratum::similarity;
}

namespace {

// Affine (linear least squares) or similarity/Euclidean (Umeyama) map of R^N taking the columns
// of a to those of b, as an (N+1)×(N+1) homogeneous matrix.
// nullopt (and *why) for a degenerate configuration.
template <int N>
std::optional<Eigen::Matrix<double, N + 1, N + 1>> AffineOrSimilarity(const Eigen::MatrixXd& a,
                                                                      const Eigen::MatrixXd& b,
                                                                      Stratum stratum,
                                                                      std::string* why) {
  using MatN = Eigen::Matrix<double, N, N>;
  const Eigen::Matrix<double, N, 1> ma = a.rowwise().mean(), mb = b.rowwise().mean();
  const Eigen::MatrixXd ac = a.colwise() - ma, bc = b.colwise() - mb;
  Eigen::Matrix<double, N + 1, N + 1> T = Eigen::Matrix<double, N + 1, N + 1>::Identity();
  if (stratum == Stratum::affine) {
    const MatN S = ac * ac.transpose();
    if (!(InverseConditionNumber(S) > 1e-12)) {
      *why = std::string("degenerate configuration for an affine map (points ") +
             (N == 2 ? "collinear" : "coplanar") + ")";
      return std::nullopt;
    }
    const MatN A = (bc * ac.transpose()) * S.inverse();
    T.template topLeftCorner<N, N>() = A;
    T.template topRightCorner<N, 1>() = mb - A * ma;
    return T;
  }
  // Umeyama: R = U diag(1, …, det) Vᵀ from the cross-covariance, s = tr(DS)/σa².
  const double va = ac.squaredNorm();
  if (!(va > 0)) {
    *why = "degenerate configuration: all points of x1 coincide";
    return std::nullopt;
  }
  const MatN Sigma = bc * ac.transpose();
  Eigen::JacobiSVD<MatN> svd(Sigma, Eigen::ComputeFullU | Eigen::ComputeFullV);
  MatN D = MatN::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) D(N - 1, N - 1) = -1;
  const MatN R = svd.matrixU() * D * svd.matrixV().transpose();
  const double s =
      stratum == Stratum::euclidean ? 1.0 : (svd.singularValues().asDiagonal() * D).trace() / va;
  T.template topLeftCorner<N, N>() = s * R;
  T.template topRightCorner<N, 1>() = mb - s * R * ma;
  return T;
}

template <typename List>
Eigen::MatrixXd Dehomogenized(const List& x, const char* name) {
  const int n = static_cast<int>(x.size());
  const int d = static_cast<int>(x.empty() ? 0 : x[0].size()) - 1;
  Eigen::MatrixXd a(d, n);
  for (int i = 0; i < n; ++i) {
    CheckFinite(x[static_cast<size_t>(i)], name);
    const auto& p = x[static_cast<size_t>(i)];
    STRATVIEW_CHECK(std::abs(p(d)) > 1e-12 * p.norm(), "points must be finite (w ≠ 0)");
    a.col(i) = p.head(d) / p(d);
  }
  return a;
}

}  // namespace

namespace {

void CheckTransform2DInput(const Vector3dList& x1, const Vector3dList& x2, Stratum stratum) {
  STRATVIEW_CHECK(x1.size() == x2.size(), "x1 and x2 must have the same length ("
                                              << x1.size() << " vs " << x2.size() << ")");
  for (size_t i = 0; i < x1.size(); ++i) {
    CheckFinite(x1[i], "x1");
    CheckFinite(x2[i], "x2");
  }
  if (stratum == Stratum::projective) return;  // EstimateHomography checks the rest
  const size_t need = stratum == Stratum::affine ? 3 : 2;
  STRATVIEW_CHECK(x1.size() >= need, StratumName(stratum) << " transformation needs at least "
                                                          << need << " points, got " << x1.size());
}

std::optional<Eigen::Matrix3d> Transform2D(const Vector3dList& x1, const Vector3dList& x2,
                                           Stratum stratum, std::string* why) {
  if (stratum == Stratum::projective) {
    const std::optional<Eigen::Matrix3d> H = TryEstimateHomography(x1, x2);
    if (!H) *why = "degenerate configuration: the homography is not unique (collinear points?)";
    return H;
  }
  return AffineOrSimilarity<2>(Dehomogenized(x1, "x1"), Dehomogenized(x2, "x2"), stratum, why);
}

void CheckTransform3DInput(const Vector4dList& X1, const Vector4dList& X2, Stratum stratum) {
  STRATVIEW_CHECK(X1.size() == X2.size(), "X1 and X2 must have the same length ("
                                              << X1.size() << " vs " << X2.size() << ")");
  const size_t need = stratum == Stratum::projective ? 5 : stratum == Stratum::affine ? 4 : 3;
  STRATVIEW_CHECK(X1.size() >= need, StratumName(stratum)
                                         << " transformation of space needs at least " << need
                                         << " points, got " << X1.size());
}

std::optional<Eigen::Matrix4d> Transform3D(const Vector4dList& X1, const Vector4dList& X2,
                                           Stratum stratum, std::string* why) {
  const size_t n = X1.size();
  const Eigen::MatrixXd a = Dehomogenized(X1, "X1"), b = Dehomogenized(X2, "X2");
  if (stratum != Stratum::projective) return AffineOrSimilarity<3>(a, b, stratum, why);
  // Normalised DLT: centroid to the origin, mean distance √3 on both sides; three equations
  // Y_i (H X)_4 − (H X)_i = 0 per point, H the null vector of the 3n × 16 system.
  auto normaliser = [](const Eigen::MatrixXd& p) -> std::optional<Eigen::Matrix4d> {
    const Eigen::Vector3d c = p.rowwise().mean();
    const double d = (p.colwise() - c).colwise().norm().mean();
    if (!(d > 0)) return std::nullopt;
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    T.topLeftCorner<3, 3>() *= std::sqrt(3.0) / d;
    T.topRightCorner<3, 1>() = -std::sqrt(3.0) / d * c;
    return T;
  };
  const std::optional<Eigen::Matrix4d> T1 = normaliser(a), T2 = normaliser(b);
  if (!T1 || !T2) {
    *why = "degenerate configuration: all points coincide";
    return std::nullopt;
  }
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(3 * static_cast<Eigen::Index>(n), 16);
  for (Eigen::Index k = 0; k < static_cast<Eigen::Index>(n); ++k) {
    const Eigen::Vector4d p = *T1 * a.col(k).homogeneous();
    const Eigen::Vector4d q = *T2 * b.col(k).homogeneous();
    for (int i = 0; i < 3; ++i) {
      M.block<1, 4>(3 * k + i, 4 * i) = -q(3) * p.transpose();
      M.block<1, 4>(3 * k + i, 12) = q(i) * p.transpose();
    }
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(M, Eigen::ComputeFullV);
  const Eigen::VectorXd sv = svd.singularValues();
  if (!(sv.size() >= 15 && sv(14) > 1e-10 * sv(0))) {
    *why = "degenerate configuration: the transformation of space is not unique (coplanar points?)";
    return std::nullopt;
  }
  const Eigen::VectorXd h = svd.matrixV().col(15);
  Eigen::Matrix4d Hn;
  for (int i = 0; i < 4; ++i) Hn.row(i) = h.segment<4>(4 * i).transpose();
  const Eigen::Matrix4d H = T2->inverse() * Hn * *T1;
  return Eigen::Matrix4d(H / H.norm());
}

}  // namespace

Eigen::Matrix3d EstimateTransform2D(const Vector3dList& x1, const Vector3dList& x2,
                                    Stratum stratum) {
  CheckTransform2DInput(x1, x2, stratum);
  if (stratum == Stratum::projective) return EstimateHomography(x1, x2);  // its own messages
  std::string why;
  const std::optional<Eigen::Matrix3d> T = Transform2D(x1, x2, stratum, &why);
  STRATVIEW_CHECK(T.has_value(), why);
  return *T;
}

std::optional<Eigen::Matrix3d> TryEstimateTransform2D(const Vector3dList& x1,
                                                      const Vector3dList& x2, Stratum stratum) {
  CheckTransform2DInput(x1, x2, stratum);
  std::string why;
  return Transform2D(x1, x2, stratum, &why);
}

Eigen::Matrix4d EstimateTransform3D(const Vector4dList& X1, const Vector4dList& X2,
                                    Stratum stratum) {
  CheckTransform3DInput(X1, X2, stratum);
  std::string why;
  const std::optional<Eigen::Matrix4d> T = Transform3D(X1, X2, stratum, &why);
  STRATVIEW_CHECK(T.has_value(), why);
  return *T;
}

std::optional<Eigen::Matrix4d> TryEstimateTransform3D(const Vector4dList& X1,
                                                      const Vector4dList& X2, Stratum stratum) {
  CheckTransform3DInput(X1, X2, stratum);
  std::string why;
  return Transform3D(X1, X2, stratum, &why);
}

}  // namespace stratview
