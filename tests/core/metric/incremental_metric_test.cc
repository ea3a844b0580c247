#include "stratview/metric/incremental_metric.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

#include "stratview/base/random.h"
#include "stratview/camera/camera.h"

namespace stratview {
namespace {

// A sweep along x in front of a textured wall (depth 8–12): each point is seen by the views
// whose image it falls in (~15 of 30), with yaw / pitch / roll jitter so that the motion is not
// critical for self-calibration; 640 × 480 images, f = 800, square pixels, zero skew.
struct Sweep {
  Eigen::Matrix3d K;
  std::vector<Eigen::Matrix3d> R;
  Vector3dList t, centres;
  std::vector<Observation> obs;
};

Eigen::Matrix3d Rot(const Eigen::Vector3d& axis_angle) {
  const double a = axis_angle.norm();
  return a > 0.0 ? Eigen::AngleAxisd(a, axis_angle / a).toRotationMatrix()
                 : Eigen::Matrix3d::Identity();
}

Sweep MakeSweep(Random& rng, int views, double sigma) {
  Sweep s;
  s.K << 800.0, 0.0, 320.0, 0.0, 800.0, 240.0, 0.0, 0.0, 1.0;
  const double deg = M_PI / 180.0;
  for (int v = 0; v < views; ++v) {
    const Eigen::Vector3d c(0.5 * v, rng.Uniform(-0.3, 0.3), rng.Uniform(-0.3, 0.3));
    const Eigen::Matrix3d R = Rot(Eigen::Vector3d(
        rng.Uniform(-8.0, 8.0) * deg, rng.Uniform(-8.0, 8.0) * deg, rng.Uniform(-5.0, 5.0) * deg));
    s.R.push_back(R), s.t.push_back(-R * c), s.centres.push_back(c);
  }
  const int points = 60 * views;
  for (int p = 0; p < points; ++p) {
    const Eigen::Vector3d X(rng.Uniform(-6.0, 0.5 * views + 6.0), rng.Uniform(-4.0, 4.0),
                            rng.Uniform(8.0, 12.0));
    for (int v = 0; v < views; ++v) {
      const Eigen::Vector3d y = s.K * (s.R[v] * X + s.t[v]);
      if (y.z() <= 0.0) continue;
      const Eigen::Vector2d x = y.hnormalized();
      if (x.x() < 0.0 || x.x() > 640.0 || x.y() < 0.0 || x.y() > 480.0) continue;
      s.obs.push_back({v, p, x + sigma * Eigen::Vector2d(rng.Normal(), rng.Normal())});
    }
  }
  return s;
}

IncrementalMetricOptions MetricOptions(int after) {
  IncrementalMetricOptions mo;
  mo.upgrade_after_views = after;
  mo.self_calibration.calibration.square_pixels = true;
  mo.self_calibration.bundle.square_pixels = true;
  mo.principal_points = {Eigen::Vector2d(320.0, 240.0)};
  return mo;
}

// The mapper's options for these tests: a 2 px gate, the metric hooks from 10 views on.
IncrementalOptions MapperOptions() {
  IncrementalOptions io;
  io.outlier_threshold = 2.0;
  io.stratum = MetricStratumHooks(MetricOptions(10));
  return io;
}

TEST(MetricStratumHooks, TheMapperLeavesTheProjectiveStratumAndEndsWithOneTrueK) {
  Random rng(3601);
  const int views = 30;
  const Sweep s = MakeSweep(rng, views, 0.3);
  IncrementalOptions io = MapperOptions();
  const ProjectiveReconstruction r = ReconstructProjective(views, s.obs, io);
  ASSERT_EQ(r.status, "ok");
  EXPECT_GE(r.metric_from_views, 10);
  EXPECT_LT(r.metric_from_views, views);
  EXPECT_LT(r.rms, 0.45);  // σ = 0.3: the noise level of a metric fit
  // Every camera is K [R | t] with the same K, and K is the truth.
  const Eigen::Matrix3d K0 = DecomposeCamera(r.cameras[0]).A;
  Eigen::Matrix3Xd est(3, views), truth(3, views);
  for (int v = 0; v < views; ++v) {
    ASSERT_TRUE(r.registered[v]);
    const CameraDecomposition d = DecomposeCamera(r.cameras[v]);
    EXPECT_LE((d.A - K0).norm(), 1e-9 * K0.norm()) << "view " << v;
    est.col(v) = d.center, truth.col(v) = s.centres[v];
  }
  EXPECT_NEAR(K0(0, 0), 800.0, 0.01 * 800.0);
  EXPECT_NEAR(K0(1, 1), 800.0, 0.01 * 800.0);
  EXPECT_NEAR(K0(0, 2), 320.0, 5.0);
  EXPECT_NEAR(K0(1, 2), 240.0, 5.0);
  // The centres are the truth up to a similarity.
  const Eigen::Matrix4d S = Eigen::umeyama(est, truth, true);
  const Eigen::Matrix3Xd aligned = (S.topLeftCorner<3, 3>() * est).colwise() + S.col(3).head<3>();
  const double spread = (truth.colwise() - truth.rowwise().mean()).norm();
  EXPECT_LE((aligned - truth).norm(), 0.01 * spread);
}

// The upgrade on a calibration subset (the default: 200 tracks per view) and on every track end
// in the same metric model: the mapper re-triangulates the other tracks and adjusts them all.
TEST(MetricStratumHooks, TheUpgradeOnATrackSubsetEndsWhereTheUpgradeOnEveryTrackDoes) {
  Random rng(3602);
  const int views = 30;
  const Sweep s = MakeSweep(rng, views, 0.3);
  std::vector<Eigen::Matrix3d> K;
  for (const int per_view : {20, 0}) {
    IncrementalMetricOptions mo = MetricOptions(10);
    mo.upgrade_points_per_view = per_view;  // 20: well below the ~300 tracks a view sees
    IncrementalOptions io = MapperOptions();
    io.stratum = MetricStratumHooks(mo);
    const ProjectiveReconstruction r = ReconstructProjective(views, s.obs, io);
    ASSERT_EQ(r.status, "ok") << per_view;
    EXPECT_GE(r.metric_from_views, 10) << per_view;
    EXPECT_LT(r.rms, 0.45) << per_view;
    for (int v = 0; v < views; ++v) EXPECT_TRUE(r.registered[v]) << per_view;
    K.push_back(DecomposeCamera(r.cameras[0]).A);
    EXPECT_NEAR(K.back()(0, 0), 800.0, 0.01 * 800.0) << per_view;
  }
  EXPECT_NEAR(K[0](0, 0), K[1](0, 0), 0.002 * K[1](0, 0));
  EXPECT_NEAR(K[0](1, 2), K[1](1, 2), 1.0);
}

TEST(MetricStratumHooks, AnUpgradeThatFailsIsRetriedAsTheSetGrowsAndTheResultStaysProjective) {
  Random rng(3602);
  const int views = 30;
  const Sweep s = MakeSweep(rng, views, 0.3);
  IncrementalOptions io = MapperOptions();
  std::vector<int> asked;
  io.stratum.upgrade = [&](const std::vector<int>& v, Matrix34dList*, Vector4dList*,
                           const std::vector<Observation>&) {
    asked.push_back(static_cast<int>(v.size()));
    return false;
  };
  const ProjectiveReconstruction r = ReconstructProjective(views, s.obs, io);
  ASSERT_EQ(r.status, "ok");
  EXPECT_EQ(r.metric_from_views, 0);
  // At 10 views, then each time the registered set has grown by global_ba_ratio (1.25).
  EXPECT_EQ(asked, (std::vector<int>{10, 13, 17, 22, 28}));
}

// The calibrated start (calibrated_focal, COLMAP's way): metric from the initial pair at the
// focal guess, 25 % off; the global adjustments refine K to the truth.
TEST(MetricStratumHooks, ACalibratedStartAtAWrongFocalGuessEndsWithTheTrueK) {
  Random rng(3603);
  const int views = 12;
  const Sweep s = MakeSweep(rng, views, 0.3);
  IncrementalMetricOptions mo = MetricOptions(2);
  mo.calibrated_focal = 1000.0;  // the truth: 800
  IncrementalOptions io = MapperOptions();
  io.stratum = MetricStratumHooks(mo);
  const ProjectiveReconstruction r = ReconstructProjective(views, s.obs, io);
  ASSERT_EQ(r.status, "ok");
  EXPECT_EQ(r.metric_from_views, 2);  // right after the initial pair
  EXPECT_LT(r.rms, 0.45);
  const Eigen::Matrix3d K0 = DecomposeCamera(r.cameras[0]).A;
  for (int v = 0; v < views; ++v) {
    ASSERT_TRUE(r.registered[v]);
    EXPECT_LE((DecomposeCamera(r.cameras[v]).A - K0).norm(), 1e-9 * K0.norm()) << "view " << v;
  }
  EXPECT_NEAR(K0(0, 0), 800.0, 0.01 * 800.0);
  EXPECT_NEAR(K0(0, 2), 320.0, 5.0);
  EXPECT_NEAR(K0(1, 2), 240.0, 5.0);
  // Without a principal-point prior the calibrated start has no K: a clear error.
  mo.principal_points.clear();
  IncrementalOptions bad = MapperOptions();
  bad.stratum = MetricStratumHooks(mo);
  EXPECT_THROW(ReconstructProjective(views, s.obs, bad), std::invalid_argument);
}

TEST(MetricStratumHooks, BadOptionsAreClearErrors) {
  IncrementalMetricOptions mo;
  mo.upgrade_after_views = 2;
  EXPECT_THROW(MetricStratumHooks(mo), std::invalid_argument);
  mo.calibrated_focal = 900.0;  // a calibrated start may upgrade the initial pair
  EXPECT_NO_THROW(MetricStratumHooks(mo));
  mo.upgrade_after_views = 1;
  EXPECT_THROW(MetricStratumHooks(mo), std::invalid_argument);
  mo.upgrade_after_views = 2;
  mo.calibrated_focal = -1.0;
  EXPECT_THROW(MetricStratumHooks(mo), std::invalid_argument);
  mo = IncrementalMetricOptions{};
  mo.upgrade_points_per_view = -1;
  EXPECT_THROW(MetricStratumHooks(mo), std::invalid_argument);
  mo = IncrementalMetricOptions{};
  mo.principal_points = {Eigen::Vector2d(NAN, 1.0)};
  EXPECT_THROW(MetricStratumHooks(mo), std::invalid_argument);
  // Active hooks without their functions.
  IncrementalOptions io;
  io.stratum.upgrade_after_views = 5;
  EXPECT_THROW(io.Check(), std::invalid_argument);
  io.stratum.upgrade_after_views = -1;
  EXPECT_THROW(io.Check(), std::invalid_argument);
}

}  // namespace
}  // namespace stratview
