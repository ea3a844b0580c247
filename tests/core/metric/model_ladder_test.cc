#include "stratview/metric/model_ladder.h"

#include <gtest/gtest.h>

#include <cmath>

#include "stratview/base/random.h"
#include "stratview/camera/camera.h"

namespace stratview::ladder_internal {
namespace {

// Four cameras 5 units from the origin looking at it, 50 points near the origin seen by all.
MetricBundleResult FourViewsOfACloud(Random& rng, std::vector<Observation>* obs) {
  MetricBundleResult b;
  b.final_rms = 0.1;
  for (int v = 0; v < 4; ++v) {
    b.A.push_back(rng.Intrinsics());
    b.distortion.push_back(Eigen::Vector4d::Zero());
    b.R.push_back(rng.Rotation());
    b.t.push_back(Eigen::Vector3d(0, 0, 5));
  }
  for (int p = 0; p < 50; ++p) {
    b.points.push_back(rng.PointNearOrigin().head<3>());
    for (int v = 0; v < 4; ++v) obs->push_back({v, p, Eigen::Vector2d::Zero()});
  }
  return b;
}

TEST(LadderCheirality, AcceptsPointsInFrontAndRejectsAViewFacingAway) {
  Random rng(611);
  std::vector<Observation> obs;
  MetricBundleResult b = FourViewsOfACloud(rng, &obs);
  EXPECT_EQ(BehindFraction(b, obs), 0.0);
  EXPECT_EQ(Rejection(b, obs), "");
  // One point, seen by view 2 only, behind it (0.5 % of the observations): an outlier, still
  // acceptable.
  std::vector<Observation> kept;
  for (const auto& o : obs)
    if (o.point != 0 || o.camera == 2) kept.push_back(o);
  obs = kept;
  b.points[0] = -b.R[2].transpose() * Eigen::Vector3d(0, 0, 6);
  EXPECT_NEAR(BehindFraction(b, obs), 1.0 / 197.0, 1e-15);
  EXPECT_EQ(Rejection(b, obs), "");
  // View 3's centre moved through the cloud: it faces away from every point it sees (49).
  b.t[3] = Eigen::Vector3d(0, 0, -5);
  EXPECT_NEAR(BehindFraction(b, obs), 50.0 / 197.0, 1e-15);
  EXPECT_NE(Rejection(b, obs).find("behind their cameras"), std::string::npos);
  // Degenerate intrinsics are named first.
  b.A[1](0, 0) = -1.0;
  EXPECT_EQ(Rejection(b, obs), "degenerate intrinsics");
  EXPECT_EQ(BehindFraction(b, {}), 0.0);
}

TEST(LadderCheirality, AFitWithEveryPointBehindIsReflectedWithTheSameImages) {
  Random rng(614);
  std::vector<Observation> obs;
  MetricBundleResult b = FourViewsOfACloud(rng, &obs);
  b.distortion[1] = Eigen::Vector4d(-0.1, 0.02, 0.001, -0.002);
  MetricBundleResult flipped = b;
  for (auto& t : flipped.t) t = -t;
  for (auto& X : flipped.points) X = -X;
  EXPECT_EQ(BehindFraction(flipped, obs), 1.0);
  NormalizeDepthSign(&flipped, obs);
  EXPECT_EQ(BehindFraction(flipped, obs), 0.0);
  for (const auto& o : obs)
    EXPECT_LT((flipped.Project(o.camera, flipped.points[o.point]) -
               b.Project(o.camera, b.points[o.point]))
                  .norm(),
              1e-9);
  // A fit mostly in front is left alone.
  const MetricBundleResult before = b;
  NormalizeDepthSign(&b, obs);
  EXPECT_EQ(b.t[2], before.t[2]);
}

TEST(CarriedProblem, PlacesEveryPointAtItsOptimumInTheFitsCameras) {
  Random rng(617);
  std::vector<Observation> obs;
  MetricBundleResult b = FourViewsOfACloud(rng, &obs);
  b.distortion[1] = Eigen::Vector4d(-0.05, 0.01, 0.0, 0.0);
  for (auto& o : obs)
    o.x = b.Project(o.camera, b.points[o.point]) +
          Eigen::Vector2d(rng.Normal(0, 0.5), rng.Normal(0, 0.5));
  // The points handed over in a projective frame (X = H⁻¹ X, cameras P_i H), moved ≈ 0.035.
  const Eigen::Matrix4d H = rng.SpaceHomography();
  Matrix34dList Ps;
  for (const auto& P : b.Cameras()) Ps.push_back(P * H);
  Vector4dList X;
  for (const auto& Y : b.points)
    X.push_back(H.inverse() * (Y + 0.02 * rng.NormalMatrix(3, 1).col(0)).homogeneous());
  const MetricProblem p = CarriedProblem(b, Ps, X, obs);
  ASSERT_EQ(p.X3.size(), b.points.size());
  // Optimal for its undistorted observations (the error in pixels through the linear part of A):
  // the gradient of each point's cost vanishes (central differences); the pixel error is at the
  // noise level.
  const auto un = NormalisedObservations(b, obs);
  auto cost = [&](int point, const Eigen::Vector3d& Y) {
    double c = 0.0;
    for (size_t k = 0; k < obs.size(); ++k)
      if (obs[k].point == point)
        c += (b.A[obs[k].camera].topLeftCorner<2, 2>() *
              ((b.R[obs[k].camera] * Y + b.t[obs[k].camera]).hnormalized() - un[k]->head<2>()))
                 .squaredNorm();
    return c;
  };
  double sq = 0.0;
  for (size_t k = 0; k < p.obs.size(); ++k)
    sq += (b.Project(p.obs[k].camera, p.X3[p.obs[k].point]) - p.obs[k].x).squaredNorm();
  EXPECT_LT(std::sqrt(sq / static_cast<double>(p.obs.size())), 0.6);
  for (size_t j = 0; j < p.X3.size(); ++j) {
    const Eigen::Vector3d Y = p.X3[p.map[j]];
    Eigen::Vector3d g;
    const double h = 1e-6;
    for (int a = 0; a < 3; ++a) {
      const Eigen::Vector3d d = h * Eigen::Vector3d::Unit(a);
      g(a) = (cost(static_cast<int>(j), Y + d) - cost(static_cast<int>(j), Y - d)) / (2 * h);
    }
    // The cost's curvature is ≈ 2·4·(f/5)² ≈ 2·10⁵ px² per unit² (four views at distance 5,
    // f ≈ 800): a gradient below 1e-3 is a point within 10⁻⁸ units (≈ 10⁻⁶ px) of its optimum;
    // the starts are ≈ 3.5·10⁻² units off (a gradient of ≈ 10⁴).
    EXPECT_LT(g.norm(), 1e-3) << "point " << j;
  }
}

// Six views of 200 points (shared A, f = 800), σ = 0.3 px, and `bad` observations moved 15 px
// along x (mismatches); the cameras start from the truth with a 5 % focal error.
struct NoisyScene {
  Matrix34dList truth, start;
  MetricProblem problem;
  std::vector<int> bad;
};
NoisyScene SixViewsWithMismatches(Random& rng, int bad) {
  NoisyScene s;
  Eigen::Matrix3d A;
  A << 800, 0, 320, 0, 800, 240, 0, 0, 1;
  Eigen::Matrix3d A0 = A;
  A0(0, 0) = A0(1, 1) = 840;
  for (int v = 0; v < 6; ++v) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(0.15 * (v - 2.5), Eigen::Vector3d::UnitY()) *
                              Eigen::AngleAxisd(0.05 * v, Eigen::Vector3d::UnitX()).matrix();
    const Eigen::Vector3d t(0, 0, 6);
    s.truth.push_back(ComposeCamera(A, R, t));
    s.start.push_back(ComposeCamera(A0, R, t));
  }
  for (int p = 0; p < 200; ++p) {
    const Eigen::Vector3d X = 1.5 * rng.PointNearOrigin().head<3>();
    s.problem.X3.push_back(X);
    s.problem.map.push_back(p);
    for (int v = 0; v < 6; ++v) {
      const Eigen::Vector2d x = (s.truth[v] * X.homogeneous()).hnormalized() +
                                Eigen::Vector2d(rng.Normal(0, 0.3), rng.Normal(0, 0.3));
      s.problem.source.push_back(static_cast<int>(s.problem.obs.size()));
      s.problem.obs.push_back({v, p, x});
    }
  }
  for (int k = 0; k < bad; ++k) {
    const int o = 6 * (k * 7 % 200) + k % 6;  // distinct points, every view
    s.problem.obs[o].x.x() += 15.0;
    s.bad.push_back(o);
  }
  return s;
}

TEST(RobustMetricFit, DropsMismatchesThenFitsTheRestByLeastSquares) {
  Random rng(612);
  MetricBundleOptions bo;
  bo.shared_intrinsics = true;
  bo.square_pixels = true;
  bo.zero_skew = true;
  NoisyScene s = SixViewsWithMismatches(rng, 12);  // 1 % of 1200
  MetricProblem plain = s.problem;
  const MetricBundleResult lsq = RobustMetricFit(s.start, bo, 0.0, &plain).result.value();
  EXPECT_EQ(plain.outliers, 0);
  MetricProblem& p = s.problem;
  const MetricBundleResult r = RobustMetricFit(s.start, bo, 2.0, &p).result.value();
  // The 12 mismatches are gone (with at most a few borderline inliers), every other observation
  // kept, and the sources still point at the input observations.
  EXPECT_GE(p.outliers, 12);
  EXPECT_LE(p.outliers, 15);
  EXPECT_EQ(p.obs.size() + p.outliers, 1200u);
  EXPECT_EQ(p.outlier_threshold, 2.0);
  for (int b : s.bad) EXPECT_EQ(std::count(p.source.begin(), p.source.end(), b), 0) << b;
  for (size_t k = 0; k < p.obs.size(); ++k)
    EXPECT_EQ(p.obs[k].x, plain.obs[p.source[k]].x) << k;  // unchanged order and values
  // The inliers' RMS is the noise's (σ √2 ≈ 0.42 px); least squares on everything is pulled by
  // the mismatches.
  EXPECT_LT(r.final_rms, 0.5);
  EXPECT_GT(lsq.final_rms, 1.0);
  EXPECT_LT(std::abs(r.A[0](0, 0) - 800.0), std::abs(lsq.A[0](0, 0) - 800.0));
  EXPECT_NEAR(r.A[0](0, 0), 800.0, 8.0);
  // Truncated RMS: the 12+ dropped observations counted at 2 px.
  MetricFit f;
  f.problem = p;
  f.ba = r;
  const double n = static_cast<double>(p.obs.size()), m = static_cast<double>(p.outliers);
  EXPECT_NEAR(TruncatedRms(f), std::sqrt((r.final_rms * r.final_rms * n + 4.0 * m) / (n + m)),
              1e-12);
}

TEST(RobustMetricFit, DropsNothingWhenMoreThanTwoPercentWouldGo) {
  Random rng(613);
  MetricBundleOptions bo;
  bo.shared_intrinsics = true;
  bo.square_pixels = true;
  NoisyScene s = SixViewsWithMismatches(rng, 60);  // 5 %: not a few mismatches, a misfit
  const MetricBundleResult r = RobustMetricFit(s.start, bo, 2.0, &s.problem).result.value();
  EXPECT_EQ(s.problem.outliers, 0);
  EXPECT_EQ(s.problem.obs.size(), 1200u);
  EXPECT_GT(r.final_rms, 1.0);  // the plain fit over everything, for the gate to judge
}

Eigen::Matrix3d EightViewsA() {
  Eigen::Matrix3d A;
  A << 900, 0, 330, 0, 900, 250, 0, 0, 1;
  return A;
}

// Eight views on an arc around 300 points near the origin (shared A = EightViewsA(), distortion
// d); their observations with σ = 0.3 px noise.
MetricBundleResult EightViewsAroundPoints(Random& rng, const Eigen::Vector4d& d,
                                          std::vector<Observation>* obs) {
  MetricBundleResult r;
  for (int v = 0; v < 8; ++v) {
    r.A.push_back(EightViewsA());
    r.distortion.push_back(d);
    r.R.push_back(Eigen::AngleAxisd(0.12 * (v - 3.5), Eigen::Vector3d::UnitY()).matrix());
    r.t.push_back(Eigen::Vector3d(0.3 * (v - 3.5), 0, 6));
  }
  for (int p = 0; p < 300; ++p) {
    r.points.push_back(1.5 * rng.PointNearOrigin().head<3>());
    for (int v = 0; v < 8; ++v)
      obs->push_back({v, p,
                      r.Project(v, r.points.back()) +
                          Eigen::Vector2d(rng.Normal(0, 0.3), rng.Normal(0, 0.3))});
  }
  return r;
}

// Eight views around 300 points (shared A, distortion k1), σ = 0.3 px; views 6 and 7 misplaced
// by the fit (turned 4° and shifted), as a bent projective frame leaves a weakly connected chain.
TEST(ReRegisterMisplacedViews, RegistersTheMisplacedViewsAgainstTheOthers) {
  Random rng(615);
  const Eigen::Matrix3d A = EightViewsA();
  std::vector<Observation> obs;
  MetricBundleResult r = EightViewsAroundPoints(rng, Eigen::Vector4d(-0.05, 0.0, 0.0, 0.0), &obs);
  const MetricBundleResult truth = r;
  for (int v : {6, 7}) {
    r.R[v] = Eigen::AngleAxisd(0.07, Eigen::Vector3d(1, 1, 0).normalized()) * r.R[v];
    r.t[v] += Eigen::Vector3d(0.2, -0.1, 0.3);
  }
  std::vector<double> err;
  for (const auto& o : obs) err.push_back((r.Project(o.camera, r.points[o.point]) - o.x).norm());
  int moved = -1;
  const auto start = ReRegisterMisplacedViews(r, obs, err, 2.0, &moved);
  ASSERT_TRUE(start.has_value());
  EXPECT_EQ(moved, 2);
  const Matrix34dList& P = start->first;
  for (int v = 0; v < 8; ++v) {
    const CameraDecomposition c = DecomposeCamera(P[v]);
    EXPECT_LT((c.A - A).norm(), 1e-9) << v;  // intrinsics kept
    const double angle = Eigen::AngleAxisd(c.R * truth.R[v].transpose()).angle();
    EXPECT_LT(angle, v >= 6 ? 2e-3 : 1e-12) << v;
    EXPECT_LT((c.T - truth.t[v]).norm(), v >= 6 ? 0.02 : 1e-9) << v;
  }
  // Their points are triangulated again: each within noise of the truth's reprojection.
  MetricBundleResult again = truth;
  again.points = start->second;
  double sum = 0.0;
  for (const auto& o : obs)
    sum += (again.Project(o.camera, again.points[o.point]) - o.x).squaredNorm();
  EXPECT_LT(std::sqrt(sum / static_cast<double>(obs.size())), 0.6);
  // A fit with no view misplaced is left alone; so is one with half its views misplaced.
  std::vector<double> even(err.size(), 0.3);
  EXPECT_FALSE(ReRegisterMisplacedViews(truth, obs, even, 2.0, &moved).has_value());
  for (size_t k = 0; k < obs.size(); ++k) even[k] = obs[k].camera < 4 ? 5.0 : 0.3;
  EXPECT_FALSE(ReRegisterMisplacedViews(truth, obs, even, 2.0, &moved).has_value());
}

// The same eight views; view 7 turned half round about its vertical axis through its centre —
// facing away, every point behind it, as a fit from a plane at infinity that put its centre on
// the far side leaves it (castle-P30 photos 22–29).
TEST(ReRegisterViews, RegistersAViewFacingAwayInFrontOfItsPoints) {
  Random rng(616);
  std::vector<Observation> obs;
  MetricBundleResult r = EightViewsAroundPoints(rng, Eigen::Vector4d::Zero(), &obs);
  const MetricBundleResult truth = r;
  // R' = R_y(π) R about the same centre c = −Rᵀt: t' = −R' c.
  const Eigen::Vector3d c = -r.R[7].transpose() * r.t[7];
  r.R[7] = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()) * r.R[7];
  r.t[7] = -r.R[7] * c;
  const std::vector<char> away = FacingAwayViews(r, obs);
  EXPECT_EQ(away, std::vector<char>({0, 0, 0, 0, 0, 0, 0, 1}));
  EXPECT_NEAR(BehindFraction(r, obs), 1.0 / 8.0, 1e-12);
  int moved = -1;
  const auto start = ReRegisterViews(r, obs, away, 2.0, &moved);
  ASSERT_TRUE(start.has_value());
  EXPECT_EQ(moved, 1);
  const CameraDecomposition d = DecomposeCamera(start->first[7]);
  EXPECT_LT(Eigen::AngleAxisd(d.R * truth.R[7].transpose()).angle(), 2e-3);
  EXPECT_LT((d.T - truth.t[7]).norm(), 0.02);
  MetricBundleResult again = truth;
  again.points = start->second;
  EXPECT_EQ(BehindFraction(again, obs), 0.0);
  // Nothing to do, or too much (half the views): no start.
  EXPECT_FALSE(ReRegisterViews(r, obs, std::vector<char>(8, 0), 2.0, &moved).has_value());
  EXPECT_FALSE(ReRegisterViews(r, obs, {1, 1, 1, 1, 0, 0, 0, 0}, 2.0, &moved).has_value());
  EXPECT_THROW(ReRegisterViews(r, obs, {1, 0}, 2.0, &moved), std::invalid_argument);
}

}  // namespace
}  // namespace stratview::ladder_internal
