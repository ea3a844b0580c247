#include "stratview/projective/incremental.h"

#include <gtest/gtest.h>

#include "stratview/base/homogeneous.h"
#include "stratview/base/random.h"
#include "stratview/projective/two_view.h"
#include "testing/matchers.h"

namespace stratview {
namespace {

struct Tracks {
  Matrix34dList P;
  Vector4dList X;
  std::vector<Observation> obs;
};

Tracks MakeTracks(Random& rng, int views, int points, double sigma) {
  Tracks t;
  const Eigen::Matrix3d A = rng.Intrinsics();
  for (int v = 0; v < views; ++v) t.P.push_back(rng.CameraWithIntrinsics(A));
  for (int p = 0; p < points; ++p) t.X.push_back(rng.PointNearOrigin());
  for (int v = 0; v < views; ++v)
    for (int p = 0; p < points; ++p) {
      const Eigen::Vector3d x = t.P[v] * t.X[p];
      t.obs.push_back({v, p, x.hnormalized() + sigma * Eigen::Vector2d(rng.Normal(), rng.Normal())});
    }
  return t;
}

TEST(ReconstructProjective, NoiseFreeTracksGiveTheCamerasUpToOneSpaceHomography) {
  Random rng(401);
  for (int trial = 0; trial < 5; ++trial) {
    const Tracks t = MakeTracks(rng, 6, 40, 0.0);
    const ProjectiveReconstruction r = ReconstructProjective(6, t.obs);
    ASSERT_EQ(r.status, "ok");
    EXPECT_LE(r.rms, 1e-6);
    // Every pair has the fundamental matrix of the truth.
    for (int i = 0; i < 6; ++i)
      for (int j = i + 1; j < 6; ++j)
        EXPECT_LE(RelativeErrorUpToScale(FundamentalFromProjections(r.cameras[i], r.cameras[j]),
                                         FundamentalFromProjections(t.P[i], t.P[j])),
                  1e-6);
    for (bool b : r.triangulated) EXPECT_TRUE(b);
  }
}

TEST(ReconstructProjective, NoisyTracksReachTheNoiseLevel) {
  Random rng(402);
  const Tracks t = MakeTracks(rng, 8, 100, 1.0);
  const ProjectiveReconstruction r = ReconstructProjective(8, t.obs);
  ASSERT_EQ(r.status, "ok");
  // At the maximum-likelihood fit, E[Σ‖r‖²] = σ² (2·#obs − #params) with #params = 11·8 − 15
  // (projective gauge) + 3·100: the RMS of the 2-D residual is σ √((1600 − 373)/800) ≈ 1.238σ.
  const double expected = std::sqrt((1600.0 - 373.0) / 800.0);
  EXPECT_NEAR(r.rms, expected, 0.05 * expected);
  EXPECT_EQ(r.UsableObservations(t.obs).size(), t.obs.size());
}

TEST(ReconstructProjective, DropsMismatchedObservationsAsOutliers) {
  Random rng(405);
  Tracks t = MakeTracks(rng, 6, 80, 0.5);
  std::vector<bool> corrupted(t.obs.size(), false);
  for (size_t k = 0; k < t.obs.size(); k += 17) {  // ~6 % mismatches, 20–60 px off
    const double a = rng.Uniform(0.0, 6.283), d = rng.Uniform(20.0, 60.0);
    t.obs[k].x += d * Eigen::Vector2d(std::cos(a), std::sin(a));
    corrupted[k] = true;
  }
  IncrementalOptions o;
  o.outlier_threshold = 3.0;
  const ProjectiveReconstruction r = ReconstructProjective(6, t.obs, o);
  ASSERT_EQ(r.status, "ok");
  int caught = 0, false_alarms = 0;
  for (size_t k = 0; k < t.obs.size(); ++k) {
    const bool used = r.inlier[k] && r.triangulated[t.obs[k].point];
    if (corrupted[k] && !used) ++caught;
    if (!corrupted[k] && !used) ++false_alarms;
  }
  int n_corrupted = 0;
  for (bool c : corrupted) n_corrupted += c ? 1 : 0;
  EXPECT_EQ(caught, n_corrupted) << "false alarms " << false_alarms << " of " << t.obs.size();
  EXPECT_LE(false_alarms, static_cast<int>(t.obs.size()) / 100);
  EXPECT_LT(r.rms, 0.8);  // ≈ 1.2 σ over the inliers
}

TEST(ReconstructProjective, ReportsViewsThatCannotBeRegistered) {
  Random rng(403);
  Tracks t = MakeTracks(rng, 4, 30, 0.0);
  std::vector<Observation> obs;
  for (const auto& o : t.obs)
    if (o.camera != 3 || o.point < 4) obs.push_back(o);  // view 3 sees only 4 tracks
  const ProjectiveReconstruction r = ReconstructProjective(4, obs);
  EXPECT_FALSE(r.registered[3]);
  EXPECT_NE(r.status.find("view 3"), std::string::npos) << r.status;
}

TEST(ReconstructProjective, RejectsBadInput) {
  Random rng(404);
  const Tracks t = MakeTracks(rng, 3, 20, 0.0);
  EXPECT_THROW(ReconstructProjective(1, t.obs), std::invalid_argument);
  EXPECT_THROW(ReconstructProjective(2, t.obs), std::invalid_argument);  // camera index 2
  std::vector<Observation> few(t.obs.begin(), t.obs.begin() + 5);
  EXPECT_THROW(ReconstructProjective(3, few), std::invalid_argument);
  auto dup = t.obs;
  dup.push_back(dup.front());
  EXPECT_THROW(ReconstructProjective(3, dup), std::invalid_argument);
  auto nan = t.obs;
  nan[0].x.x() = std::nan("");
  EXPECT_THROW(ReconstructProjective(3, nan), std::invalid_argument);
}

}  // namespace
}  // namespace stratview
