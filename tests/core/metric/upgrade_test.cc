#include "stratview/metric/upgrade.h"

#include <gtest/gtest.h>

#include "stratview/affine/infinity_homography.h"
#include "stratview/affine/propagation.h"
#include "stratview/base/random.h"
#include "stratview/camera/camera.h"
#include "stratview/metric/euclidean.h"
#include "testing/matchers.h"
#include "testing/scale.h"

namespace stratview {
namespace {

TEST(ModulusResidual, VanishesForEqualIntrinsics) {
  Random rng(111);
  const Eigen::Matrix3d A = rng.Intrinsics();
  EXPECT_LE(std::abs(ModulusResidual(-3.0 * A * rng.Rotation() * A.inverse())), 1e-12);
  EXPECT_GT(std::abs(ModulusResidual(rng.NormalMatrix(3, 3))), 1e-4);
}

TEST(UpgradeWithPlaneAtInfinity, RecoversTheIntrinsicsOfAProjectivelyDistortedScene) {
  Random rng(112);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Matrix3d A = rng.Intrinsics();
    Matrix34dList P, Q;
    const Eigen::Matrix4d G = rng.SpaceHomography();
    for (int i = 0; i < 4; ++i) {
      P.push_back(rng.CameraWithIntrinsics(A));
      Q.push_back(P.back() * G);
    }
    const Eigen::Vector4d plane = G.transpose() * Eigen::Vector4d::UnitW();  // π∞ in Q's frame
    const MetricUpgrade u = UpgradeWithPlaneAtInfinity(Q, plane);
    ASSERT_EQ(u.status, "ok");
    for (const auto& Ai : u.A) EXPECT_MATRIX_NEAR(Ai, A, 1e-8);
    // The metric cameras differ from the truth by a similarity: same relative motions.
    const CanonicalEuclideanPair t = CanonicalEuclidean(P[0], P[2]);
    const CanonicalEuclideanPair m = CanonicalEuclidean(u.cameras[0], u.cameras[2]);
    EXPECT_MATRIX_NEAR(m.R, t.R, 1e-8);
    EXPECT_LE(std::min((m.t - t.t).norm(), (m.t + t.t).norm()), 1e-8);
  }
}

TEST(UpgradeConstantIntrinsics, LocatesThePlaneAtInfinityByTheModulusConstraint) {
  Random rng(113);
  int ok = 0;
  for (int trial = 0; trial < testing::Trials(20); ++trial) {
    const Eigen::Matrix3d A = rng.Intrinsics();
    Matrix34dList P, Q;
    const Eigen::Matrix4d G = rng.SpaceHomography();
    for (int i = 0; i < 5; ++i) {
      P.push_back(rng.CameraWithIntrinsics(A));
      Q.push_back(P.back() * G);
    }
    const MetricUpgrade u = UpgradeConstantIntrinsics(Q);
    if (u.status != "ok") {
      ADD_FAILURE() << "trial " << trial << ": " << u.status;
      continue;
    }
    EXPECT_UP_TO_SCALE(u.plane_at_infinity,
                       Eigen::Vector4d(G.transpose() * Eigen::Vector4d::UnitW()), 1e-7);
    bool good = true;
    for (const auto& Ai : u.A) good = good && RelativeError(Ai, A) < 1e-8;
    EXPECT_TRUE(good) << "trial " << trial << " A0 =\n" << u.A[0] << "\ntruth\n" << A;
    ok += good;
  }
  EXPECT_EQ(ok, testing::Trials(20));
}

TEST(UpgradeConstantIntrinsics, NeverReturnsAKWhenTheIntrinsicsAreNotConstant) {
  Random rng(115);
  int flagged = 0;
  for (int trial = 0; trial < testing::Trials(10); ++trial) {
    Matrix34dList Q;
    const Eigen::Matrix4d G = rng.SpaceHomography();
    for (int i = 0; i < 5; ++i) Q.push_back(rng.Camera() * G);  // a different A per view
    PlaneAtInfinityOptions o;
    o.num_starts = 200;  // no start can succeed here, so every start runs; keep the test cheap
    const MetricUpgrade u = UpgradeConstantIntrinsics(Q, o);
    flagged += u.status != "ok";
  }
  EXPECT_EQ(flagged, testing::Trials(10));
}

TEST(UpgradeConstantIntrinsics, RejectsTooFewViews) {
  Random rng(114);
  EXPECT_THROW(LocatePlaneAtInfinityModulus({rng.Camera(), rng.Camera()}), std::invalid_argument);
}

}  // namespace
}  // namespace stratview
