#include "stratview/affine/propagation.h"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include "stratview/affine/infinity_homography.h"
#include "stratview/base/homogeneous.h"
#include "stratview/base/random.h"
#include "stratview/camera/camera.h"
#include "stratview/projective/plane_homography.h"
#include "stratview/projective/reconstruction.h"
#include "testing/matchers.h"
#include "testing/scenes.h"

namespace stratview {
namespace {

using testing::kIdentityTol;
using testing::kTrials;

TEST(AffineComposition, EquationsThirtyThreeAndThirtyFourHold) {
  Random rng(81);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera(), P3 = rng.Camera();
    const AffineComposition c = ComposeAffine(InfinityHomography(P1, P2), SecondEpipole(P1, P2),
                                              InfinityHomography(P2, P3), SecondEpipole(P2, P3));
    EXPECT_MATRIX_NEAR(c.H13, InfinityHomography(P1, P3), kIdentityTol);
    EXPECT_MATRIX_NEAR(c.e31, SecondEpipole(P1, P3), kIdentityTol);
    // Unimodular (Q, s), unit-determinant normalisation: Q13 = Q23 Q12, s31 = Q23 s21 + s32.
    const UnimodularPair u12 = Unimodular(P1, P2), u23 = Unimodular(P2, P3),
                         u13 = Unimodular(P1, P3);
    EXPECT_MATRIX_NEAR(u23.Q * u12.Q, u13.Q, kIdentityTol);
    EXPECT_MATRIX_NEAR(u23.Q * u12.s + u23.s, u13.s, kIdentityTol);
    // eq. (48): the epipole ratios by least-squares vector division.
    const Eigen::Vector3d e21 = SecondEpipole(P1, P2), e31 = SecondEpipole(P1, P3),
                          e32 = SecondEpipole(P2, P3);
    const Eigen::Vector2d b = AffineEpipoleRatios(InfinityHomography(P2, P3), e21.normalized(),
                                                  e31.normalized(), e32.normalized());
    EXPECT_NEAR(b(0), e31.norm() / e21.norm(), 1e-9 * b(0));
    EXPECT_NEAR(b(1), e32.norm() / e21.norm(), 1e-9 * b(1));
    // eq. (56): F13 = cof(H∞23) F12 + F23 H∞12, scale-consistent.
    const Eigen::Matrix3d F13 =
        Cofactor(InfinityHomography(P2, P3)) * FundamentalFromProjections(P1, P2) +
        FundamentalFromProjections(P2, P3) * InfinityHomography(P1, P2);
    EXPECT_MATRIX_NEAR(F13, FundamentalFromProjections(P1, P3), kIdentityTol);
    // Last member of eq. (56) and its normalised form eq. (58):
    // F13 = det(H∞23) H∞32ᵀ([e21]ₓ − [e23]ₓ) H∞12 ∼ H∞32ᵀ(γ2[e_N21]ₓ − β2[e_N23]ₓ) H∞12.
    const Eigen::Matrix3d H12 = InfinityHomography(P1, P2), H23 = InfinityHomography(P2, P3),
                          H32 = InfinityHomography(P3, P2);
    const Eigen::Vector3d e23 = SecondEpipole(P3, P2);
    EXPECT_MATRIX_NEAR(H23.determinant() * H32.transpose() * (Skew(e21) - Skew(e23)) * H12,
                       FundamentalFromProjections(P1, P3), kIdentityTol);
    const double gamma2 = e32.norm() / e23.norm(), beta2 = e32.norm() / e21.norm();
    EXPECT_UP_TO_SCALE(
        H32.transpose() * (gamma2 * Skew(e21.normalized()) - beta2 * Skew(e23.normalized())) * H12,
        FundamentalFromProjections(P1, P3), kIdentityTol);
  }
}

TEST(PlaneAtInfinity, IsRecoveredFromOneInfinityHomographyInAProjectiveFrame) {
  Random rng(82);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera(), P3 = rng.Camera();
    const Eigen::Matrix4d G = rng.SpaceHomography();  // a projective frame: cameras P G
    const Matrix3x4d Q1 = P1 * G, Q2 = P2 * G, Q3 = P3 * G;
    const PlaneAtInfinity pi =
        PlaneAtInfinityFromHomography(Q1, Q2, 5.0 * InfinityHomography(P1, P2));
    EXPECT_LE(pi.residual, 1e-10);
    // In the frame of Q, the plane at infinity is Gᵀ [0 0 0 1]ᵀ.
    EXPECT_UP_TO_SCALE(pi.plane, Eigen::Vector4d(G.transpose() * Eigen::Vector4d::UnitW()), 1e-9);
    EXPECT_UP_TO_SCALE(HomographyFromPlane(Q2, Q3, pi.plane), InfinityHomography(P2, P3), 1e-9);
    EXPECT_UP_TO_SCALE(HomographyFromPlane(Q1, Q3, pi.plane), InfinityHomography(P1, P3), 1e-9);
  }
}

TEST(PropagateInfinityHomography, GivesEveryPairFromOneAndTheFundamentalMatrices) {
  Random rng(83);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera(), P3 = rng.Camera();
    const PropagatedInfinityHomographies p = PropagateInfinityHomography(
        FundamentalFromProjections(P1, P2), FundamentalFromProjections(P2, P3),
        FundamentalFromProjections(P1, P3), InfinityHomography(P1, P2));
    EXPECT_UP_TO_SCALE(p.H23, InfinityHomography(P2, P3), 1e-8);
    EXPECT_UP_TO_SCALE(p.H13, InfinityHomography(P1, P3), 1e-8);
    EXPECT_NEAR(p.H23(2, 2), 1.0, 1e-12);
  }
}

TEST(PropagateInfinityHomography, RejectsAnIncompatibleHomography) {
  Random rng(84);
  const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera(), P3 = rng.Camera();
  EXPECT_THROW(PropagateInfinityHomography(
                   FundamentalFromProjections(P1, P2), FundamentalFromProjections(P2, P3),
                   FundamentalFromProjections(P1, P3), rng.NormalMatrix(3, 3)),
               std::invalid_argument);
  // Collinear centres: the epipole ratios are not determined.
  const Eigen::Vector3d e(0.3, 0.4, 0.5);
  EXPECT_THROW(AffineEpipoleRatios(Eigen::Matrix3d::Identity(), e, e, -e), std::invalid_argument);
}

TEST(CanonicalAffineNView, ReproducesTheCamerasWithTableFourCounts) {
  Random rng(85);
  for (int n = 2; n <= 10; ++n) {
    Matrix34dList P;
    for (int i = 0; i < n; ++i) P.push_back(rng.Camera());
    const CanonicalAffineNView c = CanonicalAffineNViewFromProjections(P);
    EXPECT_EQ(c.parameters.invariant, 11 * n - 12);
    EXPECT_EQ(c.parameters.total(), 11 * n);
    for (int i = 0; i < n; ++i) {
      EXPECT_MATRIX_NEAR(c.cameras[i] * c.T, P[i], 1e-9);
      if (i > 0) {
        Matrix3x4d expected;
        expected << c.H_inf[i], c.beta[i] * c.e_N[i];
        EXPECT_MATRIX_NEAR(c.cameras[i], expected, 1e-9);  // [H∞1i | β_i e_N i1]
      }
    }
    EXPECT_NEAR(c.beta[1], 1.0, 1e-12);
    const CanonicalUnimodularNView u = CanonicalUnimodularNViewFromProjections(P);
    EXPECT_EQ(u.parameters.invariant, 11 * n - 11);
    EXPECT_EQ(u.parameters.total(), 11 * n);
    EXPECT_NEAR((u.T.topLeftCorner<3, 3>().determinant()), 1.0, 1e-9);
    for (int i = 0; i < n; ++i) {
      EXPECT_MATRIX_NEAR(u.cameras[i] * u.T, P[i], 1e-9);
      Matrix3x4d expected;
      expected << u.Q[i], u.s[i];
      EXPECT_MATRIX_NEAR(u.cameras[i], u.kappa[i] * expected, 1e-9);  // κ_i [Q_1i | s_i1]
      EXPECT_NEAR(u.Q[i].determinant(), 1.0, 1e-9);
    }
  }
}

}  // namespace
}  // namespace stratview

namespace stratview {
namespace {

// Scales every X so that its first three coordinates equal x1 (the canonical first camera
// [I | 0] images X at its first three coordinates); returns the fourth coordinates.
std::vector<double> FourthCoordinates(const Vector4dList& X, const Vector3dList& x1) {
  std::vector<double> w;
  for (size_t i = 0; i < X.size(); ++i) {
    const double s = x1[i].dot(X[i].head<3>()) / X[i].head<3>().squaredNorm();
    w.push_back(X[i](3) * s);
  }
  return w;
}

TEST(RelativeAffineStructure, ReconstructionsFromPairsOneTwoAndOneThreeDifferByAnAffinity) {
  Random rng(86);
  for (int trial = 0; trial < 20; ++trial) {
    const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera(), P3 = rng.Camera();
    const Eigen::Vector4d plane(0.3, -0.2, 1.0, 0.4);
    Vector4dList X;
    Vector3dList x1, x2, x3;
    for (int i = 0; i < 12; ++i) {
      X.push_back(rng.PointNearOrigin());
      x1.push_back(P1 * X.back());
      x2.push_back(P2 * X.back());
      x3.push_back(P3 * X.back());
    }
    const Eigen::Matrix3d F12 = FundamentalFromProjections(P1, P2);
    const Eigen::Matrix3d F13 = FundamentalFromProjections(P1, P3);
    const CameraPair a = RelativeAffineCameras(F12, PlaneHomographyFromProjections(P1, P2, plane));
    const CameraPair b = RelativeAffineCameras(F13, PlaneHomographyFromProjections(P1, P3, plane));
    const auto wa = FourthCoordinates(TriangulatePoints(a.P1, a.P2, x1, x2), x1);
    const auto wb = FourthCoordinates(TriangulatePoints(b.P1, b.P2, x1, x3), x1);
    // X_b = diag(1, 1, 1, λ) X_a: one ratio for all points.
    for (size_t i = 1; i < wa.size(); ++i)
      EXPECT_NEAR(wb[i] / wa[i], wb[0] / wa[0], 1e-7 * std::abs(wb[0] / wa[0]));
    // Whereas the projective canonical frames of the two pairs differ by a general homography.
    const CameraPair pa = CamerasFromFundamental(F12), pb = CamerasFromFundamental(F13);
    const auto qa = FourthCoordinates(TriangulatePoints(pa.P1, pa.P2, x1, x2), x1);
    const auto qb = FourthCoordinates(TriangulatePoints(pb.P1, pb.P2, x1, x3), x1);
    double spread = 0.0;
    for (size_t i = 1; i < qa.size(); ++i)
      spread = std::max(spread, std::abs(qb[i] / qa[i] - qb[0] / qa[0]) / std::abs(qb[0] / qa[0]));
    EXPECT_GT(spread, 1e-3);
    // The plane Π has X4 = 0 in the relative affine frame.
    const CanonicalRelativeAffinePair c = CanonicalRelativeAffine(P1, P2, plane);
    EXPECT_MATRIX_NEAR(c.first * c.T, P1, kIdentityTol);
    EXPECT_MATRIX_NEAR(c.second * c.T, P2, kIdentityTol);
    EXPECT_UP_TO_SCALE(c.H_plane, PlaneHomographyFromProjections(P1, P2, plane), kIdentityTol);
    Eigen::Vector3d q(rng.Normal(), rng.Normal(), 0.0);
    q.z() = -(plane.head<2>().dot(q.head<2>()) + plane(3)) / plane(2);
    const Eigen::Vector4d Xp = c.T * q.homogeneous();
    EXPECT_NEAR(Xp(3) / Xp.head<3>().norm(), 0.0, 1e-9);
  }
}

}  // namespace
}  // namespace stratview
