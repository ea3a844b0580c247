#include "stratview/metric/focal_sweep.h"

#include <gtest/gtest.h>

#include "stratview/base/random.h"
#include "stratview/camera/camera.h"
#include "testing/matchers.h"

namespace stratview {
namespace {

// Metric cameras with one square-pixel, zero-skew A, then a random projective frame G.
struct Projective {
  Eigen::Matrix3d A;
  Matrix34dList P;
  Eigen::Vector4d plane;  // π∞ in the projective frame (P = P_metric G, X = G⁻¹ X_metric)
};

Projective MakeProjective(Random& rng, int views) {
  Projective s;
  s.A = rng.Intrinsics();
  s.A(0, 1) = 0.0;
  s.A(1, 1) = s.A(0, 0);
  const Eigen::Matrix4d G = rng.SpaceHomography();
  for (int i = 0; i < views; ++i) s.P.push_back(rng.CameraWithIntrinsics(s.A) * G);
  // Metric points X_m = G X, so π_m = e4 maps to π = Gᵀ e4.
  s.plane = (G.transpose() * Eigen::Vector4d::UnitW()).normalized();
  return s;
}

double PlaneError(const Eigen::Vector4d& a, const Eigen::Vector4d& b) {
  return std::min((a.normalized() - b.normalized()).norm(),
                  (a.normalized() + b.normalized()).norm());
}

TEST(PlaneAtInfinityFromCalibration, RecoversThePlaneExactlyWithTheTrueCalibration) {
  Random rng(301);
  for (int trial = 0; trial < 10; ++trial) {
    const Projective s = MakeProjective(rng, 3 + trial % 5);
    const CalibratedPlane c = PlaneAtInfinityFromCalibration(s.P, s.A);
    EXPECT_LT(c.residual, 1e-9) << "trial " << trial;
    EXPECT_LT(PlaneError(c.plane, s.plane), 1e-9) << "trial " << trial;
  }
}

TEST(PlaneAtInfinityFromCalibration, AWrongFocalLengthLeavesAResidual) {
  Random rng(302);
  const Projective s = MakeProjective(rng, 6);
  Eigen::Matrix3d A = s.A;
  A(0, 0) *= 1.3, A(1, 1) *= 1.3;
  EXPECT_GT(PlaneAtInfinityFromCalibration(s.P, A).residual, 1e-3);
}

TEST(FocalSweep, FindsTheTrueFocalLengthAndPlane) {
  Random rng(303);
  for (int trial = 0; trial < 6; ++trial) {
    const Projective s = MakeProjective(rng, 4 + trial);
    FocalSweepOptions o;
    o.principal_point = s.A.block<2, 1>(0, 2);
    o.scale = 2.0 * o.principal_point.maxCoeff();
    const std::vector<FocalCandidate> c = FocalSweep(s.P, o);
    ASSERT_FALSE(c.empty());
    EXPECT_NEAR(c[0].focal, s.A(0, 0), 1e-6 * s.A(0, 0)) << "trial " << trial;
    EXPECT_LT(PlaneError(c[0].plane.plane, s.plane), 1e-6) << "trial " << trial;
    EXPECT_LE(static_cast<int>(c.size()), o.max_candidates);
  }
}

// A long sequence (perturbed cameras): the sweep on max_views of its views, each candidate's
// plane and residual from all of them, finds the minimum of the sweep over every view.
TEST(FocalSweep, ALongSequenceIsSweptOnASubsetOfItsViews) {
  Random rng(305);
  Projective s = MakeProjective(rng, 250);
  for (auto& P : s.P) P += 1e-8 * P.norm() * Matrix3x4d(rng.NormalMatrix(3, 4));
  FocalSweepOptions o;
  o.principal_point = s.A.block<2, 1>(0, 2);
  o.scale = 2.0 * o.principal_point.maxCoeff();
  ASSERT_EQ(o.max_views, 100);
  const std::vector<FocalCandidate> sub = FocalSweep(s.P, o);
  o.max_views = 0;
  const std::vector<FocalCandidate> full = FocalSweep(s.P, o);
  ASSERT_FALSE(sub.empty());
  ASSERT_FALSE(full.empty());
  EXPECT_NEAR(sub[0].focal, full[0].focal, 2e-3 * full[0].focal);
  EXPECT_NEAR(full[0].focal, s.A(0, 0), 5e-3 * s.A(0, 0));
  EXPECT_LE(sub[0].plane.residual, 1.05 * full[0].plane.residual);
  // The plane moves with f; the subset's is as close to the truth as the full sweep's.
  const double e_sub = PlaneError(sub[0].plane.plane, s.plane);
  const double e_full = PlaneError(full[0].plane.plane, s.plane);
  EXPECT_LE(e_sub, 1.5 * e_full + 1e-6) << e_sub << " vs " << e_full;
  o.max_views = 2;
  EXPECT_THROW(FocalSweep(s.P, o), std::invalid_argument);
}

TEST(FocalSweep, RejectsBadInput) {
  Random rng(304);
  const Projective s = MakeProjective(rng, 4);
  FocalSweepOptions o;  // scale 0
  EXPECT_THROW(FocalSweep(s.P, o), std::invalid_argument);
  o.scale = 1000.0;
  o.max_focal = o.min_focal;
  EXPECT_THROW(FocalSweep(s.P, o), std::invalid_argument);
  o.max_focal = 5.0;
  EXPECT_THROW(FocalSweep({s.P[0], s.P[1]}, o), std::invalid_argument);
  Matrix34dList bad = s.P;
  bad[1](0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(FocalSweep(bad, o), std::invalid_argument);
  EXPECT_THROW(PlaneAtInfinityFromCalibration(s.P, Eigen::Matrix3d::Zero()), std::invalid_argument);
  // The first two centres coincide (a rotation about the first one): no epipole, no frame.
  Matrix34dList same = s.P;
  same[1] = rng.Rotation() * s.P[0];
  EXPECT_THROW(FocalSweep(same, o), std::invalid_argument);
  EXPECT_THROW(PlaneAtInfinityFromCalibration(same, s.A), std::invalid_argument);
}

}  // namespace
}  // namespace stratview
