#include "stratview/invariants/two_view_invariants.h"

#include <Eigen/Dense>
#include <cmath>

#include "stratview/base/check.h"
#include "stratview/base/decompositions.h"
#include "stratview/base/homogeneous.h"
#include "stratview/invariants/plane.h"
#include "stratview/projective/plane_homography.h"
#include "stratview/projective/two_view.h"

namespace stratview {

SpaceLine LineFromTwoViews(const Matrix3x4d& P1, const Eigen::Vector3d& l1, const Matrix3x4d& P2,
                           const Eigen::Vector3d& l2) {
  CheckFinite(P1, "P1");
  CheckFinite(P2, "P2");
  CheckFinite(l1, "l1");
  CheckFinite(l2, "l2");
  SpaceLine L{P1.transpose() * l1, P2.transpose() * l2};
  Eigen::Matrix<double, 4, 2> S;
  S << L.a.normalized(), L.b.normalized();
  STRATVIEW_CHECK(
      InverseConditionNumber(S) > 1e-9,
      "the two planes coincide: the line lies in an epipolar plane (not determined by two views)");
  return L;
}

double TwoViewLineBracket(const Eigen::Matrix3d& F, const Eigen::Vector3d& l1_i,
                          const Eigen::Vector3d& l2_i, const Eigen::Vector3d& l1_j,
                          const Eigen::Vector3d& l2_j) {
  return l2_i.cross(l2_j).dot(F * l1_i.cross(l1_j));
}

namespace {

Vector3dList Unit(const Vector3dList& v, size_t n, const char* what) {
  STRATVIEW_CHECK(v.size() == n, "expected " << n << " " << what << ", got " << v.size());
  Vector3dList out;
  for (const auto& x : v) {
    CheckFinite(x, what);
    STRATVIEW_CHECK(x.norm() > 0, "a zero vector among the " << what);
    out.push_back(x.normalized());
  }
  return out;
}

// u′_{ij:kl}ᵀ F u_{ij:kl}.
double PointBracket(const Eigen::Matrix3d& F, const Vector3dList& u, const Vector3dList& v, int i,
                    int j, int k, int l) {
  const Eigen::Vector3d a = u[i].cross(u[j]).normalized().cross(u[k].cross(u[l]).normalized());
  const Eigen::Vector3d b = v[i].cross(v[j]).normalized().cross(v[k].cross(v[l]).normalized());
  return b.dot(F * a);
}

Eigen::Vector3d Line(const Eigen::Vector3d& l) { return l.normalized(); }

// Hartley similarity of finite image points; identity if one is at infinity or all coincide
// (a conditioning only: the invariants do not depend on it).
Eigen::Matrix3d Conditioner(const Vector3dList& x) {
  std::vector<Eigen::Vector2d> e;
  for (const auto& p : x) {
    if (!(std::abs(p(2)) > 1e-12 * p.norm())) return Eigen::Matrix3d::Identity();
    e.push_back(p.hnormalized());
  }
  return TryHartleyNormalization(e).value_or(Eigen::Matrix3d::Identity());
}

}  // namespace

Eigen::Vector3d FourLineInvariantsTwoView(const Eigen::Matrix3d& F_in, const Vector3dList& lines1,
                                          const Vector3dList& lines2, double tol) {
  CheckFundamental(F_in);
  const Vector3dList a0 = Unit(lines1, 4, "lines (view 1)"), b0 = Unit(lines2, 4, "lines (view 2)");
  // Condition each image by the Hartley similarity of the lines' six intersections: lines map by
  // T⁻ᵀ, F by T2⁻ᵀ F T1⁻¹; every intersection u_ij then maps to T u_ij up to one global factor,
  // which cancels in the homogeneous vector.
  auto meets = [](const Vector3dList& l) {
    Vector3dList u;
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) u.push_back(l[i].cross(l[j]));
    return u;
  };
  const Eigen::Matrix3d T1 = Conditioner(meets(a0)), T2 = Conditioner(meets(b0));
  Eigen::Matrix3d F = T2.inverse().transpose() * F_in * T1.inverse();
  F /= F.norm();
  Vector3dList a, b;
  for (int i = 0; i < 4; ++i) {
    a.push_back((T1.inverse().transpose() * a0[i]).normalized());
    b.push_back((T2.inverse().transpose() * b0[i]).normalized());
  }
  auto br = [&](int i, int j) { return TwoViewLineBracket(F, a[i], b[i], a[j], b[j]); };
  const Eigen::Vector3d I(br(0, 1) * br(2, 3), br(0, 2) * br(1, 3), br(0, 3) * br(1, 2));
  STRATVIEW_CHECK(I.norm() > tol,
                  "degenerate four-line configuration (all three components vanish, §11.3)");
  return CanonicalSign(I.normalized());
}

Eigen::Vector3d SixPointInvariantsTwoView(const Eigen::Matrix3d& F_in, const Vector3dList& x1,
                                          const Vector3dList& x2, double tol) {
  CheckFundamental(F_in);
  const Vector3dList a = Unit(x1, 6, "points (view 1)"), b = Unit(x2, 6, "points (view 2)");
  // Hartley-condition each image (x̂ = T x, F̂ = T2⁻ᵀ F T1⁻¹): x̂2ᵀ F̂ x̂1 = x2ᵀ F x1, and every
  // bracket below is balanced, so the conditioning cancels exactly.
  const Eigen::Matrix3d T1 = Conditioner(a), T2 = Conditioner(b);
  Eigen::Matrix3d F = T2.inverse().transpose() * F_in * T1.inverse();
  F /= F.norm();
  Vector3dList u, v;
  for (int i = 0; i < 6; ++i) {
    u.push_back((T1 * a[i]).normalized());
    v.push_back((T2 * b[i]).normalized());
  }
  auto I = [&](int a, int b, int c, int d, int e, int f) {
    const double n1 = PointBracket(F, u, v, a, b, d, e), n2 = PointBracket(F, u, v, a, c, d, f),
                 d1 = PointBracket(F, u, v, a, b, d, f), d2 = PointBracket(F, u, v, a, c, d, e);
    STRATVIEW_CHECK(
        std::abs(d1) > tol && std::abs(d2) > tol && std::abs(n1) > tol && std::abs(n2) > tol,
        "degenerate six-point configuration (four points coplanar or three collinear)");
    return n1 * n2 / (d1 * d2);
  };
  return Eigen::Vector3d(I(0, 1, 2, 3, 4, 5), I(1, 0, 2, 4, 3, 5), I(2, 0, 1, 5, 3, 4));
}

Eigen::Matrix3d PlaneHomographyFromThreePoints(const Eigen::Matrix3d& F, const Vector3dList& x1,
                                               const Vector3dList& x2) {
  STRATVIEW_CHECK(x1.size() == 3 && x2.size() == 3, "three point correspondences are needed");
  const EpipolePair e = Epipoles(F);
  // Similarity conditioning of each image by its three points; the epipoles may be at infinity
  // and are mapped as homogeneous points.
  const Eigen::Matrix3d T1 = HartleyNormalization(x1), T2 = HartleyNormalization(x2);
  Vector3dList a, b;
  for (int i = 0; i < 3; ++i) {
    a.push_back(T1 * x1[i]);
    b.push_back(T2 * x2[i]);
  }
  a.push_back(T1 * e.e1);
  b.push_back(T2 * e.e2);
  for (int i = 0; i < 3; ++i) {
    STRATVIEW_CHECK(a[i].normalized().cross(a[3].normalized()).norm() > 1e-9 &&
                        b[i].normalized().cross(b[3].normalized()).norm() > 1e-9,
                    "point " << i << " coincides with an epipole");
  }
  // Four points → H exactly (points may be at infinity: the epipole often is; solve the 8×9 DLT
  // on unit vectors, no dehomogenisation).
  Eigen::Matrix<double, 8, 9> A = Eigen::Matrix<double, 8, 9>::Zero();
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d p = a[i].normalized(), q = b[i].normalized();
    A.block<1, 3>(2 * i, 3) = -q(2) * p.transpose();
    A.block<1, 3>(2 * i, 6) = q(1) * p.transpose();
    A.block<1, 3>(2 * i + 1, 0) = q(2) * p.transpose();
    A.block<1, 3>(2 * i + 1, 6) = -q(0) * p.transpose();
  }
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j)
      for (int k = j + 1; k < 4; ++k) {
        Eigen::Matrix3d S1, S2;
        S1 << a[i].normalized(), a[j].normalized(), a[k].normalized();
        S2 << b[i].normalized(), b[j].normalized(), b[k].normalized();
        STRATVIEW_CHECK(std::abs(S1.determinant()) > 1e-10 && std::abs(S2.determinant()) > 1e-10,
                        "three of the three points and the epipole are collinear (degenerate)");
      }
  const Eigen::VectorXd h = NullVector(A);
  Eigen::Matrix3d H;
  H << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), h(8);
  return T2.inverse() * H * T1;
}

CoplanarityResult CoplanarityTest(const Eigen::Matrix3d& F, const Vector3dList& x1,
                                  const Vector3dList& x2, double tolerance_px) {
  STRATVIEW_CHECK(x1.size() == 4 && x2.size() == 4,
                  "the coplanarity test takes four correspondences");
  CoplanarityResult r;
  r.H = PlaneHomographyFromThreePoints(F, {x1[0], x1[1], x1[2]}, {x2[0], x2[1], x2[2]});
  const Eigen::Vector3d t = r.H * x1[3];
  STRATVIEW_CHECK(std::abs(t(2)) > 1e-12 * t.norm() && std::abs(x2[3](2)) > 1e-12 * x2[3].norm(),
                  "the fourth point maps to infinity: the transfer error is undefined");
  r.transfer_error = (t.hnormalized() - x2[3].hnormalized()).norm();
  r.coplanar = r.transfer_error <= tolerance_px;
  return r;
}

Eigen::Vector3d LinePlaneIntersectionTwoView(const Eigen::Matrix3d& F, const Vector3dList& x1,
                                             const Vector3dList& x2, const Eigen::Vector3d& l1,
                                             const Eigen::Vector3d& l2) {
  const Eigen::Matrix3d H = PlaneHomographyFromThreePoints(F, x1, x2);
  const Eigen::Vector3d Hl = H.inverse().transpose() * Line(l1);
  const Eigen::Vector3d p = Line(l2).cross(Hl.normalized());
  STRATVIEW_CHECK(p.norm() > 1e-12,
                  "the line lies in the plane of the three points (or is an epipolar line)");
  return p;
}

Eigen::Vector2d ThreePointsTwoLinesInvariants(const Eigen::Matrix3d& F, const Vector3dList& x1,
                                              const Vector3dList& x2, const Vector3dList& lines1,
                                              const Vector3dList& lines2) {
  STRATVIEW_CHECK(x1.size() == 3 && x2.size() == 3 && lines1.size() == 2 && lines2.size() == 2,
                  "three points and two lines in each view are needed");
  Vector3dList pts = x2;
  for (int k = 0; k < 2; ++k)
    pts.push_back(LinePlaneIntersectionTwoView(F, x1, x2, lines1[k], lines2[k]));
  return FivePointInvariants(pts);
}

namespace {

Vector3dList Without(const Vector3dList& v, int j) {
  Vector3dList out;
  for (int i = 0; i < static_cast<int>(v.size()); ++i)
    if (i != j) out.push_back(v[i]);
  return out;
}

}  // namespace

double FourPointsOneLineInvariant(const Eigen::Matrix3d& F, const Vector3dList& x1,
                                  const Vector3dList& x2, const Eigen::Vector3d& l1,
                                  const Eigen::Vector3d& l2) {
  STRATVIEW_CHECK(x1.size() == 4 && x2.size() == 4, "four point correspondences are needed");
  Vector3dList y;
  for (int j = 0; j < 4; ++j)
    y.push_back(LinePlaneIntersectionTwoView(F, Without(x1, j), Without(x2, j), l1, l2));
  return CrossRatio(y);
}

Eigen::Vector3d SixPointsGrosQuanInvariants(const Eigen::Matrix3d& F, const Vector3dList& x1,
                                            const Vector3dList& x2) {
  STRATVIEW_CHECK(x1.size() == 6 && x2.size() == 6, "six point correspondences are needed");
  const Eigen::Vector3d l1 = x1[4].cross(x1[5]), l2 = x2[4].cross(x2[5]);
  const Vector3dList a(x1.begin(), x1.begin() + 4), b(x2.begin(), x2.begin() + 4);
  Vector3dList y;
  for (int j = 0; j < 4; ++j)
    y.push_back(LinePlaneIntersectionTwoView(F, Without(a, j), Without(b, j), l1, l2));
  return Eigen::Vector3d(CrossRatio({y[0], y[1], y[2], y[3]}),
                         CrossRatio({y[0], y[1], y[2], x2[4]}),
                         CrossRatio({y[0], y[1], y[2], x2[5]}));
}

namespace {

Eigen::Vector4d PlaneThrough(const Eigen::Vector4d& a, const Eigen::Vector4d& b,
                             const Eigen::Vector4d& c) {
  Eigen::Matrix<double, 3, 4> S;
  S << a.normalized().transpose(), b.normalized().transpose(), c.normalized().transpose();
  Eigen::JacobiSVD<Matrix3x4d> svd(S);
  STRATVIEW_CHECK(svd.singularValues()(2) > 1e-10, "three collinear points do not define a plane");
  return NullVector(S);
}

Eigen::Vector4d MeetLinePlane(const SpaceLine& L, const Eigen::Vector4d& plane) {
  const Eigen::Vector4d a = L.a.normalized(), b = L.b.normalized();
  const double pa = plane.dot(a), pb = plane.dot(b);
  STRATVIEW_CHECK(std::abs(pa) + std::abs(pb) > 1e-12, "the line lies in the plane");
  return pb * a - pa * b;
}

Vector4dList Without4(const Vector4dList& v, int j) {
  Vector4dList out;
  for (int i = 0; i < static_cast<int>(v.size()); ++i)
    if (i != j) out.push_back(v[i]);
  return out;
}

}  // namespace

Eigen::Vector2d ThreePointsTwoLinesInvariants3D(const Vector4dList& X,
                                                const std::vector<SpaceLine>& lines) {
  STRATVIEW_CHECK(X.size() == 3 && lines.size() == 2, "three points and two lines are needed");
  const Eigen::Vector4d pi = PlaneThrough(X[0], X[1], X[2]);
  Vector4dList Y = X;
  for (const auto& L : lines) Y.push_back(MeetLinePlane(L, pi));
  // Coordinates in the basis X0, X1, X2 of the plane: a projectivity of the plane onto P².
  Eigen::Matrix<double, 4, 3> B;
  B << X[0], X[1], X[2];
  Vector3dList y;
  for (const auto& p : Y) y.push_back(B.colPivHouseholderQr().solve(p));
  return FivePointInvariants(y);
}

double FourPointsOneLineInvariant3D(const Vector4dList& X, const SpaceLine& line) {
  STRATVIEW_CHECK(X.size() == 4, "four points are needed");
  Vector4dList Y;
  for (int j = 0; j < 4; ++j) {
    const Vector4dList t = Without4(X, j);
    Y.push_back(MeetLinePlane(line, PlaneThrough(t[0], t[1], t[2])));
  }
  return CrossRatioSpace(Y);
}

Eigen::Vector3d SixPointsGrosQuanInvariants3D(const Vector4dList& X) {
  STRATVIEW_CHECK(X.size() == 6, "six points are needed");
  const SpaceLine L{X[4], X[5]};
  Vector4dList Y;
  for (int j = 0; j < 4; ++j) {
    const Vector4dList t = Without4(Vector4dList(X.begin(), X.begin() + 4), j);
    Y.push_back(MeetLinePlane(L, PlaneThrough(t[0], t[1], t[2])));
  }
  return Eigen::Vector3d(CrossRatioSpace({Y[0], Y[1], Y[2], Y[3]}),
                         CrossRatioSpace({Y[0], Y[1], Y[2], X[4]}),
                         CrossRatioSpace({Y[0], Y[1], Y[2], X[5]}));
}

}  // namespace stratview
