// Space invariants (seed 001 §9–§11) and two-view forms (§12–§13): invariance under random
// space homographies, the independence of the six-point triple, degenerate configurations, and
// equality of the two-view formulas with the 3D values on random scenes.
#include "stratview/invariants/space.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "stratview/base/decompositions.h"
#include "stratview/base/homogeneous.h"
#include "stratview/base/random.h"
#include "stratview/invariants/two_view_invariants.h"
#include "stratview/invariants/uncertainty.h"
#include "stratview/projective/two_view.h"
#include "testing/scale.h"

namespace stratview {
namespace {

Vector4dList RandomPoints(Random& rng, int n) {
  Vector4dList X;
  for (int k = 0; k < n; ++k) X.push_back(rng.PointNearOrigin());
  return X;
}

Vector4dList Map(const Eigen::Matrix4d& H, const Vector4dList& X, Random& rng) {
  Vector4dList Y;
  for (const auto& p : X) Y.push_back(rng.Uniform(0.3, 3) * (H * p));
  return Y;
}

std::vector<SpaceLine> RandomLines(Random& rng, int n) {
  std::vector<SpaceLine> L;
  for (int k = 0; k < n; ++k) L.push_back({rng.PointNearOrigin(), rng.PointNearOrigin()});
  return L;
}

double Rel(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).norm() / std::max(a.norm(), b.norm());
}

TEST(SixPoints, InvariantUnderSpaceHomographiesAndIndependent) {
  Random rng(21);
  for (int t = 0; t < testing::Trials(40); ++t) {
    const Vector4dList X = RandomPoints(rng, 6);
    const Eigen::Matrix4d H = rng.SpaceHomography();
    const Vector4dList Y = Map(H, X, rng);
    EXPECT_LE(Rel(SixPointInvariants(X), SixPointInvariants(Y)), 1e-9);
    EXPECT_LE(std::abs(SixPointInvariantEq17(X) - SixPointInvariantEq17(Y)) /
                  std::abs(SixPointInvariantEq17(X)),
              1e-9);
    EXPECT_LE(Rel(SixPointCanonicalFrameInvariants(X), SixPointCanonicalFrameInvariants(Y)), 1e-9);
    EXPECT_LE(Rel(SymmetricSixPointInvariants(X), SymmetricSixPointInvariants(Y)), 1e-9);
    // The canonical frame maps the first five points where §10.1 says.
    const Eigen::Matrix4d F = CanonicalFrame(Vector4dList(X.begin(), X.begin() + 5));
    for (int k = 0; k < 4; ++k)
      EXPECT_LE(RelativeErrorUpToScale(F * X[k], Eigen::Vector4d::Unit(k)), 1e-9);
    EXPECT_LE(RelativeErrorUpToScale(F * X[4], Eigen::Vector4d::Ones()), 1e-9);
    // Three independent invariants: the Jacobian w.r.t. the 18 coordinates has rank 3.
    Eigen::VectorXd flat(18);
    for (int k = 0; k < 6; ++k) flat.segment<3>(3 * k) = X[k].head<3>();
    const FlatFunction f = [](const Eigen::VectorXd& v) {
      Vector4dList P;
      for (int k = 0; k < 6; ++k) P.push_back(v.segment<3>(3 * k).homogeneous());
      return Eigen::VectorXd(SixPointInvariants(P));
    };
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(NumericJacobian(f, flat));
    EXPECT_GT(svd.singularValues()(2), 1e-6 * svd.singularValues()(0));
  }
}

TEST(SixPoints, SymmetricFormIsLabellingFreeAndAffineMapsAreNotEnough) {
  Random rng(22);
  const Vector4dList X = RandomPoints(rng, 6);
  std::vector<int> p(6);
  std::iota(p.begin(), p.end(), 0);
  const auto s0 = SymmetricSixPointInvariants(X);
  int count = 0;
  do {
    if (count++ % 37 != 0) continue;  // a spread of the 720 labellings
    Vector4dList Y;
    for (int k : p) Y.push_back(X[k]);
    EXPECT_LE(Rel(SymmetricSixPointInvariants(Y), s0), 1e-9);
  } while (std::next_permutation(p.begin(), p.end()));
  // Not invariant under a non-projective warp of space.
  Vector4dList W;
  for (const auto& x : X)
    W.push_back((x.head<3>() * (1 + 0.2 * x.head<3>().squaredNorm())).homogeneous());
  EXPECT_GT(Rel(SixPointInvariants(W), SixPointInvariants(X)), 1e-4);
}

TEST(SixPoints, DegenerateConfigurationsAreClearErrors) {
  Vector4dList X = {{0, 0, 0, 1}, {1, 0, 0, 1}, {0, 1, 0, 1},
                    {1, 1, 0, 1}, {0, 0, 1, 1}, {1, 2, 3, 1}};
  EXPECT_THROW(SixPointInvariants(X), std::invalid_argument);  // four coplanar
  X[3] = {2, 0, 0, 1};                                         // three collinear
  EXPECT_THROW(SixPointInvariants(X), std::invalid_argument);
  EXPECT_THROW(SixPointInvariants(Vector4dList(X.begin(), X.begin() + 5)), std::invalid_argument);
}

TEST(SixPoints, TheNonThrowingPencilFormAgreesAndReturnsNoneForDegenerateSets) {
  Random rng(23);
  for (int trial = 0; trial < 20; ++trial) {
    const Vector4dList X = RandomPoints(rng, 6);
    const auto j = TrySixPointLinePencilJ(X);
    ASSERT_TRUE(j.has_value());
    EXPECT_EQ(*j, SixPointLinePencilJ(X));
  }
  Vector4dList X = {{0, 0, 0, 1}, {1, 0, 0, 1}, {0, 1, 0, 1},
                    {1, 1, 0, 1}, {0, 0, 1, 1}, {1, 2, 3, 1}};
  EXPECT_FALSE(TrySixPointLinePencilJ(X).has_value());  // four coplanar
  EXPECT_THROW(SixPointLinePencilJ(X), std::invalid_argument);
  X[3] = {2, 0, 0, 1};  // three collinear
  EXPECT_FALSE(TrySixPointLinePencilJ(X).has_value());
  X[3] = {std::nan(""), 0, 0, 1};
  EXPECT_FALSE(TrySixPointLinePencilJ(X).has_value());
  X[3] = Eigen::Vector4d::Zero();
  EXPECT_FALSE(TrySixPointLinePencilJ(X).has_value());
  EXPECT_THROW(TrySixPointLinePencilJ(Vector4dList(X.begin(), X.begin() + 5)),
               std::invalid_argument);
}

TEST(FourLines, InvariantVectorUnderHomographiesPointsOrPlanes) {
  Random rng(23);
  for (int t = 0; t < testing::Trials(40); ++t) {
    const std::vector<SpaceLine> L = RandomLines(rng, 4);
    const auto r = FourLineInvariants(L);
    ASSERT_FALSE(r.degenerate) << r.description;
    const Eigen::Matrix4d H = rng.SpaceHomography();
    std::vector<SpaceLine> M, planes;
    for (const auto& l : L) {
      // Another pair of points on the same line, mapped by H.
      const Eigen::Vector4d a = rng.Uniform(0.5, 2) * l.a + rng.Uniform(-1, 1) * l.b,
                            b = rng.Uniform(-1, 1) * l.a + rng.Uniform(0.5, 2) * l.b;
      M.push_back({H * a, H * b});
      // The same line as two planes through it.
      Eigen::Matrix<double, 2, 4> S;
      S << l.a.transpose(), l.b.transpose();
      Eigen::JacobiSVD<Eigen::MatrixXd> svd(S, Eigen::ComputeFullV);
      planes.push_back({svd.matrixV().col(2), svd.matrixV().col(2) + svd.matrixV().col(3)});
    }
    EXPECT_LE(Rel(FourLineInvariants(M).invariant, r.invariant), 1e-9);
    EXPECT_LE(Rel(FourLineInvariants(planes, LineRepresentation::planes).invariant, r.invariant),
              1e-9);
    // §11.4: the transversals meet all four lines; their cross ratios are projective invariants.
    const Transversals tr = FourLineTransversals(L), tr2 = FourLineTransversals(M);
    std::array<std::complex<double>, 2> a = tr.cross_ratio, b = tr2.cross_ratio;
    auto key = [](std::complex<double> z) { return std::make_pair(z.real(), z.imag()); };
    std::sort(a.begin(), a.end(), [&](auto u, auto v) { return key(u) < key(v); });
    std::sort(b.begin(), b.end(), [&](auto u, auto v) { return key(u) < key(v); });
    for (int k = 0; k < 2; ++k)
      EXPECT_LE(std::abs(a[k] - b[k]) / std::abs(a[k]), 1e-9) << a[k] << " " << b[k];
  }
}

TEST(FourLines, DegenerateConfigurationsAreNamed) {
  const Eigen::Vector4d o(0, 0, 0, 1), ex(1, 0, 0, 1), ey(0, 1, 0, 1), exy(1, 1, 0, 1),
      ez(0, 0, 1, 1);
  // Three coplanar lines (in z = 0) and a general fourth.
  std::vector<SpaceLine> L = {
      {o, ex}, {o, ey}, {ex, ey}, {Eigen::Vector4d(0.3, 0.2, 1, 1), Eigen::Vector4d(2, -1, 3, 1)}};
  auto r = FourLineInvariants(L);
  EXPECT_TRUE(r.degenerate);
  EXPECT_EQ(r.configuration, FourLineConfiguration::three_coplanar) << r.description;
  // The same lines given as planes: the dual configuration is "three concurrent" in plane terms,
  // but it is the same geometry — we name the geometry.
  std::vector<SpaceLine> P;
  for (const auto& l : L) {
    Eigen::Matrix<double, 2, 4> S;
    S << l.a.transpose(), l.b.transpose();
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(S, Eigen::ComputeFullV);
    P.push_back({svd.matrixV().col(2), svd.matrixV().col(3)});
  }
  EXPECT_EQ(FourLineInvariants(P, LineRepresentation::planes).configuration,
            FourLineConfiguration::three_coplanar);
  // Three concurrent lines (through o, not coplanar).
  L = {{o, ex}, {o, ey}, {o, ez}, {Eigen::Vector4d(0.3, 0.2, 1, 1), Eigen::Vector4d(2, -1, 3, 1)}};
  EXPECT_EQ(FourLineInvariants(L).configuration, FourLineConfiguration::three_concurrent);
  // One line meeting the other three (which are pairwise skew).
  const SpaceLine m{o, ex};
  L = {m,
       {Eigen::Vector4d(0.2, 0, 0, 1), Eigen::Vector4d(0.2, 1, 1, 1)},
       {Eigen::Vector4d(0.5, 0, 0, 1), Eigen::Vector4d(0.5, -1, 2, 1)},
       {Eigen::Vector4d(0.8, 0, 0, 1), Eigen::Vector4d(0.8, 2, -1, 1)}};
  r = FourLineInvariants(L);
  EXPECT_EQ(r.configuration, FourLineConfiguration::one_meets_three) << r.description;
  EXPECT_THROW(FourLineTransversals(L), std::invalid_argument);
  // A line meeting only two others is not degenerate: two components vanish.
  L[3] = {Eigen::Vector4d(0.8, 0.1, 0, 1), Eigen::Vector4d(0.8, 2, -1, 1)};
  r = FourLineInvariants(L);
  EXPECT_FALSE(r.degenerate) << r.description;
  EXPECT_EQ((r.invariant.array().abs() < 1e-9).count(), 2);
  EXPECT_THROW(FourLineInvariants({{o, o}, {o, ex}, {o, ey}, {ex, ey}}),
               std::invalid_argument);  // not a line
}

TEST(Butterfly, OneViewEqualsTheSpaceInvariant) {
  Random rng(24);
  for (int t = 0; t < testing::Trials(30); ++t) {
    // Hinge along two random points; a wing point pair in each of two planes through the hinge.
    const Eigen::Vector3d A = rng.PointNearOrigin().head<3>(), B = rng.PointNearOrigin().head<3>();
    const Eigen::Vector3d u = rng.PointNearOrigin().head<3>(), w = rng.PointNearOrigin().head<3>();
    auto in_plane = [&](const Eigen::Vector3d& dir) {
      return Eigen::Vector4d(
          (A + rng.Uniform(-1, 1) * (B - A) + rng.Uniform(0.3, 1) * dir).homogeneous());
    };
    const Vector4dList X = {A.homogeneous(), B.homogeneous(), in_plane(u),
                            in_plane(u),     in_plane(w),     in_plane(w)};
    const double I3 = ButterflyInvariant3D(X);
    const Matrix3x4d P = rng.Camera();
    Vector3dList x;
    for (const auto& p : X) x.push_back(P * p);
    EXPECT_LE(std::abs(ButterflyInvariant(x) - I3) / std::abs(I3), 1e-9);
    EXPECT_LE(
        std::abs(ButterflyInvariant3D(Map(rng.SpaceHomography(), X, rng)) - I3) / std::abs(I3),
        1e-9);
  }
  Vector4dList bad = {{0, 0, 0, 1}, {1, 0, 0, 1}, {0, 1, 0, 1},
                      {0, 1, 1, 1}, {0, 0, 1, 1}, {1, 1, 1, 1}};
  EXPECT_THROW(ButterflyInvariant3D(bad), std::invalid_argument);  // wings not planar
}

struct TwoViews {
  Matrix3x4d P1, P2;
  Eigen::Matrix3d F;
};
TwoViews MakeViews(Random& rng) {
  TwoViews v{rng.Camera(), rng.Camera(), Eigen::Matrix3d::Zero()};
  v.F = FundamentalFromProjections(v.P1, v.P2);
  return v;
}

TEST(TwoView, CarlssonFormulasEqualTheSpaceInvariants) {
  Random rng(25);
  for (int t = 0; t < testing::Trials(40); ++t) {
    const TwoViews v = MakeViews(rng);
    // Four lines: their images, then eq. (22) via eq. (23) — any scale of F, of each line.
    const std::vector<SpaceLine> L = RandomLines(rng, 4);
    Vector3dList l1, l2;
    for (const auto& l : L) {
      l1.push_back(rng.Uniform(-2, 2) * (v.P1 * l.a).cross(v.P1 * l.b));
      l2.push_back(rng.Uniform(-2, 2) * (v.P2 * l.a).cross(v.P2 * l.b));
    }
    const Eigen::Vector3d I3d = FourLineInvariants(L).invariant;
    EXPECT_LE(Rel(FourLineInvariantsTwoView(-3.0 * v.F, l1, l2), I3d), 1e-9);
    // Lemma 11.10: the plane pair reconstructs the same line (same invariants).
    std::vector<SpaceLine> Lp;
    for (int k = 0; k < 4; ++k) Lp.push_back(LineFromTwoViews(v.P1, l1[k], v.P2, l2[k]));
    EXPECT_LE(Rel(FourLineInvariants(Lp, LineRepresentation::planes).invariant, I3d), 1e-9);
    // Six points: eq. (25) and relabellings vs the 3D eq. 24-type values.
    const Vector4dList X = RandomPoints(rng, 6);
    Vector3dList x1, x2;
    for (const auto& p : X) {
      x1.push_back(rng.Uniform(0.5, 2) * (v.P1 * p));
      x2.push_back(rng.Uniform(0.5, 2) * (v.P2 * p));
    }
    EXPECT_LE(Rel(SixPointInvariantsTwoView(v.F, x1, x2), SixPointInvariants(X)), 1e-9);
    // Gros–Quan constructions vs their space counterparts.
    EXPECT_LE(Rel(SixPointsGrosQuanInvariants(v.F, x1, x2), SixPointsGrosQuanInvariants3D(X)),
              1e-9);
    const Vector4dList X4(X.begin(), X.begin() + 4);
    EXPECT_LE(std::abs(FourPointsOneLineInvariant(v.F, Vector3dList(x1.begin(), x1.begin() + 4),
                                                  Vector3dList(x2.begin(), x2.begin() + 4), l1[0],
                                                  l2[0]) -
                       FourPointsOneLineInvariant3D(X4, L[0])) /
                  std::abs(FourPointsOneLineInvariant3D(X4, L[0])),
              1e-9);
    EXPECT_LE(
        Rel(ThreePointsTwoLinesInvariants(v.F, Vector3dList(x1.begin(), x1.begin() + 3),
                                          Vector3dList(x2.begin(), x2.begin() + 3), {l1[0], l1[1]},
                                          {l2[0], l2[1]}),
            ThreePointsTwoLinesInvariants3D(Vector4dList(X.begin(), X.begin() + 3), {L[0], L[1]})),
        1e-9);
  }
}

TEST(TwoView, CoplanarityTestSeparatesCoplanarFromGeneralQuadruples) {
  Random rng(26);
  for (int t = 0; t < testing::Trials(30); ++t) {
    const TwoViews v = MakeViews(rng);
    const Vector4dList X = RandomPoints(rng, 3);
    Vector4dList Q = X;
    Q.push_back(0.3 * X[0] + 0.5 * X[1] + 0.2 * X[2]);  // in the plane of the three
    Vector3dList a, b;
    for (const auto& p : Q) {
      a.push_back(v.P1 * p);
      b.push_back(v.P2 * p);
    }
    const CoplanarityResult c = CoplanarityTest(v.F, a, b);
    EXPECT_TRUE(c.coplanar) << c.transfer_error;
    EXPECT_LE(c.transfer_error, 1e-6);
    const Eigen::Vector4d off = rng.PointNearOrigin();
    a[3] = v.P1 * off;
    b[3] = v.P2 * off;
    EXPECT_FALSE(CoplanarityTest(v.F, a, b).coplanar);
  }
  EXPECT_THROW(
      CoplanarityTest(Eigen::Matrix3d::Identity(), {{0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}},
                      {{0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}}),
      std::invalid_argument);  // F of rank 3
}

}  // namespace
}  // namespace stratview
