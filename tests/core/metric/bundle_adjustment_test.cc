#include "stratview/metric/bundle_adjustment.h"

#include <gtest/gtest.h>

#include "stratview/base/random.h"
#include "stratview/camera/camera.h"
#include "stratview/metric/upgrade.h"
#include "testing/matchers.h"

namespace stratview {
namespace {

struct Scene {
  Eigen::Matrix3d A;
  Matrix34dList P;
  Vector3dList X;
  std::vector<Observation> obs;
};

Scene MakeScene(Random& rng, int views, int points, double sigma) {
  Scene s;
  s.A = rng.Intrinsics();
  s.A(0, 1) = 0.0;
  for (int i = 0; i < views; ++i) s.P.push_back(rng.CameraWithIntrinsics(s.A));
  for (int p = 0; p < points; ++p) {
    s.X.push_back(rng.PointNearOrigin().head<3>());
    for (int i = 0; i < views; ++i) {
      Eigen::Vector2d x = (s.P[i] * s.X.back().homogeneous()).hnormalized();
      x += Eigen::Vector2d(rng.Normal(0, sigma), rng.Normal(0, sigma));
      s.obs.push_back({i, p, x});
    }
  }
  return s;
}

TEST(BundleAdjustMetric, ReachesTheNoiseLevelAndRecoversSharedIntrinsics) {
  Random rng(121);
  for (int trial = 0; trial < 5; ++trial) {
    const Scene s = MakeScene(rng, 5, 60, 0.5);
    // Start from perturbed intrinsics and points.
    Matrix34dList P0;
    Eigen::Matrix3d A0 = s.A;
    A0(0, 0) *= 1.05;
    A0(1, 1) *= 0.97;
    A0(0, 2) += 10.0;
    for (const auto& P : s.P) {
      const CameraDecomposition d = DecomposeCamera(P);
      P0.push_back(ComposeCamera(A0, d.R, d.T));
    }
    Vector3dList X0 = s.X;
    for (auto& X : X0) X += 0.01 * Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal());
    MetricBundleOptions o;
    o.huber_delta = 2.0;
    const MetricBundleResult r = BundleAdjustMetric(P0, X0, s.obs, o);
    EXPECT_LT(r.final_rms, r.initial_rms);
    // Expected optimum: σ√2 · √(1 − dof/m) with m = 2·300 residuals and dof = 60·3 points +
    // 4·6 poses + 4 intrinsics − 1 scale gauge.
    const double expected = 0.5 * std::sqrt(2.0) * std::sqrt(1.0 - 207.0 / 600.0);
    EXPECT_LT(r.final_rms, 1.1 * expected);
    EXPECT_GT(r.final_rms, 0.9 * expected);
    EXPECT_NEAR(r.A[0](0, 0), s.A(0, 0), 0.02 * s.A(0, 0));
    EXPECT_NEAR(r.A[0](0, 1), 0.0, 1e-9 * s.A(0, 0));  // skew not refined
    for (size_t i = 1; i < r.A.size(); ++i) EXPECT_MATRIX_NEAR(r.A[i], r.A[0], 0.0);
  }
}

TEST(BundleAdjustMetric, AfterTheUpgradeCostsNothingOnExactData) {
  Random rng(122);
  Scene s = MakeScene(rng, 5, 30, 0.0);
  const Eigen::Matrix4d G = rng.SpaceHomography();
  Matrix34dList Q;
  for (const auto& P : s.P) Q.push_back(P * G);
  const MetricUpgrade u = UpgradeConstantIntrinsics(Q);
  ASSERT_EQ(u.status, "ok");
  Vector3dList Xm;
  for (const auto& X : s.X)
    Xm.push_back((u.H.inverse() * (G.inverse() * X.homogeneous())).hnormalized());
  const MetricBundleResult r = BundleAdjustMetric(u.cameras, Xm, s.obs);
  EXPECT_LE(r.initial_rms, 1e-6);
  EXPECT_LE(r.final_rms, 1e-6);
  EXPECT_MATRIX_NEAR(r.A[0], s.A, 1e-8);
}

TEST(BundleAdjustMetric, RejectsBadInput) {
  Random rng(123);
  const Scene s = MakeScene(rng, 2, 5, 0.0);
  std::vector<Observation> bad = s.obs;
  bad[0].camera = 7;
  EXPECT_THROW(BundleAdjustMetric(s.P, s.X, bad), std::invalid_argument);
  MetricBundleOptions o;
  o.huber_delta = -1.0;
  EXPECT_THROW(BundleAdjustMetric(s.P, s.X, s.obs, o), std::invalid_argument);
}

}  // namespace
}  // namespace stratview
