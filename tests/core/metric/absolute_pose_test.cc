#include "stratview/metric/absolute_pose.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "stratview/base/random.h"
#include "stratview/camera/distortion.h"
#include "testing/matchers.h"
#include "testing/scenes.h"

namespace stratview {
namespace {

using testing::kTrials;

// A random pose looking at the cube [-1, 1]³ from 4–8 units away.
AbsolutePose RandomPose(Random& rng) {
  AbsolutePose p;
  p.R = rng.Rotation();
  const Eigen::Vector3d C = rng.Uniform(4.0, 8.0) *
                            Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
  // Turn the camera so the origin is near its optical axis.
  const Eigen::Vector3d z = (-C).normalized();
  const Eigen::Vector3d x0 = z.cross(Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()));
  const Eigen::Vector3d x = x0.normalized(), y = z.cross(x);
  p.R.row(0) = x.transpose(), p.R.row(1) = y.transpose(), p.R.row(2) = z.transpose();
  p.t = -p.R * C;
  return p;
}

double PoseError(const AbsolutePose& a, const AbsolutePose& b) {
  return (a.R - b.R).norm() + (a.t - b.t).norm() / (1.0 + b.t.norm());
}

TEST(P3P, OneOfItsPosesIsTheTrueOne) {
  Random rng(701);
  for (int trial = 0; trial < kTrials; ++trial) {
    const AbsolutePose truth = RandomPose(rng);
    Vector3dList X, f;
    for (int i = 0; i < 3; ++i) {
      X.push_back(rng.PointNearOrigin().head<3>());
      f.push_back(rng.Uniform(0.5, 2.0) * (truth.R * X.back() + truth.t));  // any length
    }
    const std::vector<AbsolutePose> poses = P3P(f, X);
    ASSERT_FALSE(poses.empty());
    ASSERT_LE(poses.size(), 4u);
    double best = 1e9;
    for (const auto& p : poses) {
      best = std::min(best, PoseError(p, truth));
      // Every pose reproduces the three bearings with positive depth.
      EXPECT_NEAR((p.R.transpose() * p.R - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-9);
      EXPECT_NEAR(p.R.determinant(), 1.0, 1e-9);
      for (int i = 0; i < 3; ++i) {
        const Eigen::Vector3d Y = p.R * X[i] + p.t;
        EXPECT_GT(Y(2), 0.0);
        EXPECT_NEAR(Y.normalized().dot(f[i].normalized()), 1.0, 1e-9);
      }
    }
    EXPECT_LT(best, 1e-7) << "trial " << trial;
  }
}

TEST(P3P, CollinearPointsGiveNoPoseAndBadInputThrows) {
  const Vector3dList X{{0, 0, 0}, {1, 1, 1}, {2, 2, 2}};
  const Vector3dList f{{0, 0, 1}, {0.1, 0, 1}, {0.2, 0, 1}};
  EXPECT_TRUE(P3P(f, X).empty());
  EXPECT_THROW(P3P({f[0], f[1]}, {X[0], X[1]}), std::invalid_argument);
  EXPECT_THROW(P3P({{0, 0, 0}, f[1], f[2]}, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}),
               std::invalid_argument);
}

struct PoseScene {
  Eigen::Matrix3d A;
  Eigen::Vector4d d;
  AbsolutePose truth;
  Vector3dList X;
  Vector2dList x;
};

// n points (planar: on z = 0) seen by a camera with distortion, σ px noise, a fraction of outliers.
PoseScene MakeScene(Random& rng, int n, double sigma, double outliers, bool planar) {
  PoseScene s;
  s.A << 1000.0, 0.0, 320.0, 0.0, 1000.0, 240.0, 0.0, 0.0, 1.0;
  s.d << -0.08, 0.01, 0.0, 0.0;
  s.truth = RandomPose(rng);
  while (static_cast<int>(s.X.size()) < n) {
    Eigen::Vector3d X = rng.PointNearOrigin().head<3>();
    if (planar) X(2) = 0.0;
    const Eigen::Vector3d Y = s.truth.R * X + s.truth.t;
    Eigen::Vector2d x = ProjectWithDistortion(s.A, s.d, Y);
    x += sigma * Eigen::Vector2d(rng.Normal(), rng.Normal());
    if (rng.Uniform(0.0, 1.0) < outliers)
      x += Eigen::Vector2d(rng.Uniform(20, 200), rng.Uniform(-200, 200));
    s.X.push_back(X), s.x.push_back(x);
  }
  return s;
}

TEST(EstimateAbsolutePose, RecoversThePoseThroughOutliersAndDistortion) {
  Random rng(702);
  for (bool planar : {false, true}) {
    for (int trial = 0; trial < 10; ++trial) {
      const PoseScene s = MakeScene(rng, 200, 0.5, 0.3, planar);
      const auto r = EstimateAbsolutePose(s.A, s.d, s.X, s.x);
      ASSERT_TRUE(r.has_value());
      // The least-squares pose of the inliers, refined from the truth, is the reference: RANSAC and
      // its refinement must reach the same minimum, not merely a nearby pose.
      const auto ref = EstimateAbsolutePose(s.A, s.d, s.X, s.x, {}, s.truth);
      ASSERT_TRUE(ref.has_value());
      EXPECT_LT(PoseError(r->pose, ref->pose), 1e-6)
          << "planar " << planar << " trial " << trial << " inliers " << r->num_inliers << " vs "
          << ref->num_inliers << " rms " << r->rms << " vs " << ref->rms;
      EXPECT_LT(PoseError(r->pose, s.truth), planar ? 2e-2 : 5e-3);
      EXPECT_GT(r->num_inliers, 110);
      EXPECT_LT(r->num_inliers, 160);
      EXPECT_LT(r->rms, 1.0);
    }
  }
}

TEST(EstimateAbsolutePose, ExactDataGiveTheExactPose) {
  Random rng(703);
  const PoseScene s = MakeScene(rng, 30, 0.0, 0.0, false);
  const auto r = EstimateAbsolutePose(s.A, s.d, s.X, s.x);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->num_inliers, 30);
  EXPECT_LT(PoseError(r->pose, s.truth), 1e-9);
  EXPECT_LT(r->rms, 1e-8);
}

TEST(EstimateAbsolutePose, NoConsistentPoseIsNulloptAndBadInputThrows) {
  Random rng(704);
  PoseScene s = MakeScene(rng, 20, 0.0, 0.0, false);
  Vector2dList noise;
  for (int i = 0; i < 20; ++i) noise.emplace_back(rng.Uniform(0, 640), rng.Uniform(0, 480));
  AbsolutePoseOptions o;
  o.max_error = 1e-6;
  EXPECT_FALSE(EstimateAbsolutePose(s.A, s.d, s.X, noise, o).has_value());
  EXPECT_THROW(EstimateAbsolutePose(s.A, s.d, {s.X[0], s.X[1], s.X[2]}, {s.x[0], s.x[1], s.x[2]}),
               std::invalid_argument);
  EXPECT_THROW(EstimateAbsolutePose(s.A, s.d, s.X, {s.x[0]}), std::invalid_argument);
  Eigen::Matrix3d singular = s.A;
  singular(0, 0) = 0.0;
  EXPECT_THROW(EstimateAbsolutePose(singular, s.d, s.X, s.x), std::invalid_argument);
  o.max_error = 0.0;
  EXPECT_THROW(EstimateAbsolutePose(s.A, s.d, s.X, s.x, o), std::invalid_argument);
  s.X[3](0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(EstimateAbsolutePose(s.A, s.d, s.X, s.x), std::invalid_argument);
}

TEST(UndistortNormalized, InvertsDistort) {
  Random rng(705);
  const Eigen::Vector4d d(-0.2, 0.05, 0.001, -0.002);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Eigen::Vector2d u(rng.Uniform(-0.6, 0.6), rng.Uniform(-0.5, 0.5));
    double ud, vd;
    Distort(d.data(), u(0), u(1), &ud, &vd);
    const auto back = UndistortNormalized(d, Eigen::Vector2d(ud, vd));
    ASSERT_TRUE(back.has_value());
    EXPECT_LT((*back - u).norm(), 1e-12);
  }
}

}  // namespace
}  // namespace stratview
