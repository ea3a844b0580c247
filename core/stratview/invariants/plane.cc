#include "stratview/invariants/plane.h"

#include <Eigen/Dense>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "stratview/base/check.h"
#include "stratview/base/decompositions.h"
#include "stratview/base/homogeneous.h"
#include "stratview/invariants/primitives.h"

namespace stratview {

Eigen::MatrixXd ConditionHomogeneous(const Eigen::MatrixXd& V, bool points) {
  CheckFinite(V, "input");
  const Eigen::Index d = V.rows() - 1;
  bool finite = points && V.cols() > 1;
  for (Eigen::Index j = 0; j < V.cols(); ++j) {
    STRATVIEW_CHECK(V.col(j).norm() > 0, "element " << j << " is the zero vector");
    if (std::abs(V(d, j)) <= 1e-12 * V.col(j).norm()) finite = false;
  }
  Eigen::MatrixXd W = V;
  if (finite) {
    // Hartley: centroid to 0, mean distance √d — a similarity, smooth in the data.
    Eigen::MatrixXd E(d, V.cols());
    for (Eigen::Index j = 0; j < V.cols(); ++j) E.col(j) = V.col(j).head(d) / V(d, j);
    const Eigen::VectorXd c = E.rowwise().mean();
    double mean = 0;
    for (Eigen::Index j = 0; j < V.cols(); ++j) mean += (E.col(j) - c).norm();
    mean /= static_cast<double>(V.cols());
    if (mean > 0) {
      const double s = std::sqrt(static_cast<double>(d)) / mean;
      for (Eigen::Index j = 0; j < V.cols(); ++j) {
        W.col(j).head(d) = s * (E.col(j) - c);
        W(d, j) = 1.0;
      }
    }
  }
  for (Eigen::Index j = 0; j < W.cols(); ++j) W.col(j).normalize();
  return W;
}

void PlaneInvariantOptions::Check() const {
  STRATVIEW_CHECK(degenerate_tolerance >= 0 && degenerate_tolerance < 1,
                  "degenerate_tolerance must be in [0, 1), got " << degenerate_tolerance);
  STRATVIEW_CHECK(max_noncollinearity > 0 && max_noncollinearity <= 1,
                  "max_noncollinearity must be in (0, 1], got " << max_noncollinearity);
}

namespace {

Eigen::Matrix3Xd Stack(const Vector3dList& v, size_t expected, const char* what, bool points) {
  STRATVIEW_CHECK(v.size() == expected,
                  "expected " << expected << " " << what << ", got " << v.size());
  Eigen::Matrix3Xd M(3, v.size());
  for (size_t i = 0; i < v.size(); ++i) M.col(i) = v[i];
  return ConditionHomogeneous(M, points);
}

double Det3(const Eigen::Matrix3Xd& M, int i, int j, int k) {
  Eigen::Matrix3d S;
  S << M.col(i), M.col(j), M.col(k);
  return S.determinant();
}

// Cross ratio of four collinear (dual: concurrent) unit vectors, eq. (13) ordering.
double CrossRatioConditioned(const Eigen::Matrix3Xd& M, const PlaneInvariantOptions& o,
                             const char* what, const char* relation) {
  o.Check();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(M, Eigen::ComputeFullU);
  const Eigen::Vector3d s = svd.singularValues();
  STRATVIEW_CHECK(s(1) > o.degenerate_tolerance * s(0), "the four " << what << " coincide");
  STRATVIEW_CHECK(s(2) <= o.max_noncollinearity * s(1), "the four "
                                                            << what << " are not " << relation
                                                            << " (σ3/σ2 = " << s(2) / s(1) << ")");
  const Eigen::Vector3d aux = svd.matrixU().col(2);  // the fitted line (point), off every element
  auto b = [&](int i, int j) {
    Eigen::Matrix3d S;
    S << M.col(i), M.col(j), aux;
    return S.determinant();
  };
  double scale = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) scale = std::max(scale, std::abs(b(i, j)));
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j)
      STRATVIEW_CHECK(std::abs(b(i, j)) > o.degenerate_tolerance * scale,
                      what << " " << i << " and " << j << " coincide");
  return b(2, 0) * b(3, 1) / (b(2, 1) * b(3, 0));
}

Eigen::Vector2d FiveConditioned(const Eigen::Matrix3Xd& M, const PlaneInvariantOptions& o,
                                const char* what, const char* relation) {
  o.Check();
  double scale = 0;
  for (int i = 0; i < 5; ++i)
    for (int j = i + 1; j < 5; ++j)
      for (int k = j + 1; k < 5; ++k) scale = std::max(scale, std::abs(Det3(M, i, j, k)));
  for (int i = 0; i < 5; ++i)
    for (int j = i + 1; j < 5; ++j)
      for (int k = j + 1; k < 5; ++k)
        STRATVIEW_CHECK(std::abs(Det3(M, i, j, k)) > o.degenerate_tolerance * scale,
                        "three of the five " << what << " (" << i << ", " << j << ", " << k
                                             << ") are " << relation);
  // eq. (14) with 1-based labels: I1 = |431||521| / (|421||531|), I2 = |421||532| / (|432||521|).
  const double s431 = Det3(M, 3, 2, 0), s521 = Det3(M, 4, 1, 0), s421 = Det3(M, 3, 1, 0),
               s531 = Det3(M, 4, 2, 0), s532 = Det3(M, 4, 2, 1), s432 = Det3(M, 3, 2, 1);
  return Eigen::Vector2d(s431 * s521 / (s421 * s531), s421 * s532 / (s432 * s521));
}

SymmetricFiveInvariants SymmetricFive(const Eigen::Matrix3Xd& M, const PlaneInvariantOptions& o,
                                      const char* what, const char* relation) {
  FiveConditioned(M, o, what, relation);  // the degeneracy checks
  Eigen::Matrix<double, 5, 1> j;
  for (int base = 0; base < 5; ++base) {
    int others[4], n = 0;
    for (int k = 0; k < 5; ++k)
      if (k != base) others[n++] = k;
    // Pencil at `base`: the cross ratio of the lines base–a, base–b, base–c, base–d is
    // |base c a||base d b| / (|base c b||base d a|) (eq. 13 with brackets through the base).
    const double cr = Det3(M, base, others[2], others[0]) * Det3(M, base, others[3], others[1]) /
                      (Det3(M, base, others[2], others[1]) * Det3(M, base, others[3], others[0]));
    j(base) = JInvariant(cr);
  }
  SymmetricFiveInvariants out;
  std::iota(out.order.begin(), out.order.end(), 0);
  std::stable_sort(out.order.begin(), out.order.end(), [&](int a, int b) { return j(a) < j(b); });
  for (int k = 0; k < 5; ++k) out.j(k) = j(out.order[k]);
  return out;
}

Eigen::Matrix3d SymmetricUnit(const Eigen::Matrix3d& C, const char* name) {
  CheckFinite(C, name);
  const Eigen::Matrix3d S = 0.5 * (C + C.transpose());
  STRATVIEW_CHECK(S.norm() > 0, name << " is zero");
  STRATVIEW_CHECK((C - C.transpose()).norm() <= 1e-9 * C.norm(), name << " must be symmetric");
  return S / S.norm();
}

double QuadraticInvariant(const Eigen::Matrix3d& Q, const Eigen::Vector3d& a_in,
                          const Eigen::Vector3d& b_in, const PlaneInvariantOptions& o,
                          const char* what, const char* relation) {
  o.Check();
  CheckFinite(a_in, what);
  CheckFinite(b_in, what);
  STRATVIEW_CHECK(a_in.norm() > 0 && b_in.norm() > 0, "a " << what << " is the zero vector");
  const Eigen::Vector3d a = a_in.normalized(), b = b_in.normalized();
  STRATVIEW_CHECK(a.cross(b).norm() > o.degenerate_tolerance, "the two " << what << "s coincide");
  const double aa = a.dot(Q * a), bb = b.dot(Q * b), ab = a.dot(Q * b);
  STRATVIEW_CHECK(std::abs(aa) > o.degenerate_tolerance && std::abs(bb) > o.degenerate_tolerance,
                  "a " << what << " " << relation << " the conic (the invariant is undefined)");
  return ab * ab / (aa * bb);
}

void CheckNonSingularConic(const Eigen::Matrix3d& Cu, const PlaneInvariantOptions& o,
                           const char* name) {
  o.Check();
  STRATVIEW_CHECK(std::abs(Cu.determinant()) > o.degenerate_tolerance,
                  name << " is a singular (degenerate) conic: |C| ≈ 0");
}

}  // namespace

double CrossRatio1D(double X1, double X2, double X3, double X4) {
  STRATVIEW_CHECK(std::isfinite(X1) && std::isfinite(X2) && std::isfinite(X3) && std::isfinite(X4),
                  "positions must be finite");
  const double den = (X3 - X2) * (X4 - X1);
  STRATVIEW_CHECK(X1 != X2 && X1 != X3 && X1 != X4 && X2 != X3 && X2 != X4 && X3 != X4,
                  "two of the four points coincide");
  return (X3 - X1) * (X4 - X2) / den;
}

double CrossRatio(const Vector3dList& x, const PlaneInvariantOptions& o) {
  return CrossRatioConditioned(Stack(x, 4, "points", true), o, "points", "collinear");
}

double CrossRatioOfLines(const Vector3dList& l, const PlaneInvariantOptions& o) {
  return CrossRatioConditioned(Stack(l, 4, "lines", false), o, "lines", "concurrent");
}

double JInvariant(double l) {
  STRATVIEW_CHECK(std::isfinite(l), "cross ratio must be finite (two elements coincide)");
  const double d = l * l * (l - 1.0) * (l - 1.0);
  STRATVIEW_CHECK(std::abs(d) > 1e-300 && std::abs(l) > 1e-12 && std::abs(l - 1.0) > 1e-12,
                  "cross ratio " << l << " is degenerate (two elements coincide)");
  const double q = l * l - l + 1.0;
  return q * q * q / d;
}

Eigen::Vector2d FivePointInvariants(const Vector3dList& x, const PlaneInvariantOptions& o) {
  return FiveConditioned(Stack(x, 5, "points", true), o, "points", "collinear");
}

Eigen::Vector2d FiveLineInvariants(const Vector3dList& l, const PlaneInvariantOptions& o) {
  return FiveConditioned(Stack(l, 5, "lines", false), o, "lines", "concurrent");
}

SymmetricFiveInvariants SymmetricFivePointInvariants(const Vector3dList& x,
                                                     const PlaneInvariantOptions& o) {
  return SymmetricFive(Stack(x, 5, "points", true), o, "points", "collinear");
}

SymmetricFiveInvariants SymmetricFiveLineInvariants(const Vector3dList& l,
                                                    const PlaneInvariantOptions& o) {
  return SymmetricFive(Stack(l, 5, "lines", false), o, "lines", "concurrent");
}

double ConicPointInvariant(const Eigen::Matrix3d& C, const Eigen::Vector3d& x1,
                           const Eigen::Vector3d& x2, const PlaneInvariantOptions& o) {
  return QuadraticInvariant(SymmetricUnit(C, "C"), x1, x2, o, "point", "lies on");
}

double ConicLineInvariant(const Eigen::Matrix3d& C, const Eigen::Vector3d& l1,
                          const Eigen::Vector3d& l2, const PlaneInvariantOptions& o) {
  const Eigen::Matrix3d Cu = SymmetricUnit(C, "C");
  CheckNonSingularConic(Cu, o, "C");
  const Eigen::Matrix3d D = DualConic(Cu);
  return QuadraticInvariant(D / D.norm(), l1, l2, o, "line", "is tangent to");
}

Eigen::Vector2d TwoConicInvariants(const Eigen::Matrix3d& C1_in, const Eigen::Matrix3d& C2_in,
                                   const PlaneInvariantOptions& o) {
  const Eigen::Matrix3d C1 = SymmetricUnit(C1_in, "C1"), C2 = SymmetricUnit(C2_in, "C2");
  CheckNonSingularConic(C1, o, "C1");
  CheckNonSingularConic(C2, o, "C2");
  const double d1 = C1.determinant(), d2 = C2.determinant();
  return Eigen::Vector2d((C1.inverse() * C2).trace() * std::cbrt(d1 / d2),
                         (C2.inverse() * C1).trace() * std::cbrt(d2 / d1));
}

}  // namespace stratview
