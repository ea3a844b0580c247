#include "stratview/metric/upgrade.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <limits>
#include <string>

#include "stratview/affine/affine_calibration.h"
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
  // Scale invariant; near rank one (a spurious root of the unnormalised polynomial) not small.
  const Eigen::Matrix3d H = rng.NormalMatrix(3, 3);
  EXPECT_NEAR(ModulusResidual(-7.0 * H), ModulusResidual(H), 1e-12 * std::abs(ModulusResidual(H)));
  const Eigen::Vector3d u = rng.NormalMatrix(3, 1);
  const Eigen::Matrix3d near_rank_one = u * u.transpose() + 1e-6 * rng.NormalMatrix(3, 3);
  EXPECT_GT(std::abs(ModulusResidual(near_rank_one)), 0.5);
  Eigen::Matrix3d singular = H;
  singular.row(2).setZero();
  EXPECT_EQ(ModulusResidual(singular), std::numeric_limits<double>::infinity());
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

TEST(TryCalibrateFromPlane, CalibratesFromThePlaneAtInfinityAndRefusesAPlaneThroughACentre) {
  Random rng(113);
  const Eigen::Matrix3d A = rng.Intrinsics();
  Matrix34dList Q;
  const Eigen::Matrix4d G = rng.SpaceHomography();
  for (int i = 0; i < 4; ++i) Q.push_back(rng.CameraWithIntrinsics(A) * G);
  const CanonicalNView can = CanonicalProjectiveNView(Q);
  const Eigen::Vector4d pc = can.T.inverse().transpose() * G.transpose() * Eigen::Vector4d::UnitW();
  const std::optional<CalibrationResult> cal =
      TryCalibrateFromPlane(can, pc.head<3>() / pc(3), CalibrationOptions());
  ASSERT_TRUE(cal.has_value());
  ASSERT_GE(cal->best, 0);
  EXPECT_MATRIX_NEAR(cal->candidates[cal->best].A, A, 1e-8);
  // The plane (v, 1) through the centre c = −M⁻¹t of view 2 = [M | t]: vᵀc = −1, H∞12 singular.
  const Eigen::Vector3d c = -can.cameras[2].leftCols<3>().inverse() * can.cameras[2].col(3);
  const Eigen::Vector3d through = -c / c.squaredNorm();
  EXPECT_FALSE(IsNonSingularHomography(InfinityHomographiesFromFirst(can, through)[1]));
  EXPECT_FALSE(TryCalibrateFromPlane(can, through, CalibrationOptions()).has_value());
  EXPECT_THROW(CalibrateFromInfinityHomographies(InfinityHomographiesFromFirst(can, through)),
               std::invalid_argument);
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

// The max over views j of max|λ|/min|λ| of H∞0j for the plane π (in the frame of Q).
double ModuliSpread(const Matrix34dList& Q, const Eigen::Vector4d& plane) {
  Eigen::Matrix4d Hp = Eigen::Matrix4d::Identity();
  Hp.row(3) = plane.normalized().transpose();
  const Eigen::Matrix4d Hi = Hp.inverse();
  const Eigen::Matrix3d M0i = (Q[0] * Hi).leftCols<3>().inverse();
  double worst = 1.0;
  for (size_t j = 1; j < Q.size(); ++j)
    worst = std::max(worst, InfinityHomographyModuliSpread((Q[j] * Hi).leftCols<3>() * M0i));
  return worst;
}

TEST(LocatePlaneAtInfinityModulus, KeepsOnlyMinimaWithEqualModuli) {
  Random rng(116);
  int rejected = 0;
  for (int trial = 0; trial < testing::Trials(6); ++trial) {
    // Exact data, constant intrinsics: the plane at infinity (spread 1) passes and comes first.
    const Eigen::Matrix3d A = rng.Intrinsics();
    const Eigen::Matrix4d G = rng.SpaceHomography();
    Matrix34dList Q;
    for (int i = 0; i < 5; ++i) Q.push_back(rng.CameraWithIntrinsics(A) * G);
    const ModulusSolution m = LocatePlaneAtInfinityModulus(Q);
    ASSERT_EQ(m.status, "ok") << "trial " << trial;
    EXPECT_UP_TO_SCALE(m.plane, Eigen::Vector4d(G.transpose() * Eigen::Vector4d::UnitW()), 1e-7);
    EXPECT_NEAR(ModuliSpread(Q, m.plane), 1.0, 1e-7);
    // A different A per view: the minima the search reaches are not planes at infinity; those
    // with unequal moduli are counted and never returned.
    Matrix34dList V;
    for (int i = 0; i < 5; ++i) V.push_back(rng.Camera() * G);
    PlaneAtInfinityOptions o;
    o.num_starts = o.min_starts_noisy = 100;
    const ModulusSolution v = LocatePlaneAtInfinityModulus(V, o);
    for (const auto& c : v.candidates) EXPECT_LE(ModuliSpread(V, c.plane), 2.0 + 1e-9);
    rejected += v.starts_unequal_moduli;
    if (v.candidates.empty() && v.starts_unequal_moduli > 0)
      EXPECT_NE(v.status.find("spurious roots"), std::string::npos) << v.status;
    o.max_moduli_ratio = 0.0;  // no check
    EXPECT_EQ(LocatePlaneAtInfinityModulus(V, o).starts_unequal_moduli, 0);
  }
  EXPECT_GT(rejected, 0);
  PlaneAtInfinityOptions bad;
  bad.max_moduli_ratio = 0.5;
  EXPECT_THROW(LocatePlaneAtInfinityModulus({rng.Camera(), rng.Camera(), rng.Camera()}, bad),
               std::invalid_argument);
}

TEST(LocatePlaneAtInfinityModulus, GivesUpAfterMaxStartsWithoutPlane) {
  Random rng(117);
  int gave_up = 0;
  for (int trial = 0; trial < testing::Trials(6); ++trial) {
    // A different A per view: minima are rarely admissible (positive definite K, equal moduli).
    const Eigen::Matrix4d G = rng.SpaceHomography();
    Matrix34dList V;
    for (int i = 0; i < 5; ++i) V.push_back(rng.Camera() * G);
    PlaneAtInfinityOptions o;
    o.num_starts = o.min_starts_noisy = 200;
    const ModulusSolution all = LocatePlaneAtInfinityModulus(V, o);
    o.max_starts_without_plane = 10;
    const ModulusSolution capped = LocatePlaneAtInfinityModulus(V, o);
    if (all.candidates.empty()) {
      // No start qualified in 200: the capped search stops after its 10, and says so.
      EXPECT_EQ(all.starts_tried, 200);
      EXPECT_EQ(capped.starts_tried, 10);
      EXPECT_TRUE(capped.candidates.empty());
      EXPECT_NE(capped.status.find("gave up after 10 random starts"), std::string::npos)
          << capped.status;
      ++gave_up;
    } else {
      EXPECT_GE(capped.starts_tried, 10);  // a start qualified: min_starts_noisy applies
    }
  }
  EXPECT_GT(gave_up, 0);
  PlaneAtInfinityOptions bad;
  bad.max_starts_without_plane = -1;
  EXPECT_THROW(LocatePlaneAtInfinityModulus({rng.Camera(), rng.Camera(), rng.Camera()}, bad),
               std::invalid_argument);
}

TEST(UpgradeConstantIntrinsics, RejectsTooFewViews) {
  Random rng(114);
  EXPECT_THROW(LocatePlaneAtInfinityModulus({rng.Camera(), rng.Camera()}), std::invalid_argument);
}

}  // namespace
}  // namespace stratview
