// Plane invariants (seed 001 §3, §7): invariance under random projectivities, change under
// non-projective maps, labelling-free forms, degenerate inputs, covariance vs Monte-Carlo.
#include "stratview/invariants/plane.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>
#include <vector>

#include "stratview/base/random.h"
#include "stratview/invariants/primitives.h"
#include "stratview/invariants/space.h"
#include "stratview/invariants/uncertainty.h"
#include "testing/scale.h"

namespace stratview {
namespace {

Eigen::Matrix3d RandomProjectivity(Random& rng) {
  Eigen::Matrix3d T;
  do {
    T = Eigen::Matrix3d::Identity() + 0.4 * rng.NormalMatrix(3, 3);
    T.row(2) *= 0.3;
    T(2, 2) = 1.0;
  } while (std::abs(T.determinant()) < 0.2);
  return T * rng.Uniform(0.5, 3.0);
}

Eigen::Vector3d RandomPoint(Random& rng) {
  return Eigen::Vector3d(rng.Uniform(-1, 1), rng.Uniform(-1, 1), 1.0);
}

Vector3dList Map(const Eigen::Matrix3d& T, const Vector3dList& x, Random& rng) {
  Vector3dList y;
  for (const auto& p : x) y.push_back(rng.Uniform(-3, 3) * (T * p));  // random scale per point
  return y;
}

Vector3dList MapLines(const Eigen::Matrix3d& T, const Vector3dList& l) {
  Vector3dList y;
  for (const auto& v : l) y.push_back(TransformLine2D(T, v));
  return y;
}

// A non-projective map (radial warp): invariants must change under it.
Vector3dList Warp(const Vector3dList& x) {
  Vector3dList y;
  for (const auto& p : x) {
    const Eigen::Vector2d q = p.hnormalized();
    y.push_back((q * (1.0 + 0.3 * q.squaredNorm())).homogeneous());
  }
  return y;
}

double Rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(a), std::abs(b)); }

TEST(CrossRatio, MatchesEq13AndIsProjectivelyInvariant) {
  Random rng(11);
  for (int t = 0; t < testing::Trials(50); ++t) {
    const Eigen::Vector3d a = RandomPoint(rng),
                          d = Eigen::Vector3d(rng.Uniform(-1, 1), rng.Uniform(-1, 1), 0);
    double X[4];
    Vector3dList x;
    for (double& s : X) {
      s = rng.Uniform(-2, 2);
      x.push_back(a + s * d);
    }
    const double cr = CrossRatio(x);
    EXPECT_LE(Rel(cr, CrossRatio1D(X[0], X[1], X[2], X[3])), 1e-9);
    const Eigen::Matrix3d T = RandomProjectivity(rng);
    EXPECT_LE(Rel(CrossRatio(Map(T, x, rng)), cr), 1e-9);
    // Concurrent lines: the lines through a point and x_i have the same cross ratio as the points.
    const Eigen::Vector3d c(rng.Uniform(-1, 1), rng.Uniform(2, 3), 1.0);
    Vector3dList l;
    for (const auto& p : x) l.push_back(LineThrough(c, p));
    EXPECT_LE(Rel(CrossRatioOfLines(l), cr), 1e-9);
    EXPECT_LE(Rel(CrossRatioOfLines(MapLines(T, l)), cr), 1e-9);
  }
}

TEST(CrossRatio, JInvariantIsLabellingFree) {
  Random rng(12);
  for (int t = 0; t < 20; ++t) {
    const double X[4] = {rng.Uniform(-2, 2), rng.Uniform(-2, 2), rng.Uniform(-2, 2),
                         rng.Uniform(-2, 2)};
    int p[4] = {0, 1, 2, 3};
    const double j0 = JInvariant(CrossRatio1D(X[0], X[1], X[2], X[3]));
    do {
      EXPECT_LE(Rel(JInvariant(CrossRatio1D(X[p[0]], X[p[1]], X[p[2]], X[p[3]])), j0), 1e-9);
    } while (std::next_permutation(p, p + 4));
  }
  EXPECT_NEAR(JInvariant(-1.0), 27.0 / 4.0, 1e-12);  // harmonic
}

TEST(CrossRatio, DegenerateInputIsAClearError) {
  const Vector3dList coincident = {{0, 0, 1}, {1, 0, 1}, {1, 0, 1}, {3, 0, 1}};
  EXPECT_THROW(CrossRatio(coincident), std::invalid_argument);
  const Vector3dList not_collinear = {{0, 0, 1}, {1, 0, 1}, {2, 1, 1}, {3, 0, 1}};
  EXPECT_THROW(CrossRatio(not_collinear), std::invalid_argument);
  EXPECT_THROW(CrossRatio({{0, 0, 1}, {1, 0, 1}}), std::invalid_argument);
  EXPECT_THROW(JInvariant(1.0), std::invalid_argument);
  EXPECT_THROW(CrossRatio1D(1, 1, 2, 3), std::invalid_argument);
}

TEST(PlaneInvariantOptions, OutOfRangeTolerancesAreClearErrors) {
  Random rng(97);
  Vector3dList five;
  for (int k = 0; k < 5; ++k) five.push_back(rng.PointNearOrigin().head<3>());
  EXPECT_NO_THROW(PlaneInvariantOptions().Check());
  for (const auto& [tol, noncol] : std::vector<std::pair<double, double>>{
           {-1e-3, 0.05}, {1.0, 0.05}, {std::nan(""), 0.05}, {1e-10, 0.0}, {1e-10, 1.5}}) {
    PlaneInvariantOptions o;
    o.degenerate_tolerance = tol;
    o.max_noncollinearity = noncol;
    EXPECT_THROW(o.Check(), std::invalid_argument) << tol << ", " << noncol;
    EXPECT_THROW(FivePointInvariants(five, o), std::invalid_argument) << tol << ", " << noncol;
  }
  SpaceInvariantOptions so;
  EXPECT_NO_THROW(so.Check());
  so.degenerate_tolerance = -1;
  EXPECT_THROW(so.Check(), std::invalid_argument);
  Vector4dList six;
  for (int k = 0; k < 6; ++k) six.push_back(rng.PointNearOrigin());
  EXPECT_THROW(SixPointInvariants(six, so), std::invalid_argument);
  EXPECT_THROW(TrySixPointLinePencilJ(six, so), std::invalid_argument);
}

TEST(FivePoints, Eq14InvariantUnderProjectivitiesNotUnderWarps) {
  Random rng(13);
  int changed = 0;
  const int trials = testing::Trials(50);
  for (int t = 0; t < trials; ++t) {
    Vector3dList x;
    for (int k = 0; k < 5; ++k) x.push_back(RandomPoint(rng));
    const Eigen::Vector2d I = FivePointInvariants(x);
    const Eigen::Matrix3d T = RandomProjectivity(rng);
    const Eigen::Vector2d J = FivePointInvariants(Map(T, x, rng));
    EXPECT_LE((I - J).norm() / I.norm(), 1e-9);
    if ((FivePointInvariants(Warp(x)) - I).norm() / I.norm() > 1e-3) ++changed;
    // I1 is the cross ratio of the pencil at x1 through x2, x3, x4, x5 (eq. 14, Figure 4).
    Vector3dList pencil;
    for (int k = 1; k < 5; ++k) pencil.push_back(LineThrough(x[0], x[k]));
    const double cr = CrossRatioOfLines(pencil);
    // |431||521| / (|421||531|) is that cross ratio for the order (x4, x5; x2, x3)…: compare
    // as j-invariants (labelling-free) to stay independent of the ordering convention.
    EXPECT_LE(Rel(JInvariant(cr), JInvariant(I(0))), 1e-9);
    // Five lines: the dual statement, with lines transforming by T⁻ᵀ.
    Vector3dList l;
    for (int k = 0; k < 5; ++k) l.push_back(LineThrough(RandomPoint(rng), RandomPoint(rng)));
    EXPECT_LE((FiveLineInvariants(l) - FiveLineInvariants(MapLines(T, l))).norm() /
                  FiveLineInvariants(l).norm(),
              1e-9);
  }
  EXPECT_EQ(changed, trials);
}

TEST(FivePoints, SymmetricFormIsLabellingFree) {
  Random rng(14);
  for (int t = 0; t < 10; ++t) {
    Vector3dList x;
    for (int k = 0; k < 5; ++k) x.push_back(RandomPoint(rng));
    const auto s0 = SymmetricFivePointInvariants(x);
    std::vector<int> p(5);
    std::iota(p.begin(), p.end(), 0);
    const Eigen::Matrix3d T = RandomProjectivity(rng);
    do {
      Vector3dList y;
      for (int k : p) y.push_back(T * x[k]);
      const auto s = SymmetricFivePointInvariants(y);
      EXPECT_LE((s.j - s0.j).norm() / s0.j.norm(), 1e-9);
      for (int k = 0; k < 5; ++k)
        EXPECT_EQ(p[s.order[k]], s0.order[k]);  // canonical ordering follows labels
    } while (std::next_permutation(p.begin(), p.end()));
    Vector3dList l;
    for (int k = 0; k < 5; ++k) l.push_back(LineThrough(RandomPoint(rng), RandomPoint(rng)));
    Vector3dList l2 = MapLines(T, l);
    std::reverse(l2.begin(), l2.end());
    EXPECT_LE((SymmetricFiveLineInvariants(l).j - SymmetricFiveLineInvariants(l2).j).norm() /
                  SymmetricFiveLineInvariants(l).j.norm(),
              1e-9);
  }
}

TEST(FivePoints, ThreeCollinearIsAClearError) {
  const Vector3dList x = {{0, 0, 1}, {1, 0, 1}, {2, 0, 1}, {0, 1, 1}, {1, 2, 1}};
  try {
    FivePointInvariants(x);
    ADD_FAILURE() << "accepted three collinear points";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("collinear"), std::string::npos) << e.what();
  }
  const Vector3dList l = {
      {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {1, 0, 1}, {0, 1, 2}};  // three through the origin
  EXPECT_THROW(FiveLineInvariants(l), std::invalid_argument);
}

Eigen::Matrix3d RandomEllipse(Random& rng) {
  const double a = rng.Uniform(0.5, 2), b = rng.Uniform(0.5, 2), th = rng.Uniform(0, 3.14);
  const Eigen::Vector2d c(rng.Uniform(-1, 1), rng.Uniform(-1, 1));
  Eigen::Matrix2d R;
  R << std::cos(th), -std::sin(th), std::sin(th), std::cos(th);
  const Eigen::Matrix2d Q =
      R * Eigen::Vector2d(1 / (a * a), 1 / (b * b)).asDiagonal() * R.transpose();
  Eigen::Matrix3d C;
  C.topLeftCorner<2, 2>() = Q;
  C.topRightCorner<2, 1>() = -Q * c;
  C.bottomLeftCorner<1, 2>() = (-Q * c).transpose();
  C(2, 2) = c.dot(Q * c) - 1.0;
  return C;
}

TEST(Conics, Eq15Eq16AndTwoConicInvariantsAreProjective) {
  Random rng(15);
  for (int t = 0; t < testing::Trials(40); ++t) {
    const Eigen::Matrix3d C = RandomEllipse(rng), D = RandomEllipse(rng);
    const Eigen::Vector3d x1 = RandomPoint(rng) * 3, x2 = RandomPoint(rng);
    const Eigen::Vector3d l1 = LineThrough(RandomPoint(rng), RandomPoint(rng)),
                          l2 = LineThrough(RandomPoint(rng), RandomPoint(rng));
    const Eigen::Matrix3d T = RandomProjectivity(rng);
    const double s = rng.Uniform(-3, -0.2);  // conic scale and sign do not matter
    EXPECT_LE(Rel(ConicPointInvariant(C, x1, x2),
                  ConicPointInvariant(s * TransformConic(T, C), T * x1, -2 * (T * x2))),
              1e-9);
    EXPECT_LE(Rel(ConicLineInvariant(C, l1, l2),
                  ConicLineInvariant(s * TransformConic(T, C), TransformLine2D(T, l1),
                                     TransformLine2D(T, l2))),
              1e-9);
    const Eigen::Vector2d I = TwoConicInvariants(C, D),
                          J = TwoConicInvariants(s * TransformConic(T, C), TransformConic(T, D));
    EXPECT_LE((I - J).norm() / I.norm(), 1e-9);
    const Eigen::Vector2d K = TwoConicInvariants(D, C);
    EXPECT_NEAR(K(0), I(1), 1e-9 * std::abs(I(1)));
    // Not invariant under a non-projective change (the conic squashed, the points kept).
    Eigen::Matrix3d W = C;
    W(0, 0) *= 1.5;
    EXPECT_GT(Rel(ConicPointInvariant(W, x1, x2), ConicPointInvariant(C, x1, x2)), 1e-6);
  }
}

TEST(Conics, DegenerateConicsAndPointsOnTheConicAreClearErrors) {
  const Eigen::Matrix3d circle = Eigen::Vector3d(1, 1, -1).asDiagonal();
  EXPECT_THROW(ConicPointInvariant(circle, {1, 0, 1}, {0, 3, 1}),
               std::invalid_argument);                                  // on the conic
  const Eigen::Matrix3d pair = Eigen::Vector3d(1, -1, 0).asDiagonal();  // two lines: singular
  EXPECT_THROW(ConicLineInvariant(pair, {1, 0, 0}, {0, 1, -2}), std::invalid_argument);
  EXPECT_THROW(TwoConicInvariants(circle, pair), std::invalid_argument);
  Eigen::Matrix3d skew = circle;
  skew(0, 1) = 1.0;
  EXPECT_THROW(ConicPointInvariant(skew, {0, 0, 1}, {3, 0, 1}), std::invalid_argument);
}

TEST(Conics, FitConicRecoversTheConicAndRejectsFourCollinear) {
  Random rng(16);
  const Eigen::Matrix3d C = RandomEllipse(rng);
  Vector3dList x;
  for (int k = 0; k < 8; ++k) {
    // Points of the conic: intersect random lines through its centre with it.
    const Eigen::Vector2d c = -C.topLeftCorner<2, 2>().inverse() * C.topRightCorner<2, 1>();
    const double th = rng.Uniform(0, 6.28);
    const Eigen::Vector2d d(std::cos(th), std::sin(th));
    const double q = d.dot(C.topLeftCorner<2, 2>() * d),
                 r = c.homogeneous().dot(C * c.homogeneous());
    x.push_back((c + std::sqrt(-r / q) * d).homogeneous());
  }
  const Eigen::Matrix3d F = FitConic(x);
  EXPECT_LE(std::min((F / F.norm() - C / C.norm()).norm(), (F / F.norm() + C / C.norm()).norm()),
            1e-9);
  EXPECT_THROW(FitConic({{0, 0, 1}, {1, 0, 1}, {2, 0, 1}, {3, 0, 1}, {0, 1, 1}}),
               std::invalid_argument);
}

TEST(Transformations, ClassifyAndEstimateEachStratum) {
  Random rng(17);
  const double th = 0.7;
  Eigen::Matrix3d E;
  E << std::cos(th), -std::sin(th), 2, std::sin(th), std::cos(th), -1, 0, 0, 1;
  Eigen::Matrix3d S = E;
  S.topLeftCorner<2, 2>() *= 2.5;
  Eigen::Matrix3d A = S;
  A(0, 1) += 0.3;
  const Eigen::Matrix3d P = RandomProjectivity(rng);
  EXPECT_EQ(ClassifyTransform(3.0 * E), Stratum::euclidean);
  EXPECT_EQ(ClassifyTransform(S), Stratum::similarity);
  EXPECT_EQ(ClassifyTransform(A), Stratum::affine);
  EXPECT_EQ(ClassifyTransform(P), Stratum::projective);
  for (const auto& [T, st] :
       std::vector<std::pair<Eigen::Matrix3d, Stratum>>{{E, Stratum::euclidean},
                                                        {S, Stratum::similarity},
                                                        {A, Stratum::affine},
                                                        {P, Stratum::projective}}) {
    Vector3dList a, b;
    for (int k = 0; k < 10; ++k) {
      a.push_back(RandomPoint(rng));
      b.push_back(T * a.back());
    }
    const Eigen::Matrix3d Te = EstimateTransform2D(a, b, st);
    EXPECT_LE((Te / Te(2, 2) - T / T(2, 2)).norm(), 1e-9) << StratumName(st);
    EXPECT_EQ(ClassifyTransform(Te, 1e-7), st) << StratumName(st);
  }
  EXPECT_THROW(EstimateTransform2D({{0, 0, 1}, {1, 0, 1}}, {{0, 0, 1}, {1, 0, 1}}, Stratum::affine),
               std::invalid_argument);
  // The optional forms: degenerate samples give std::nullopt, bad input still throws.
  const Vector3dList line{{0, 0, 1}, {1, 1, 1}, {2, 2, 1}}, pts{{0, 0, 1}, {1, 0, 1}, {0, 1, 1}};
  EXPECT_FALSE(TryEstimateTransform2D(line, pts, Stratum::affine).has_value());  // collinear
  EXPECT_FALSE(TryEstimateTransform2D(Vector3dList(3, {1, 1, 1}), pts, Stratum::similarity)
                   .has_value());  // coincident
  const std::optional<Eigen::Matrix3d> Ta = TryEstimateTransform2D(pts, line, Stratum::affine);
  ASSERT_TRUE(Ta.has_value());  // onto a line is a (singular) affine map: not degenerate here
  EXPECT_EQ(*Ta, EstimateTransform2D(pts, line, Stratum::affine));
  EXPECT_THROW(
      TryEstimateTransform2D(line, Vector3dList(pts.begin(), pts.begin() + 2), Stratum::affine),
      std::invalid_argument);  // lengths differ
  EXPECT_THROW(
      TryEstimateTransform2D({{0, 0, 1}, {1, 0, 1}}, {{0, 0, 1}, {1, 0, 1}}, Stratum::affine),
      std::invalid_argument);  // too few points
  Vector4dList plane, space;
  for (int k = 0; k < 6; ++k) {
    plane.emplace_back(k, k * k, 0.0, 1.0);  // coplanar (z = 0)
    space.emplace_back(k, k * k, k * k * k, 1.0);
  }
  EXPECT_FALSE(TryEstimateTransform3D(plane, space, Stratum::projective).has_value());
  EXPECT_FALSE(TryEstimateTransform3D(plane, space, Stratum::affine).has_value());
  EXPECT_THROW(EstimateTransform3D(plane, space, Stratum::projective), std::invalid_argument);
  const std::optional<Eigen::Matrix4d> Ts = TryEstimateTransform3D(space, space, Stratum::affine);
  ASSERT_TRUE(Ts.has_value());
  EXPECT_LE((*Ts / (*Ts)(3, 3) - Eigen::Matrix4d::Identity()).norm(), 1e-9);
  EXPECT_THROW(
      TryEstimateTransform3D(Vector4dList(space.begin(), space.begin() + 3),
                             Vector4dList(space.begin(), space.begin() + 3), Stratum::affine),
      std::invalid_argument);  // too few points
  EXPECT_THROW(ClassifyTransform(Eigen::Matrix3d::Zero()), std::invalid_argument);
  EXPECT_EQ(StratumFromName("affine"), Stratum::affine);
  EXPECT_THROW(StratumFromName("conformal"), std::invalid_argument);
}

// First-order covariance of the five-point invariants vs Monte-Carlo (σ = 0.01 on unit-scale
// points).
TEST(Uncertainty, FivePointCovarianceMatchesMonteCarlo) {
  Random rng(18);
  Vector3dList x;
  for (int k = 0; k < 5; ++k) x.push_back(RandomPoint(rng) * 1.0);
  Eigen::VectorXd flat(10);
  for (int k = 0; k < 5; ++k) flat.segment<2>(2 * k) = x[k].hnormalized();
  const FlatFunction f = [](const Eigen::VectorXd& v) {
    Vector3dList p;
    for (int k = 0; k < 5; ++k) p.push_back(v.segment<2>(2 * k).homogeneous());
    return Eigen::VectorXd(FivePointInvariants(p));
  };
  const double sigma = 0.002;
  const Uncertain u = PropagateCovariance(f, flat, IsotropicCovariance(10, sigma));
  const int n = testing::Trials(4000, 1000);
  Eigen::MatrixXd samples(2, n);
  for (int s = 0; s < n; ++s) {
    Eigen::VectorXd v = flat;
    for (int k = 0; k < 10; ++k) v(k) += rng.Normal(0, sigma);
    samples.col(s) = f(v);
  }
  const Eigen::Vector2d mean = samples.rowwise().mean();
  const Eigen::MatrixXd c = samples.colwise() - mean;
  const Eigen::Matrix2d mc = c * c.transpose() / (n - 1);
  for (int k = 0; k < 2; ++k)
    EXPECT_NEAR(std::sqrt(mc(k, k)), std::sqrt(u.covariance(k, k)),
                0.10 * std::sqrt(u.covariance(k, k)))
        << k;
  EXPECT_THROW(PropagateCovariance(f, flat, Eigen::MatrixXd::Identity(3, 3)),
               std::invalid_argument);
  // The non-throwing form: the same where f is defined, none where it is not (at x or next to
  // it), and still an error for a bad covariance.
  const std::optional<Uncertain> t =
      TryPropagateCovariance(f, flat, IsotropicCovariance(10, sigma));
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->value, u.value);
  EXPECT_EQ(t->covariance, u.covariance);
  auto undefined_right_of = [](double edge) {
    return [edge](const Eigen::VectorXd& v) {
      return v(0) > edge ? Eigen::VectorXd::Constant(1, std::nan("")).eval()
                         : Eigen::VectorXd::Constant(1, v(0) * v(0)).eval();
    };
  };
  const Eigen::VectorXd one = Eigen::VectorXd::Constant(1, 1.0);
  EXPECT_FALSE(TryPropagateCovariance(undefined_right_of(0.5), one, IsotropicCovariance(1, 0.1)));
  EXPECT_FALSE(TryPropagateCovariance(undefined_right_of(1.0), one, IsotropicCovariance(1, 0.1)));
  EXPECT_THROW(PropagateCovariance(undefined_right_of(1.0), one, IsotropicCovariance(1, 0.1)),
               std::invalid_argument);
  const std::optional<Uncertain> sq =
      TryPropagateCovariance(undefined_right_of(2.0), one, IsotropicCovariance(1, 0.1));
  ASSERT_TRUE(sq.has_value());
  EXPECT_NEAR(sq->covariance(0, 0), 4.0 * 0.01, 1e-9);  // (d x²/dx)² σ²
  EXPECT_THROW(TryPropagateCovariance(f, flat, Eigen::MatrixXd::Identity(3, 3)),
               std::invalid_argument);
}

}  // namespace
}  // namespace stratview
