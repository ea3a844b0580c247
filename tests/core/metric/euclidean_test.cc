#include "stratview/metric/euclidean.h"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include "stratview/affine/infinity_homography.h"
#include "stratview/base/homogeneous.h"
#include "stratview/base/random.h"
#include "stratview/camera/camera.h"
#include "stratview/projective/two_view.h"
#include "testing/matchers.h"
#include "testing/scenes.h"

namespace stratview {
namespace {

using testing::kIdentityTol;
using testing::kTrials;

TEST(Essential, RelatesToFundamentalByEquationFiftyTwo) {
  Random rng(61);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera();
    const CameraDecomposition d1 = DecomposeCamera(P1), d2 = DecomposeCamera(P2);
    const RelativeMotion m = RelativeMotionFromProjections(P1, P2);
    const Eigen::Matrix3d E = EssentialFromMotion(m.R, m.T);
    CheckEssential(E);
    const Eigen::Matrix3d F = FundamentalFromProjections(P1, P2);
    EXPECT_UP_TO_SCALE(FundamentalFromEssential(E, d1.A, d2.A), F, kIdentityTol);
    EXPECT_UP_TO_SCALE(EssentialFromFundamental(F, d1.A, d2.A), E, kIdentityTol);
    // H∞ ∼ A2 R A1⁻¹ and e2 ∼ A2 T (Table 2).
    EXPECT_UP_TO_SCALE(InfinityHomography(P1, P2), d2.A * m.R * d1.A.inverse(), kIdentityTol);
    EXPECT_UP_TO_SCALE(SecondEpipole(P1, P2), d2.A * m.T, kIdentityTol);
  }
}

TEST(DecomposeEssential, RecoversTheMotionWithCheirality) {
  Random rng(62);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Eigen::Matrix3d A1 = rng.Intrinsics(), A2 = rng.Intrinsics();
    const Matrix3x4d P1 = rng.CameraWithIntrinsics(A1), P2 = rng.CameraWithIntrinsics(A2);
    const RelativeMotion m = RelativeMotionFromProjections(P1, P2);
    Vector3dList x1, x2;
    for (int k = 0; k < 15; ++k) {
      const Eigen::Vector4d X = rng.PointNearOrigin();
      x1.push_back(A1.inverse() * (P1 * X));
      x2.push_back(A2.inverse() * (P2 * X));
    }
    const EssentialDecomposition d = DecomposeEssential(EssentialFromMotion(m.R, m.T), x1, x2);
    EXPECT_MATRIX_NEAR(d.R, m.R, 1e-9);
    EXPECT_MATRIX_NEAR(d.t, m.T.normalized(), 1e-9);
    EXPECT_EQ(d.num_in_front, 15);
    EXPECT_EQ(d.num_points, 15);
  }
}

TEST(CanonicalEuclidean, ReproducesTheCamerasExactly) {
  Random rng(63);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera();
    const CanonicalEuclideanPair c = CanonicalEuclidean(P1, P2);
    EXPECT_MATRIX_NEAR(c.first * c.T, P1, kIdentityTol);
    EXPECT_MATRIX_NEAR(c.second * c.T, P2, kIdentityTol);
    EXPECT_NEAR(c.t.norm(), 1.0, 1e-14);
    CheckRotation(c.R);
    // 𝒮 / λ_w is a similarity: [R_w T_w; 0 λ].
    const Eigen::Matrix3d Rw = c.T.topLeftCorner<3, 3>() / c.T.topLeftCorner<3, 3>().row(0).norm();
    EXPECT_LE((Rw * Rw.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  }
  EXPECT_EQ(CanonicalEuclideanPair::Parameters().invariant, 15);
  EXPECT_EQ(CanonicalEuclideanPair::Parameters().transform, 7);
}

TEST(CanonicalEuclidean, InvariantsAreUnchangedBySimilarities) {
  Random rng(64);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera();
    Eigen::Matrix4d S = Eigen::Matrix4d::Identity();
    S.topLeftCorner<3, 3>() = rng.Rotation();
    S.topRightCorner<3, 1>() = Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal());
    S(3, 3) = rng.Uniform(0.3, 3.0);
    const CanonicalEuclideanPair a = CanonicalEuclidean(P1, P2);
    const CanonicalEuclideanPair b = CanonicalEuclidean(P1 * S, P2 * S);
    EXPECT_MATRIX_NEAR(b.A1, a.A1, 1e-9);
    EXPECT_MATRIX_NEAR(b.A2, a.A2, 1e-9);
    EXPECT_MATRIX_NEAR(b.R, a.R, 1e-9);
    EXPECT_MATRIX_NEAR(b.t, a.t, 1e-9);
  }
}

TEST(FactorizeStratified, FactorsTheProjectiveTransformAsEquationFifty) {
  Random rng(65);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera();
    const CanonicalProjectivePair proj = CanonicalProjective(P1, P2);
    const StratifiedFactorization f = FactorizeStratified(P1, P2);
    EXPECT_MATRIX_NEAR(f.Product(), proj.T, kIdentityTol);
    // Moving the projective canonical pair by 𝒯_P gives the affine canonical pair, and then
    // by 𝒯_A the metric one (A1 [I | 0], …).
    const CanonicalAffinePair aff = CanonicalAffine(P1, P2);
    EXPECT_MATRIX_NEAR(proj.first * f.T_P, aff.first, kIdentityTol);
    EXPECT_MATRIX_NEAR(proj.second * f.T_P, aff.second, kIdentityTol);
    const Matrix3x4d m1 = aff.first * f.T_A, m2 = aff.second * f.T_A;
    const CameraDecomposition d1 = DecomposeCamera(P1);
    EXPECT_MATRIX_NEAR(m1.leftCols<3>(), d1.A, kIdentityTol);
    // The metric pair differs from the true cameras by a similarity: same A2, R, t.
    const CanonicalEuclideanPair e_true = CanonicalEuclidean(P1, P2);
    const CanonicalEuclideanPair e_up = CanonicalEuclidean(m1, m2);
    EXPECT_MATRIX_NEAR(e_up.A2, e_true.A2, 1e-9);
    EXPECT_MATRIX_NEAR(e_up.R, e_true.R, 1e-9);
    // Λ = diag(1,1,1,λ) with λ = ‖e2‖/λ_w < 0 is a point reflection: the direction of
    // translation then flips (the twisted-pair ambiguity that cheirality resolves).
    const Eigen::Vector3d t_expected = f.Lambda(3, 3) > 0 ? e_true.t : Eigen::Vector3d(-e_true.t);
    EXPECT_MATRIX_NEAR(e_up.t, t_expected, 1e-9);
    // Points follow with the inverse: X_affine = 𝒯_P⁻¹ X_projective images are preserved.
    const Eigen::Vector4d X = rng.PointNearOrigin();
    const Eigen::Vector4d Xp = proj.T * X;
    const Eigen::Vector4d Xa = TransformPoint(Xp, f.T_P.inverse());
    EXPECT_UP_TO_SCALE(TransformCamera(proj.second, f.T_P.inverse()) * Xa, P2 * X, kIdentityTol);
  }
}

TEST(StratifyPlane, GivesTheThreeLevelsOfThePlaneTable) {
  Random rng(66);
  for (int trial = 0; trial < kTrials; ++trial) {
    // World = camera-1 frame, so the plane nᵀM = d is directly in camera-1 coordinates.
    const Eigen::Matrix3d A1 = rng.Intrinsics(), A2 = rng.Intrinsics();
    const Matrix3x4d P1 = ComposeCamera(A1, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(),
                                        rng.Uniform(0.5, 2.0));
    const Matrix3x4d P2 = rng.CameraWithIntrinsics(A2);
    const Eigen::Vector3d n = Eigen::Vector3d(rng.Normal(), rng.Normal(), 3.0).normalized();
    const double d = rng.Uniform(2.0, 6.0);
    const StratifiedPlane s = StratifyPlane(P1, P2, Eigen::Vector4d(n.x(), n.y(), n.z(), -d));
    EXPECT_MATRIX_NEAR(s.n_over_d, n / d, kIdentityTol);
    EXPECT_MATRIX_NEAR(s.r, PlaneAtInfinityVector(P1, P2) + s.nu, 1e-15);
    // Euclidean homography (eq. 54) with the unnormalised T.
    const RelativeMotion m = RelativeMotionFromProjections(P1, P2);
    const Eigen::Matrix3d H54 = A2 * (m.R + m.T * n.transpose() / d) * A1.inverse();
    EXPECT_UP_TO_SCALE(
        PlaneHomographyFromProjections(P1, P2, Eigen::Vector4d(n.x(), n.y(), n.z(), -d)), H54,
        kIdentityTol);
  }
}

TEST(EuclideanInput, RejectsBadEssentialAndCoincidentCentres) {
  Random rng(67);
  EXPECT_THROW(CheckEssential(rng.NormalMatrix(3, 3)), std::invalid_argument);
  EXPECT_THROW(EssentialCandidates(Eigen::Matrix3d::Identity()), std::invalid_argument);
  EXPECT_THROW(EssentialFromMotion(rng.NormalMatrix(3, 3), Eigen::Vector3d(1, 0, 0)),
               std::invalid_argument);
  EXPECT_THROW(EssentialFromMotion(rng.Rotation(), Eigen::Vector3d::Zero()), std::invalid_argument);
  const Matrix3x4d P = rng.Camera();
  EXPECT_THROW(CanonicalEuclidean(P, 2.0 * P), std::invalid_argument);
  const Eigen::Matrix3d E = EssentialFromMotion(rng.Rotation(), Eigen::Vector3d(1, 0, 0));
  EXPECT_THROW(DecomposeEssential(E, {}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace stratview
