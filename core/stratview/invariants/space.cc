#include "stratview/invariants/space.h"

#include <Eigen/Dense>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "stratview/base/check.h"
#include "stratview/base/decompositions.h"
#include "stratview/base/homogeneous.h"
#include "stratview/invariants/plane.h"

namespace stratview {

namespace {

Eigen::Matrix4Xd StackPoints(const Vector4dList& X, size_t expected) {
  STRATVIEW_CHECK(X.size() == expected, "expected " << expected << " points, got " << X.size());
  Eigen::Matrix4Xd M(4, X.size());
  for (size_t i = 0; i < X.size(); ++i) M.col(i) = X[i];
  return ConditionHomogeneous(M);
}

double Br(const Eigen::Matrix4Xd& M, int i, int j, int k, int l) {
  Eigen::Matrix4d S;
  S << M.col(i), M.col(j), M.col(k), M.col(l);
  return S.determinant();
}

// The largest bracket over all quadruples (thresholds are relative to it).
double MaxBracket(const Eigen::Matrix4Xd& M) {
  double m = 0;
  const int n = static_cast<int>(M.cols());
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      for (int k = j + 1; k < n; ++k)
        for (int l = k + 1; l < n; ++l) m = std::max(m, std::abs(Br(M, i, j, k, l)));
  return m;
}

double CheckedBr(const Eigen::Matrix4Xd& M, int i, int j, int k, int l,
                 const SpaceInvariantOptions& o, double scale) {
  const double b = Br(M, i, j, k, l);
  STRATVIEW_CHECK(std::abs(b) > o.degenerate_tolerance * scale,
                  "points " << i << ", " << j << ", " << k << ", " << l
                            << " are coplanar (degenerate configuration)");
  return b;
}

// I(a; b, c | d; e, f) = [a b d e][a c d f] / ([a b d f][a c d e]).
double LinePairInvariant(const Eigen::Matrix4Xd& M, int a, int b, int c, int d, int e, int f,
                         const SpaceInvariantOptions& o, double sc) {
  return CheckedBr(M, a, b, d, e, o, sc) * CheckedBr(M, a, c, d, f, o, sc) /
         (CheckedBr(M, a, b, d, f, o, sc) * CheckedBr(M, a, c, d, e, o, sc));
}

// Why six conditioned points are not in general position (three collinear, four coplanar); empty
// if they are.
std::string GeneralPositionDefect(const Eigen::Matrix4Xd& M, const SpaceInvariantOptions& o) {
  std::ostringstream why;
  for (int i = 0; i < M.cols(); ++i)
    for (int j = i + 1; j < M.cols(); ++j) {
      if (!((M.col(i) - M.col(j)).norm() > o.degenerate_tolerance &&
            (M.col(i) + M.col(j)).norm() > o.degenerate_tolerance)) {
        why << "points " << i << " and " << j << " coincide";
        return why.str();
      }
      for (int k = j + 1; k < M.cols(); ++k) {
        Eigen::Matrix<double, 4, 3> S;
        S << M.col(i), M.col(j), M.col(k);
        Eigen::JacobiSVD<Eigen::MatrixXd> svd(S);
        if (!(svd.singularValues()(2) > o.degenerate_tolerance)) {
          why << "points " << i << ", " << j << ", " << k
              << " are collinear (degenerate configuration)";
          return why.str();
        }
      }
    }
  const double sc = MaxBracket(M);
  for (int i = 0; i < 6; ++i)
    for (int j = i + 1; j < 6; ++j)
      for (int k = j + 1; k < 6; ++k)
        for (int l = k + 1; l < 6; ++l)
          if (!(std::abs(Br(M, i, j, k, l)) > o.degenerate_tolerance * sc)) {
            why << "points " << i << ", " << j << ", " << k << ", " << l
                << " are coplanar (degenerate configuration)";
            return why.str();
          }
  return {};
}

// General position of six points: no three collinear, no four coplanar.
void CheckGeneralPosition(const Eigen::Matrix4Xd& M, const SpaceInvariantOptions& o) {
  const std::string defect = GeneralPositionDefect(M, o);
  STRATVIEW_CHECK(defect.empty(), defect);
}

// The 15 j's of SixPointLinePencilJ of six conditioned points in general position.
Eigen::Matrix<double, 15, 1> LinePencilJ(const Eigen::Matrix4Xd& M,
                                         const SpaceInvariantOptions& o) {
  const double sc = MaxBracket(M);
  Eigen::Matrix<double, 15, 1> j;
  int n = 0;
  for (int a = 0; a < 6; ++a)
    for (int b = a + 1; b < 6; ++b) {
      int r[4], m = 0;
      for (int k = 0; k < 6; ++k)
        if (k != a && k != b) r[m++] = k;
      // Pencil of planes through line ab and r0..r3: cross ratio [ab r2 r0][ab r3 r1] / ([ab r2
      // r1][ab r3 r0]).
      const double cr =
          CheckedBr(M, a, b, r[2], r[0], o, sc) * CheckedBr(M, a, b, r[3], r[1], o, sc) /
          (CheckedBr(M, a, b, r[2], r[1], o, sc) * CheckedBr(M, a, b, r[3], r[0], o, sc));
      j(n++) = JInvariant(cr);
    }
  return j;
}

}  // namespace

void SpaceInvariantOptions::Check() const {
  STRATVIEW_CHECK(degenerate_tolerance >= 0 && degenerate_tolerance < 1,
                  "degenerate_tolerance must be in [0, 1), got " << degenerate_tolerance);
}

Eigen::Vector3d SixPointInvariants(const Vector4dList& X, const SpaceInvariantOptions& o) {
  o.Check();
  const Eigen::Matrix4Xd M = StackPoints(X, 6);
  CheckGeneralPosition(M, o);
  const double sc = MaxBracket(M);
  return Eigen::Vector3d(LinePairInvariant(M, 0, 1, 2, 3, 4, 5, o, sc),
                         LinePairInvariant(M, 1, 0, 2, 4, 3, 5, o, sc),
                         LinePairInvariant(M, 2, 0, 1, 5, 3, 4, o, sc));
}

double SixPointInvariantEq17(const Vector4dList& X, const SpaceInvariantOptions& o) {
  o.Check();
  const Eigen::Matrix4Xd M = StackPoints(X, 6);
  CheckGeneralPosition(M, o);
  const double sc = MaxBracket(M);
  return CheckedBr(M, 0, 1, 2, 3, o, sc) * CheckedBr(M, 0, 1, 4, 5, o, sc) /
         (CheckedBr(M, 0, 1, 2, 4, o, sc) * CheckedBr(M, 0, 1, 3, 5, o, sc));
}

Eigen::Matrix4d CanonicalFrame(const Vector4dList& five, const SpaceInvariantOptions& o) {
  o.Check();
  STRATVIEW_CHECK(five.size() == 5, "a canonical frame needs 5 points, got " << five.size());
  const Eigen::Matrix4Xd M = StackPoints(five, 5);
  const double sc = MaxBracket(M);
  for (int skip = 0; skip < 5; ++skip) {
    int idx[4], n = 0;
    for (int k = 0; k < 5; ++k)
      if (k != skip) idx[n++] = k;
    CheckedBr(M, idx[0], idx[1], idx[2], idx[3], o, sc);
  }
  Eigen::Matrix4d B;
  for (int k = 0; k < 4; ++k) B.col(k) = five[k];
  const Eigen::Vector4d c = B.fullPivLu().solve(five[4]);
  return (B * c.asDiagonal()).inverse();
}

Eigen::Vector3d SixPointCanonicalFrameInvariants(const Vector4dList& X,
                                                 const SpaceInvariantOptions& o) {
  o.Check();
  STRATVIEW_CHECK(X.size() == 6, "expected 6 points, got " << X.size());
  for (const auto& x : X) CheckFinite(x, "point");
  const Vector4dList five(X.begin(), X.begin() + 5);
  const Eigen::Vector4d y = CanonicalFrame(five, o) * X[5];
  STRATVIEW_CHECK(std::abs(y(3)) > o.degenerate_tolerance * y.norm(),
                  "point 5 lies on the plane x1x2x3 (its canonical coordinate d is 0)");
  return y.head<3>() / y(3);
}

Eigen::Matrix<double, 15, 1> SixPointLinePencilJ(const Vector4dList& X,
                                                 const SpaceInvariantOptions& o) {
  o.Check();
  const Eigen::Matrix4Xd M = StackPoints(X, 6);
  CheckGeneralPosition(M, o);
  return LinePencilJ(M, o);
}

std::optional<Eigen::Matrix<double, 15, 1>> TrySixPointLinePencilJ(const Vector4dList& X,
                                                                   const SpaceInvariantOptions& o) {
  o.Check();
  STRATVIEW_CHECK(X.size() == 6, "expected 6 points, got " << X.size());
  for (const auto& x : X)
    if (!x.allFinite() || !(x.norm() > 0)) return std::nullopt;
  const Eigen::Matrix4Xd M = StackPoints(X, 6);
  if (!GeneralPositionDefect(M, o).empty()) return std::nullopt;
  return LinePencilJ(M, o);
}

Eigen::Matrix<double, 15, 1> SymmetricSixPointInvariants(const Vector4dList& X,
                                                         const SpaceInvariantOptions& o) {
  o.Check();
  Eigen::Matrix<double, 15, 1> j = SixPointLinePencilJ(X, o);
  std::sort(j.data(), j.data() + 15);
  return j;
}

std::string FourLineConfigurationName(FourLineConfiguration c) {
  switch (c) {
    case FourLineConfiguration::general:
      return "general";
    case FourLineConfiguration::three_coplanar:
      return "three-coplanar";
    case FourLineConfiguration::three_concurrent:
      return "three-concurrent";
    case FourLineConfiguration::one_meets_three:
      return "one-meets-three";
    case FourLineConfiguration::coincident:
      return "coincident";
  }
  return "?";
}

namespace {

// Orthonormal 2×4 rows spanning the line's two (already conditioned) vectors; throws if they are
// dependent. All lines of one invariant must share the conditioning (one diagonal map of space).
Eigen::Matrix<double, 2, 4> Orthonormal(const Eigen::Matrix<double, 4, 2>& Mc, int index,
                                        const SpaceInvariantOptions& o) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Mc, Eigen::ComputeFullU);
  STRATVIEW_CHECK(svd.singularValues()(1) > o.degenerate_tolerance * svd.singularValues()(0),
                  "line " << index << ": its two vectors coincide (not a line)");
  return svd.matrixU().leftCols<2>().transpose();
}

double LineBracket(const Eigen::Matrix<double, 2, 4>& A, const Eigen::Matrix<double, 2, 4>& B) {
  Eigen::Matrix4d S;
  S << A, B;
  return S.determinant();
}

}  // namespace

SpaceLine LineAsPoints(const SpaceLine& line, LineRepresentation representation) {
  if (representation == LineRepresentation::points) return line;
  Eigen::Matrix<double, 2, 4> P;
  P.row(0) = line.a.transpose();
  P.row(1) = line.b.transpose();
  CheckFinite(P, "line");
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(P, Eigen::ComputeFullV);
  STRATVIEW_CHECK(svd.singularValues()(1) > 1e-12 * svd.singularValues()(0),
                  "the two planes of a line coincide");
  return SpaceLine{svd.matrixV().col(2), svd.matrixV().col(3)};
}

FourLineResult FourLineInvariants(const std::vector<SpaceLine>& lines, LineRepresentation rep,
                                  const SpaceInvariantOptions& o) {
  o.Check();
  STRATVIEW_CHECK(lines.size() == 4, "expected 4 lines, got " << lines.size());
  Eigen::Matrix<double, 4, 8> V;
  for (int i = 0; i < 4; ++i) {
    CheckFinite(lines[i].a, "line");
    CheckFinite(lines[i].b, "line");
    V.col(2 * i) = lines[i].a;
    V.col(2 * i + 1) = lines[i].b;
  }
  const Eigen::MatrixXd Vc = ConditionHomogeneous(V, rep == LineRepresentation::points);
  std::array<Eigen::Matrix<double, 2, 4>, 4> L;
  for (int i = 0; i < 4; ++i) L[i] = Orthonormal(Vc.middleCols<2>(2 * i), i, o);
  FourLineResult r;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) r.meet(i, j) = r.meet(j, i) = LineBracket(L[i], L[j]);
  const auto& m = r.meet;
  const Eigen::Vector3d I(m(0, 1) * m(2, 3), m(0, 2) * m(1, 3), m(0, 3) * m(1, 2));
  const double scale = std::max(m.cwiseAbs().maxCoeff(), 1e-300);
  auto meets = [&](int i, int j) { return std::abs(m(i, j)) <= o.degenerate_tolerance * scale; };
  auto rank_of = [&](std::initializer_list<int> idx) {
    Eigen::MatrixXd S(2 * static_cast<int>(idx.size()), 4);
    int k = 0;
    for (int i : idx) S.middleRows(2 * k++, 2) = L[i];
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(S);
    int rank = 0;
    for (int s = 0; s < svd.singularValues().size(); ++s)
      if (svd.singularValues()(s) > 1e-7) ++rank;
    return rank;
  };
  std::ostringstream why;
  for (int i = 0; i < 4 && !r.degenerate; ++i)
    for (int j = i + 1; j < 4 && !r.degenerate; ++j)
      if (rank_of({i, j}) == 2) {
        r.degenerate = true;
        r.configuration = FourLineConfiguration::coincident;
        why << "lines " << i << " and " << j << " coincide";
      }
  for (int i = 0; i < 4 && !r.degenerate; ++i)
    for (int j = i + 1; j < 4 && !r.degenerate; ++j)
      for (int k = j + 1; k < 4 && !r.degenerate; ++k)
        if (meets(i, j) && meets(i, k) && meets(j, k)) {
          r.degenerate = true;
          // Three pairwise-meeting lines are coplanar or concurrent; in the dual (plane)
          // representation the two swap.
          const bool spans_plane = rank_of({i, j, k}) == 3;
          const bool coplanar = spans_plane == (rep == LineRepresentation::points);
          r.configuration = coplanar ? FourLineConfiguration::three_coplanar
                                     : FourLineConfiguration::three_concurrent;
          why << "lines " << i << ", " << j << ", " << k
              << (coplanar ? " are coplanar" : " are concurrent");
        }
  for (int i = 0; i < 4 && !r.degenerate; ++i) {
    bool all = true;
    for (int j = 0; j < 4; ++j)
      if (j != i && !meets(i, j)) all = false;
    if (all) {
      r.degenerate = true;
      r.configuration = FourLineConfiguration::one_meets_three;
      why << "line " << i << " meets the other three";
    }
  }
  if (!r.degenerate && I.norm() <= o.degenerate_tolerance * scale * scale) {
    r.degenerate = true;  // not reachable for exact configurations (§11.3 enumerates the cases)
    why << "all three components vanish";
  }
  r.description = r.degenerate ? why.str() : "general";
  if (!r.degenerate) r.invariant = CanonicalSign(I.normalized());
  return r;
}

namespace {

using Vec4c = Eigen::Matrix<std::complex<double>, 4, 1>;
using Vec6c = Eigen::Matrix<std::complex<double>, 6, 1>;

// Plücker coordinates (01, 02, 03, 12, 13, 23) of the line through p and q.
template <typename V>
Eigen::Matrix<typename V::Scalar, 6, 1> Plucker(const V& p, const V& q) {
  Eigen::Matrix<typename V::Scalar, 6, 1> L;
  const int pairs[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  for (int k = 0; k < 6; ++k)
    L(k) = p(pairs[k][0]) * q(pairs[k][1]) - p(pairs[k][1]) * q(pairs[k][0]);
  return L;
}

// Reciprocal product matrix: ⟨L, M⟩ = Lᵀ Ω M = det[p; q; r; s] for L = p∧q, M = r∧s.
Eigen::Matrix<double, 6, 6> Omega() {
  Eigen::Matrix<double, 6, 6> W = Eigen::Matrix<double, 6, 6>::Zero();
  W(0, 5) = W(5, 0) = 1;
  W(1, 4) = W(4, 1) = -1;
  W(2, 3) = W(3, 2) = 1;
  return W;
}

// Cross ratio of four collinear complex points, as coordinates in the basis of the first two.
std::complex<double> CrossRatioComplex(const std::array<Vec4c, 4>& X) {
  Eigen::Matrix<std::complex<double>, 4, 2> B;
  B << X[0], X[1];
  const Eigen::Matrix<std::complex<double>, 2, 4> G = (B.adjoint() * B).inverse() * B.adjoint();
  std::array<Eigen::Matrix<std::complex<double>, 2, 1>, 4> y;
  for (int i = 0; i < 4; ++i) y[i] = G * X[i];
  auto d = [&](int i, int j) { return y[i](0) * y[j](1) - y[i](1) * y[j](0); };
  return d(2, 0) * d(3, 1) / (d(2, 1) * d(3, 0));
}

}  // namespace

Transversals FourLineTransversals(const std::vector<SpaceLine>& lines, LineRepresentation rep,
                                  const SpaceInvariantOptions& o) {
  o.Check();
  const FourLineResult check = FourLineInvariants(lines, rep, o);
  STRATVIEW_CHECK(!check.degenerate, "degenerate four-line configuration: " << check.description);
  std::array<Eigen::Matrix<double, 2, 4>, 4> P;
  Eigen::Matrix<double, 4, 6> A;
  const Eigen::Matrix<double, 6, 6> W = Omega();
  Eigen::Matrix<double, 4, 8> V;
  for (int i = 0; i < 4; ++i) {
    const SpaceLine pl = LineAsPoints(lines[i], rep);
    V.col(2 * i) = pl.a;
    V.col(2 * i + 1) = pl.b;
  }
  const Eigen::MatrixXd Vc = ConditionHomogeneous(V);
  for (int i = 0; i < 4; ++i) {
    P[i] = Orthonormal(Vc.middleCols<2>(2 * i), i, o);
    const Eigen::Matrix<double, 6, 1> Li =
        Plucker(Eigen::Vector4d(P[i].row(0).transpose()), Eigen::Vector4d(P[i].row(1).transpose()));
    A.row(i) = (W * Li).transpose();
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  STRATVIEW_CHECK(svd.singularValues()(3) > 1e-9 * svd.singularValues()(0),
                  "the four lines lie on one regulus: infinitely many transversals");
  const Eigen::Matrix<double, 6, 1> N1 = svd.matrixV().col(4), N2 = svd.matrixV().col(5);
  // Klein quadric on s N1 + t N2:  a s² + 2 b s t + c t² = 0 with ⟨·,·⟩ / 2 (Ω counts each term
  // twice).
  const double a = N1.dot(W * N1), b = N1.dot(W * N2), c = N2.dot(W * N2);
  Transversals out;
  const double disc = b * b - a * c;
  out.real = disc >= 0;
  const std::complex<double> sq = std::sqrt(std::complex<double>(disc, 0.0));
  std::array<std::pair<std::complex<double>, std::complex<double>>, 2> st;
  if (std::abs(a) >= std::abs(c)) {  // s = (−b ± √disc)/a · t
    st[0] = {(-b + sq) / a, 1.0};
    st[1] = {(-b - sq) / a, 1.0};
  } else {  // t = (−b ± √disc)/c · s
    st[0] = {1.0, (-b + sq) / c};
    st[1] = {1.0, (-b - sq) / c};
  }
  for (int k = 0; k < 2; ++k) {
    const Vec6c T = st[k].first * N1.cast<std::complex<double>>() +
                    st[k].second * N2.cast<std::complex<double>>();
    // The intersection with line i: X = α p_i + β q_i with ⟨T, X ∧ Y⟩ = 0 for all Y, i.e. the
    // points of line i on T. Dual Plücker matrix of T annihilates its points: T* X = 0.
    Eigen::Matrix<std::complex<double>, 4, 4> Td =
        Eigen::Matrix<std::complex<double>, 4, 4>::Zero();
    // Primal coordinates L_ij → dual L*_kl with (ijkl) an even permutation: L*_01 = L_23, L*_02 =
    // −L_13, L*_03 = L_12, L*_12 = L_03, L*_13 = −L_02, L*_23 = L_01.
    const std::complex<double> d01 = T(5), d02 = -T(4), d03 = T(3), d12 = T(2), d13 = -T(1),
                               d23 = T(0);
    Td(0, 1) = d01;
    Td(0, 2) = d02;
    Td(0, 3) = d03;
    Td(1, 2) = d12;
    Td(1, 3) = d13;
    Td(2, 3) = d23;
    Td = (Td - Td.transpose()).eval();
    std::array<Vec4c, 4> X;
    for (int i = 0; i < 4; ++i) {
      Eigen::Matrix<std::complex<double>, 4, 2> S;
      S.col(0) = Td * P[i].row(0).transpose().cast<std::complex<double>>();
      S.col(1) = Td * P[i].row(1).transpose().cast<std::complex<double>>();
      Eigen::JacobiSVD<Eigen::MatrixXcd> s2(S, Eigen::ComputeFullV);
      const Eigen::Matrix<std::complex<double>, 2, 1> ab = s2.matrixV().col(1);
      X[i] = ab(0) * P[i].row(0).transpose().cast<std::complex<double>>() +
             ab(1) * P[i].row(1).transpose().cast<std::complex<double>>();
    }
    out.line_point_a[k] = X[0];
    out.line_point_b[k] = X[1];
    out.cross_ratio[k] = CrossRatioComplex(X);
  }
  return out;
}

double CrossRatioSpace(const Vector4dList& X, const SpaceInvariantOptions& o) {
  o.Check();
  const Eigen::Matrix4Xd M = StackPoints(X, 4);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(M, Eigen::ComputeFullU);
  STRATVIEW_CHECK(svd.singularValues()(2) <= 1e-6 * svd.singularValues()(0),
                  "the four points are not collinear");
  const Eigen::Matrix<double, 2, 4> G = svd.matrixU().leftCols<2>().transpose();
  Eigen::Matrix<double, 2, 4> y = G * M;
  auto d = [&](int i, int j) { return y(0, i) * y(1, j) - y(1, i) * y(0, j); };
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j)
      STRATVIEW_CHECK(std::abs(d(i, j)) > o.degenerate_tolerance,
                      "points " << i << " and " << j << " coincide");
  return d(2, 0) * d(3, 1) / (d(2, 1) * d(3, 0));
}

double ButterflyInvariant(const Vector3dList& x) {
  STRATVIEW_CHECK(x.size() == 6, "the butterfly needs 6 image points, got " << x.size());
  Eigen::Matrix3Xd M(3, 6);
  for (int i = 0; i < 6; ++i) M.col(i) = x[i];
  M = ConditionHomogeneous(M);
  const Eigen::Vector3d hinge = M.col(0).cross(M.col(1));
  const Eigen::Vector3d p = hinge.cross(M.col(2).cross(M.col(3))),
                        q = hinge.cross(M.col(4).cross(M.col(5)));
  return CrossRatio({M.col(0), M.col(1), p, q});
}

double ButterflyInvariant3D(const Vector4dList& X, const SpaceInvariantOptions& o) {
  o.Check();
  const Eigen::Matrix4Xd M = StackPoints(X, 6);
  STRATVIEW_CHECK(std::abs(Br(M, 0, 1, 2, 3)) <= 1e-7,
                  "points 0, 1, 2, 3 (a wing) are not coplanar");
  STRATVIEW_CHECK(std::abs(Br(M, 0, 1, 4, 5)) <= 1e-7,
                  "points 0, 1, 4, 5 (a wing) are not coplanar");
  // The point of line (i, j) on the plane through 0, 1 and k.
  auto on_hinge = [&](int i, int j, int k) {
    Eigen::Matrix<double, 3, 4> S;
    S.row(0) = M.col(0).transpose();
    S.row(1) = M.col(1).transpose();
    S.row(2) = M.col(k).transpose();
    const Eigen::Vector4d plane = NullVector(S);
    const double ai = plane.dot(M.col(i)), aj = plane.dot(M.col(j));
    STRATVIEW_CHECK(std::abs(ai) + std::abs(aj) > o.degenerate_tolerance,
                    "a wing line lies on the hinge");
    return Eigen::Vector4d(aj * M.col(i) - ai * M.col(j));
  };
  return CrossRatioSpace({M.col(0), M.col(1), on_hinge(2, 3, 4), on_hinge(4, 5, 2)}, o);
}

}  // namespace stratview
