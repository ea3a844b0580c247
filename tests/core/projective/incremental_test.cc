#include "stratview/projective/incremental.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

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
      t.obs.push_back(
          {v, p, x.hnormalized() + sigma * Eigen::Vector2d(rng.Normal(), rng.Normal())});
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
  // The end-of-run adjustments by plain least squares (the default) and with the Huber loss.
  for (const bool huber : {false, true}) {
    IncrementalOptions o;
    o.outlier_threshold = 3.0;
    o.final_huber_loss = huber;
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
    EXPECT_LT(r.rms, 0.8) << huber;  // ≈ 1.2 σ over the inliers
  }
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

// A view is registered only when its resection has min_registration_inliers inliers that are at
// least min_inlier_ratio of its correspondences (view 4: 24 of its 80 observations 50–150 px
// off, so about 70 % of them agree with its pose).
TEST(ReconstructProjective, AViewExplainedByTooFewCorrespondencesIsNotRegistered) {
  Random rng(408);
  Tracks t = MakeTracks(rng, 5, 80, 0.0);
  for (auto& o : t.obs)
    if (o.camera == 4 && o.point >= 56)
      o.x += rng.Uniform(50.0, 150.0) * Eigen::Vector2d(rng.Normal(), rng.Normal()).normalized();
  IncrementalOptions o;
  o.outlier_threshold = 2.0;
  EXPECT_TRUE(ReconstructProjective(5, t.obs, o).registered[4]);  // the defaults: 15 and 0.25
  o.min_inlier_ratio = 0.9;
  ProjectiveReconstruction r = ReconstructProjective(5, t.obs, o);
  EXPECT_FALSE(r.registered[4]);
  EXPECT_NE(r.status.find("view 4 (the resection explains only"), std::string::npos) << r.status;
  for (int v = 0; v < 4; ++v) EXPECT_TRUE(r.registered[v]) << v;
  o.min_inlier_ratio = 0.25;
  o.min_registration_inliers = 70;
  r = ReconstructProjective(5, t.obs, o);
  EXPECT_FALSE(r.registered[4]);
  EXPECT_NE(r.status.find("view 4 (the resection explains only"), std::string::npos) << r.status;
}

// Tracks of a sweep: view v sees the points p with |p / per_step − v| ≤ window (tracks of
// 2·window + 1 views), so local adjustment windows are a strict part of the problem.
Tracks MakeSweep(Random& rng, int views, int per_step, int window, double sigma) {
  Tracks t;
  const Eigen::Matrix3d A = rng.Intrinsics();
  for (int v = 0; v < views; ++v) t.P.push_back(rng.CameraWithIntrinsics(A));
  const int points = views * per_step;
  for (int p = 0; p < points; ++p) t.X.push_back(rng.PointNearOrigin());
  for (int v = 0; v < views; ++v)
    for (int p = 0; p < points; ++p) {
      if (std::abs(p / per_step - v) > window) continue;
      const Eigen::Vector3d x = t.P[v] * t.X[p];
      t.obs.push_back(
          {v, p, x.hnormalized() + sigma * Eigen::Vector2d(rng.Normal(), rng.Normal())});
    }
  return t;
}

TEST(ReconstructProjective, LocalWindowsReachTheFitOfGlobalAdjustmentsAfterEveryView) {
  Random rng(405);
  const Tracks t = MakeSweep(rng, 16, 25, 4, 0.5);
  IncrementalOptions local;
  local.local_ba_views = 4;
  IncrementalOptions global;
  global.local_ba_views = 0;  // a global adjustment after every view
  std::vector<int> progress;
  local.progress = [&](const std::string& stage, int done, int total) {
    EXPECT_EQ(total, 16);
    if (stage == "projective") progress.push_back(done);
  };
  const ProjectiveReconstruction a = ReconstructProjective(16, t.obs, local);
  const ProjectiveReconstruction b = ReconstructProjective(16, t.obs, global);
  ASSERT_EQ(a.status, "ok");
  ASSERT_EQ(b.status, "ok");
  // Both end at the maximum-likelihood fit: the same RMS to 1 %, at the noise level.
  EXPECT_NEAR(a.rms, b.rms, 0.01 * b.rms);
  EXPECT_LT(a.rms, 0.5 * 1.3);
  // Every pair of views that shares tracks has the fundamental matrix of the truth (to noise).
  for (int i = 0; i + 1 < 16; ++i)
    EXPECT_LE(RelativeErrorUpToScale(FundamentalFromProjections(a.cameras[i], a.cameras[i + 1]),
                                     FundamentalFromProjections(t.P[i], t.P[i + 1])),
              2e-2);
  // Progress: the initial pair, then one call per registered view, ending at all of them.
  ASSERT_EQ(progress.size(), 15u);
  EXPECT_EQ(progress.front(), 2);
  EXPECT_EQ(progress.back(), 16);
  EXPECT_TRUE(std::is_sorted(progress.begin(), progress.end()));
}

TEST(ReconstructProjective, AdaptiveRansacDropsMismatchesWithFewIterations) {
  Random rng(406);
  Tracks t = MakeTracks(rng, 6, 60, 0.3);
  // Every 7th observation (14 %, at most one per track in most tracks) moved by 30–60 px.
  for (size_t k = 0; k < t.obs.size(); k += 7)
    t.obs[k].x += Eigen::Vector2d(rng.Uniform(30.0, 60.0), -rng.Uniform(30.0, 60.0));
  IncrementalOptions o;
  o.outlier_threshold = 3.0;
  o.ransac_max_iterations = 200;  // enough for ~90 % inliers at 99.99 % confidence (8-point: 77)
  const ProjectiveReconstruction r = ReconstructProjective(6, t.obs, o);
  ASSERT_EQ(r.status, "ok");
  EXPECT_LT(r.rms, 0.3 * 1.5);
  int kept_bad = 0;
  for (size_t k = 0; k < t.obs.size(); k += 7) kept_bad += r.inlier[k] ? 1 : 0;
  EXPECT_EQ(kept_bad, 0);
}

TEST(IncrementalOptions, BadValuesAreClearErrors) {
  Random rng(407);
  const Tracks t = MakeTracks(rng, 3, 20, 0.0);
  auto bad = [&](auto set) {
    IncrementalOptions o;
    set(o);
    EXPECT_THROW(ReconstructProjective(3, t.obs, o), std::invalid_argument);
  };
  bad([](IncrementalOptions& o) { o.local_ba_views = -1; });
  bad([](IncrementalOptions& o) { o.global_ba_ratio = 1.0; });
  bad([](IncrementalOptions& o) { o.ransac_confidence = 1.0; });
  bad([](IncrementalOptions& o) { o.ransac_min_iterations = 10, o.ransac_max_iterations = 5; });
  bad([](IncrementalOptions& o) { o.function_tolerance = 0.0; });
  bad([](IncrementalOptions& o) { o.growth_function_tolerance = 0.0; });
  bad([](IncrementalOptions& o) { o.max_initial_pair_candidates = 0; });
  bad([](IncrementalOptions& o) { o.min_inlier_ratio = 1.0; });
  bad([](IncrementalOptions& o) { o.min_registration_inliers = -1; });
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
