#include "stratview/metric/model_ladder.h"

#include <gtest/gtest.h>

#include "stratview/base/random.h"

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

}  // namespace
}  // namespace stratview::ladder_internal
