#include "stratview/affine/infinity_homography.h"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include "stratview/base/homogeneous.h"
#include "stratview/base/random.h"
#include "stratview/camera/camera.h"
#include "stratview/projective/plane_homography.h"
#include "stratview/projective/two_view.h"
#include "testing/matchers.h"
#include "testing/scenes.h"

namespace stratview {
namespace {

using testing::kIdentityTol;
using testing::kTrials;

TEST(InfinityHomography, MapsVanishingPoints) {
  Random rng(51);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera();
    const Eigen::Matrix3d H = InfinityHomography(P1, P2);
    const Eigen::Vector4d d(rng.Normal(), rng.Normal(), rng.Normal(), 0.0);
    EXPECT_MATRIX_NEAR(H * (P1 * d), P2 * d, kIdentityTol);  // exact with this scale
  }
}

TEST(InfinityHomography, IsInvariantUnderSpaceAffinities) {
  Random rng(52);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera();
    const Eigen::Matrix4d A = rng.SpaceAffinity();
    EXPECT_MATRIX_NEAR(InfinityHomography(P1 * A, P2 * A), InfinityHomography(P1, P2), 1e-9);
    // ... but not under a general homography.
    const Eigen::Matrix4d G = rng.SpaceHomography();
    EXPECT_GT(
        RelativeErrorUpToScale(InfinityHomography(P1 * G, P2 * G), InfinityHomography(P1, P2)),
        1e-6);
  }
}

TEST(InfinityHomography, SatisfiesTheScaleConsistentRelationsOfEquationThirty) {
  Random rng(53);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera();
    const Eigen::Matrix3d H = InfinityHomography(P1, P2);
    const Eigen::Vector3d e1 = FirstEpipole(P1, P2), e2 = SecondEpipole(P1, P2);
    EXPECT_MATRIX_NEAR(H * e1, -e2, kIdentityTol);  // H e = −e′
    const Eigen::Matrix3d F = FundamentalFromProjections(P1, P2);
    EXPECT_MATRIX_NEAR(Skew(e2) * H, F, kIdentityTol);  // eq. (16)
    const Eigen::Matrix3d Fs = SwappedFundamental(P1, P2);
    EXPECT_MATRIX_NEAR(Fs, FundamentalFromProjections(P2, P1), kIdentityTol);
    EXPECT_MATRIX_NEAR(Fs, F.transpose() / H.determinant(), kIdentityTol);  // corrected (30)
  }
}

TEST(InfinityHomography, SeedFormOfEquationThirtyFailsForNonUnitDeterminant) {
  // Documents the misprint F′ = det(H∞) Fᵀ: it only holds when det H∞ = ±1.
  Random rng(54);
  const Matrix3x4d P1 = rng.Camera(), P2 = 2.0 * rng.Camera();
  const Eigen::Matrix3d H = InfinityHomography(P1, P2);
  ASSERT_GT(std::abs(std::abs(H.determinant()) - 1.0), 1e-3);
  EXPECT_GT(RelativeError(SwappedFundamental(P1, P2),
                          H.determinant() * FundamentalFromProjections(P1, P2).transpose()),
            1e-3);
}

TEST(PlaneAtInfinityVector, DecomposesHInfinityOverS) {
  Random rng(55);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera();
    const Eigen::Matrix3d H = InfinityHomography(P1, P2);
    const Eigen::Vector3d e2 = SecondEpipole(P1, P2);
    const Eigen::Vector3d r = PlaneAtInfinityVector(P1, P2);
    const Eigen::Matrix3d S = EpipolarProjectionFromProjections(P1, P2);
    EXPECT_MATRIX_NEAR(S + e2 * r.transpose(), H, kIdentityTol);  // H∞ = S + e2 r∞ᵀ
    const Eigen::Matrix3d F = FundamentalFromProjections(P1, P2);
    const Eigen::Vector3d r_unit = PlaneVector(H, F);
    EXPECT_UP_TO_SCALE(InfinityHomographyFromPlaneVector(F, r_unit), H, kIdentityTol);
  }
}

TEST(NormalizedAffine, SatisfiesEquationsTwentyEightAndTwentyNine) {
  Random rng(56);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera();
    const NormalizedAffineQuantities q = NormalizedAffine(P1, P2);
    const Eigen::Vector3d e2 = SecondEpipole(P1, P2);
    EXPECT_NEAR(q.e_N.norm(), 1.0, 1e-14);
    EXPECT_MATRIX_NEAR(q.e_N * q.e_norm, e2, kIdentityTol);
    const Eigen::Matrix3d H = InfinityHomography(P1, P2);
    EXPECT_MATRIX_NEAR(EpipolarProjectionFromProjections(P1, P2) + q.e_N * q.r_inf_N.transpose(), H,
                       kIdentityTol);
    EXPECT_MATRIX_NEAR(q.r_inf_N, PlaneAtInfinityVector(P1, P2) * q.e_norm, kIdentityTol);
  }
}

TEST(CanonicalAffine, ReproducesTheCamerasAndIsAffineInvariant) {
  Random rng(57);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera();
    const CanonicalAffinePair c = CanonicalAffine(P1, P2);
    EXPECT_MATRIX_NEAR(c.first * c.T, P1, kIdentityTol);
    EXPECT_MATRIX_NEAR(c.second * c.T, P2, kIdentityTol);
    EXPECT_EQ(c.T.row(3).head<3>().norm(), 0.0);  // 𝒜 is affine
    const Eigen::Matrix4d A = rng.SpaceAffinity();
    const CanonicalAffinePair d = CanonicalAffine(P1 * A, P2 * A);
    EXPECT_MATRIX_NEAR(d.H_inf, c.H_inf, 1e-9);
    const Eigen::Vector3d expected_e = A(3, 3) > 0 ? c.e_N : Eigen::Vector3d(-c.e_N);
    EXPECT_MATRIX_NEAR(d.e_N, expected_e, 1e-9);
  }
  EXPECT_EQ(CanonicalAffinePair::Parameters().invariant, 10);
  EXPECT_EQ(CanonicalAffinePair::Parameters().transform, 12);
}

TEST(Unimodular, ReproducesTheCamerasWithBothNormalizations) {
  Random rng(58);
  for (int trial = 0; trial < kTrials; ++trial) {
    // Same intrinsics: the unit-determinant normalisation is "exactly satisfied" [seed §4.2].
    const Eigen::Matrix3d A = rng.Intrinsics();
    const Matrix3x4d P1 = rng.CameraWithIntrinsics(A), P2 = rng.CameraWithIntrinsics(A);
    for (auto norm :
         {UnimodularNormalization::kUnitDeterminant, UnimodularNormalization::kUnitTranslation}) {
      const UnimodularPair u = Unimodular(P1, P2, norm);
      Matrix3x4d I0 = Matrix3x4d::Zero();
      I0.leftCols<3>().setIdentity();
      Matrix3x4d Qs;
      Qs << u.Q, u.s;
      EXPECT_MATRIX_NEAR(u.kappa1 * I0 * u.U, P1, kIdentityTol);
      EXPECT_MATRIX_NEAR(u.kappa2 * Qs * u.U, P2, kIdentityTol);
      EXPECT_NEAR((u.U.topLeftCorner<3, 3>().determinant()), 1.0, 1e-9);
      if (norm == UnimodularNormalization::kUnitDeterminant) {
        EXPECT_NEAR(u.Q.determinant(), 1.0, 1e-9);
        // Q = A R A⁻¹ and s = A T / ∛det A.
        const CameraDecomposition d1 = DecomposeCamera(P1), d2 = DecomposeCamera(P2);
        const Eigen::Matrix3d R = d2.R * d1.R.transpose();
        const Eigen::Vector3d T = d2.T - R * d1.T;
        EXPECT_MATRIX_NEAR(u.Q, A * R * A.inverse(), 1e-9);
        EXPECT_MATRIX_NEAR(u.s, A * T / std::cbrt(A.determinant()), 1e-9);
      } else {
        EXPECT_NEAR(u.s.norm(), 1.0, 1e-12);
      }
    }
  }
}

TEST(AffineInput, RejectsCamerasWithCentresAtInfinity) {
  Random rng(59);
  Matrix3x4d P1 = rng.Camera();
  P1.col(1) = 2.0 * P1.col(0);
  EXPECT_THROW(InfinityHomography(P1, rng.Camera()), std::invalid_argument);
  EXPECT_THROW(InfinityHomography(rng.Camera(), P1), std::invalid_argument);
  EXPECT_THROW(CanonicalAffine(P1, rng.Camera()), std::invalid_argument);
  const Matrix3x4d P = rng.Camera();
  EXPECT_THROW(PlaneAtInfinityVector(P, P), std::invalid_argument);  // coincident centres
  // A plane through the first centre has no homography.
  const Eigen::Vector4d C = OpticalCenter(P);
  const Eigen::Vector4d plane(1.0, 2.0, -1.0, -(C.head<3>().dot(Eigen::Vector3d(1, 2, -1))));
  EXPECT_THROW(AffinePlaneVector(P, rng.Camera(), plane), std::invalid_argument);
}

}  // namespace
}  // namespace stratview
