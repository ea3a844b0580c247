#include "stratview/projective/multi_view.h"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include "stratview/base/homogeneous.h"
#include "stratview/base/random.h"
#include "stratview/camera/camera.h"
#include "stratview/projective/reconstruction.h"
#include "testing/matchers.h"
#include "testing/scenes.h"

namespace stratview {
namespace {

using testing::kIdentityTol;
using testing::kTrials;

Eigen::Matrix3d Hinf(const Matrix3x4d& a, const Matrix3x4d& b) {
  return b.leftCols<3>() * a.leftCols<3>().inverse();
}

TEST(ProjectiveComposition, EquationThirtyFiveHoldsWithScaleConsistentQuantities) {
  Random rng(71);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera(), P3 = rng.Camera();
    const ThreeViewProjective t = ThreeViewProjectiveFromProjections(P1, P2, P3);
    // eq. (35)
    EXPECT_MATRIX_NEAR(t.S23 * t.e21 + t.e32 * t.q2.dot(t.e21), t.e31, kIdentityTol);
    const Eigen::Matrix3d S13 =
        t.S23 * t.S12 +
        t.e32 * (t.q2.transpose() * t.S12 + t.e12.transpose() / t.e12.squaredNorm()) +
        t.e31 * t.q1.transpose();
    EXPECT_MATRIX_NEAR(S13, t.S13, kIdentityTol);
    // eq. (38–39), normalised.
    EXPECT_MATRIX_NEAR(t.S23 * t.e_N21 + t.beta2 * t.e_N32 * t.q_N2.dot(t.e_N21), t.beta1 * t.e_N31,
                       kIdentityTol);
    const Eigen::Matrix3d S13n =
        t.S23 * t.S12 +
        t.beta2 * t.e_N32 * (t.q_N2.transpose() * t.S12 + t.gamma1 * t.e_N12.transpose()) +
        t.beta1 * t.e_N31 * t.q_N1.transpose();
    EXPECT_MATRIX_NEAR(S13n, t.S13, kIdentityTol);
    // ComposeProjective needs only the 1–2, 2–3 descriptions and (β2, q_N2, γ1, e_N12).
    const ProjectiveComposition c =
        ComposeProjective(t.S12, t.e_N21, t.S23, t.e_N32, t.beta2, t.q_N2, t.gamma1, t.e_N12);
    EXPECT_MATRIX_NEAR(c.S13, t.S13, kIdentityTol);
    EXPECT_MATRIX_NEAR(c.beta1_e_N31, t.beta1 * t.e_N31, kIdentityTol);
  }
}

TEST(ThreeViewCanonical, TableThreeFirstDecompositionReproducesTheThirdCamera) {
  Random rng(72);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera(), P3 = rng.Camera();
    const ThreeViewProjective t = ThreeViewProjectiveFromProjections(P1, P2, P3);
    const CanonicalProjectivePair c = CanonicalProjective(P1, P2);
    Matrix3x4d I3;
    I3 << t.S13 - t.beta1 * t.e_N31 * t.q_N1.transpose(), t.beta1 * t.e_N31;
    EXPECT_MATRIX_NEAR(I3 * c.T, P3, kIdentityTol);
    const CanonicalNView n = CanonicalProjectiveNView({P1, P2, P3});
    EXPECT_MATRIX_NEAR(n.cameras[2], I3, 1e-9);
  }
}

TEST(TrifocalResidual, VanishesForConsistentAndNotForPerturbedFs) {
  Random rng(73);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera(), P3 = rng.Camera();
    const Eigen::Matrix3d F12 = FundamentalFromProjections(P1, P2);
    const Eigen::Matrix3d F13 = FundamentalFromProjections(P1, P3);
    const Eigen::Matrix3d F23 = FundamentalFromProjections(P2, P3);
    EXPECT_LE(TrifocalResidual(F12, F13, F23).maxCoeff(), 1e-10);
    // F23 of another camera is inconsistent.
    const Eigen::Matrix3d Fbad = FundamentalFromProjections(P2, rng.Camera());
    EXPECT_GT(TrifocalResidual(F12, F13, Fbad).maxCoeff(), 1e-4);
  }
}

TEST(ThreeViewFromFundamentals, ReproducesTheThreeFundamentalMatrices) {
  Random rng(74);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera(), P3 = rng.Camera();
    const Eigen::Matrix3d F12 = FundamentalFromProjections(P1, P2);
    const Eigen::Matrix3d F13 = 3.0 * FundamentalFromProjections(P1, P3);  // any scales
    const Eigen::Matrix3d F23 = -0.2 * FundamentalFromProjections(P2, P3);
    const ThreeViewReconstruction r = ThreeViewFromFundamentals(F12, F13, F23);
    EXPECT_MATRIX_NEAR(r.P1.leftCols<3>(), Eigen::Matrix3d::Identity(), 0.0);
    EXPECT_UP_TO_SCALE(FundamentalFromProjections(r.P1, r.P2), F12, kIdentityTol);
    EXPECT_UP_TO_SCALE(FundamentalFromProjections(r.P1, r.P3), F13, kIdentityTol);
    EXPECT_UP_TO_SCALE(FundamentalFromProjections(r.P2, r.P3), F23, kIdentityTol);
    EXPECT_LE(r.f23_residual, kIdentityTol);
    // The recovered triplet is a projective transformation of the true one.
    const PairTransform g = TransformBetweenCameraPairs(P1, P2, r.P1, r.P2);
    EXPECT_UP_TO_SCALE(P3 * g.G, r.P3, 1e-8);
    // Global → local → global: given F12, F13 with the scales of the global representation
    // (F1j = [e_Nj1]ₓ S1j), the recovered β1 and q_N1 are those of eq. (37) and (41).
    const ThreeViewProjective t = ThreeViewProjectiveFromProjections(P1, P2, P3);
    const ThreeViewReconstruction g2 =
        ThreeViewFromFundamentals(Skew(t.e_N21) * t.S12, Skew(t.e_N31) * t.S13, F23);
    EXPECT_NEAR(g2.beta1, t.beta1, 1e-8 * t.beta1);
    EXPECT_MATRIX_NEAR(g2.q_N1, t.q_N1, 1e-8);
    // β1 follows the scale λ13 chosen for F13 (seed §5.4), q_N1 does not.
    const ThreeViewReconstruction g3 =
        ThreeViewFromFundamentals(Skew(t.e_N21) * t.S12, -2.0 * Skew(t.e_N31) * t.S13, F23);
    EXPECT_NEAR(g3.beta1, -2.0 * t.beta1, 1e-8 * t.beta1);
    EXPECT_MATRIX_NEAR(g3.q_N1, t.q_N1, 1e-8);
  }
}

TEST(ThreeViewFromFundamentals, RejectsCollinearCentresAndCoincidentViews) {
  Random rng(75);
  const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera();
  const Eigen::Vector3d C1 = OpticalCenter(P1).head<3>(), C2 = OpticalCenter(P2).head<3>();
  const Eigen::Vector3d C3 = C1 + 2.5 * (C2 - C1);
  const Eigen::Matrix3d M = rng.Intrinsics() * rng.Rotation();
  Matrix3x4d P3;
  P3 << M, -M * C3;
  const Eigen::Matrix3d F12 = FundamentalFromProjections(P1, P2);
  EXPECT_THROW(ThreeViewFromFundamentals(F12, FundamentalFromProjections(P1, P3),
                                         FundamentalFromProjections(P2, P3)),
               std::invalid_argument);
  EXPECT_THROW(CameraFromFundamentals({P1, P2}, {FundamentalFromProjections(P1, P3),
                                                 FundamentalFromProjections(P2, P3)}),
               std::invalid_argument);
  // Two coincident views have no F at all.
  EXPECT_THROW(FundamentalFromProjections(P1, 2.0 * P1), std::invalid_argument);
  EXPECT_THROW(ThreeViewFromFundamentals(F12, Eigen::Matrix3d::Zero(), F12), std::invalid_argument);
}

TEST(CamerasFromFundamentalGraph, ChainsTenViewsConsistently) {
  Random rng(76);
  for (int n = 3; n <= 10; ++n) {
    Matrix34dList P;
    for (int i = 0; i < n; ++i) P.push_back(rng.Camera());
    FundamentalGraph F;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < std::min(n, i + 3); ++j)  // each view sees the next two
        F[{i, j}] = FundamentalFromProjections(P[i], P[j]);
    const Matrix34dList Q = CamerasFromFundamentalGraph(F, n);
    ASSERT_EQ(static_cast<int>(Q.size()), n);
    for (const auto& [key, f] : F)
      EXPECT_UP_TO_SCALE(FundamentalFromProjections(Q[key.first], Q[key.second]), f, 1e-8);
    // And they are one projective transformation away from the truth.
    const PairTransform g = TransformBetweenCameraPairs(P[0], P[1], Q[0], Q[1]);
    for (int i = 2; i < n; ++i) EXPECT_UP_TO_SCALE(P[i] * g.G, Q[i], 1e-7);
    const CanonicalNView c = CanonicalProjectiveNView(P);
    EXPECT_EQ(c.parameters.invariant, 11 * n - 15);
    EXPECT_EQ(c.parameters.total(), 11 * n);
    for (int i = 0; i < n; ++i) EXPECT_MATRIX_NEAR(c.cameras[i] * c.T, P[i], 1e-9);
  }
  FundamentalGraph only01;
  only01[{0, 1}] = FundamentalFromProjections(rng.Camera(), rng.Camera());
  only01[{1, 2}] = FundamentalFromProjections(rng.Camera(), rng.Camera());
  EXPECT_THROW(CamerasFromFundamentalGraph(only01, 3), std::invalid_argument);
}

TEST(ResectCamera, RecoversTheCameraFromSixOrMorePoints) {
  Random rng(77);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Matrix3x4d P = rng.Camera();
    Vector4dList X;
    Vector3dList x;
    for (int i = 0; i < 8; ++i) {
      X.push_back(rng.PointNearOrigin());
      x.push_back(P * X.back());
    }
    EXPECT_UP_TO_SCALE(ResectCamera(X, x), P, 1e-9);
  }
  Vector4dList X(5, Eigen::Vector4d(0, 0, 0, 1));
  Vector3dList x(5, Eigen::Vector3d(0, 0, 1));
  EXPECT_THROW(ResectCamera(X, x), std::invalid_argument);
  // Coplanar points do not determine a camera.
  const Matrix3x4d P = rng.Camera();
  X.clear();
  x.clear();
  for (int i = 0; i < 10; ++i) {
    X.emplace_back(rng.Uniform(-1, 1), rng.Uniform(-1, 1), 0.0, 1.0);
    x.push_back(P * X.back());
  }
  EXPECT_THROW(ResectCamera(X, x), std::invalid_argument);
  // The robust-loop form: nothing for the degenerate configuration, an exception only for bad
  // input; the camera otherwise.
  EXPECT_FALSE(TryResectCamera(X, x).has_value());
  EXPECT_THROW(TryResectCamera(Vector4dList(5, Eigen::Vector4d(0, 0, 0, 1)),
                               Vector3dList(5, Eigen::Vector3d(0, 0, 1))),
               std::invalid_argument);
  X.clear();
  x.clear();
  for (int i = 0; i < 8; ++i) {
    X.push_back(rng.PointNearOrigin());
    x.push_back(P * X.back());
  }
  const std::optional<Matrix3x4d> Q = TryResectCamera(X, x);
  ASSERT_TRUE(Q.has_value());
  EXPECT_UP_TO_SCALE(*Q, P, 1e-9);
}

TEST(PredictPoint, TransfersExactlyAndReportsTheCriticalSet) {
  Random rng(78);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera(), P3 = rng.Camera();
    // Transfer with cameras recovered from F's only (a projective frame).
    const ThreeViewReconstruction r = ThreeViewFromFundamentals(FundamentalFromProjections(P1, P2),
                                                                FundamentalFromProjections(P1, P3),
                                                                FundamentalFromProjections(P2, P3));
    const Eigen::Vector4d X = rng.PointNearOrigin();
    EXPECT_UP_TO_SCALE(PredictPoint(r.P1, r.P2, r.P3, P1 * X, P2 * X), P3 * X, 1e-8);
    // A point on the baseline C1C2 images at the epipoles: critical.
    const Eigen::Vector4d B = 0.3 * OpticalCenter(P1) + 0.7 * OpticalCenter(P2);
    EXPECT_THROW(PredictPoint(P1, P2, P3, P1 * B, P2 * B), std::invalid_argument);
  }
}

}  // namespace
}  // namespace stratview

namespace stratview {
namespace {

TEST(ResectCamera, HandlesPointsAtAndAcrossThePlaneAtInfinityOfTheFrame) {
  // A projective frame in which some points lie at infinity (w = 0) or on either side of it:
  // the DLT must not dehomogenise them.
  Random rng(611);
  for (int trial = 0; trial < 10; ++trial) {
    const Matrix3x4d P = rng.Camera();
    Vector4dList X;
    Vector3dList x;
    for (int i = 0; i < 12; ++i) {
      Eigen::Vector4d Xi = rng.PointNearOrigin();
      Xi(3) = i == 0 ? 0.0 : rng.Uniform(-1.0, 1.0) * (i % 3 == 0 ? 1e-9 : 1.0);
      X.push_back(Xi);
      x.push_back(P * Xi);
    }
    EXPECT_UP_TO_SCALE(ResectCamera(X, x), P, 1e-8);
  }
}

}  // namespace
}  // namespace stratview
