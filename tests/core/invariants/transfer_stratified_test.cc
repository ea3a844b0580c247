// Transfer (seed 001 §6) and stratified invariants (Table 1, seed 000 §6.2).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "stratview/base/homogeneous.h"
#include "stratview/base/random.h"
#include "stratview/camera/camera.h"
#include "stratview/invariants/stratified.h"
#include "stratview/invariants/transfer.h"
#include "stratview/projective/two_view.h"
#include "testing/scale.h"

namespace stratview {
namespace {

double PixelError(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return (a.hnormalized() - b.hnormalized()).norm();
}

TEST(Transfer, EveryMethodIsExactOnNoiseFreeTriplets) {
  Random rng(31);
  for (int t = 0; t < testing::Trials(20); ++t) {
    const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera(), P3 = rng.Camera();
    Vector3dList x1, x2, x3;
    for (int k = 0; k < 30; ++k) {
      const Eigen::Vector4d X = rng.PointNearOrigin();
      x1.push_back(P1 * X);
      x2.push_back(P2 * X);
      x3.push_back(P3 * X);
    }
    const Eigen::Matrix3d F13 = FundamentalFromProjections(P1, P3),
                          F23 = FundamentalFromProjections(P2, P3);
    const TrifocalTensor T = TrifocalTensorFromCameras(P1, P2, P3);
    const TrifocalTensor Te = EstimateTrifocalTensor(x1, x2, x3);
    const auto rec = TransferByReconstruction(P1, P2, Vector3dList(x1.begin(), x1.begin() + 8),
                                              Vector3dList(x2.begin(), x2.begin() + 8),
                                              Vector3dList(x3.begin(), x3.begin() + 8), x1, x2);
    for (int k = 0; k < 30; ++k) {
      EXPECT_LE(TrifocalResidual(T, x1[k], x2[k], x3[k]), 1e-9);
      const TransferPoint e = EpipolarTransfer(F13, F23, x1[k], x2[k], 0.0);
      if (e.conditioning > 1e-3) EXPECT_LE(PixelError(e.x, x3[k]), 1e-6);
      const TransferPoint tt = TrifocalTransfer(T, x1[k], x2[k]);
      EXPECT_FALSE(tt.degenerate) << tt.reason;
      EXPECT_LE(PixelError(tt.x, x3[k]), 1e-6);
      EXPECT_LE(PixelError(TrifocalTransfer(Te, x1[k], x2[k]).x, x3[k]), 1e-6);
      EXPECT_FALSE(rec.points[k].degenerate);
      EXPECT_LE(PixelError(rec.points[k].x, x3[k]), 1e-6);
    }
  }
}

TEST(Transfer, CriticalSetsAreReported) {
  Random rng(32);
  const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera(), P3 = rng.Camera();
  const Eigen::Vector4d C1 = OpticalCenter(P1), C2 = OpticalCenter(P2), C3 = OpticalCenter(P3);
  // A point in the trifocal plane: epipolar transfer is degenerate, trilinear transfer is not.
  const Eigen::Vector4d X = 0.3 * C1 + 0.3 * C2 + 0.4 * C3;
  const TransferPoint e = EpipolarTransfer(FundamentalFromProjections(P1, P3),
                                           FundamentalFromProjections(P2, P3), P1 * X, P2 * X);
  EXPECT_TRUE(e.degenerate);
  const TransferPoint t = TrifocalTransfer(TrifocalTensorFromCameras(P1, P2, P3), P1 * X, P2 * X);
  EXPECT_FALSE(t.degenerate) << t.reason;
  EXPECT_LE(PixelError(t.x, P3 * X), 1e-6);
  // A point on the baseline of views 1–2: the critical set of both trilinear and reconstruction
  // transfer.
  const Eigen::Vector4d B = 0.6 * C1 + 0.4 * C2;
  EXPECT_TRUE(TrifocalTransfer(TrifocalTensorFromCameras(P1, P2, P3), P1 * B, P2 * B).degenerate);
  Vector3dList r1, r2, r3;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector4d Y = rng.PointNearOrigin();
    r1.push_back(P1 * Y);
    r2.push_back(P2 * Y);
    r3.push_back(P3 * Y);
  }
  const auto rec = TransferByReconstruction(P1, P2, r1, r2, r3, {P1 * B}, {P2 * B});
  EXPECT_TRUE(rec.points[0].degenerate);
  EXPECT_THROW(EstimateTrifocalTensor(Vector3dList(r1.begin(), r1.begin() + 6),
                                      Vector3dList(r2.begin(), r2.begin() + 6),
                                      Vector3dList(r3.begin(), r3.begin() + 6)),
               std::invalid_argument);
  EXPECT_THROW(TransferByReconstruction(P1, P2, Vector3dList(r1.begin(), r1.begin() + 5),
                                        Vector3dList(r2.begin(), r2.begin() + 5),
                                        Vector3dList(r3.begin(), r3.begin() + 5), {}, {}),
               std::invalid_argument);
}

Vector4dList RandomPoints(Random& rng, int n) {
  Vector4dList X;
  for (int k = 0; k < n; ++k) X.push_back(rng.PointNearOrigin());
  return X;
}

Vector4dList Map(const Eigen::Matrix4d& H, const Vector4dList& X) {
  Vector4dList Y;
  for (const auto& p : X) Y.push_back(H * p);
  return Y;
}

Eigen::Matrix4d RandomSimilarity(Random& rng) {
  Eigen::Matrix4d S = Eigen::Matrix4d::Identity();
  S.topLeftCorner<3, 3>() = rng.Uniform(0.2, 5) * rng.Rotation();
  S.topRightCorner<3, 1>() = Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal());
  return S;
}

TEST(Stratified, EachLevelIsInvariantUnderItsGroupOnlyAndRefusesFinerLevels) {
  Random rng(33);
  for (int t = 0; t < testing::Trials(20); ++t) {
    const Vector4dList X = RandomPoints(rng, 8);
    const Eigen::Matrix4d H = rng.SpaceHomography(), A = rng.SpaceAffinity(),
                          S = RandomSimilarity(rng);
    const Structure sim{Stratum::similarity, X};
    for (Stratum level : {Stratum::projective, Stratum::affine, Stratum::similarity}) {
      const auto I = PointInvariants(sim, level).values;
      // Invariant under its own group …
      const Eigen::Matrix4d G = level == Stratum::projective ? H : level == Stratum::affine ? A : S;
      const auto J = PointInvariants(Structure{Stratum::similarity, Map(G, X)}, level).values;
      EXPECT_LE((I - J).norm() / I.norm(), 1e-9) << StratumName(level);
      // … and changed by the next more general one.
      if (level != Stratum::projective) {
        const Eigen::Matrix4d G2 = level == Stratum::affine ? H : A;
        const auto K = PointInvariants(Structure{Stratum::similarity, Map(G2, X)}, level).values;
        EXPECT_GT((I - K).norm() / I.norm(), 1e-3) << StratumName(level);
      }
    }
    const auto count = PointInvariants(sim, Stratum::similarity).values.size();
    EXPECT_EQ(count, 3 * 8 - 7);
    EXPECT_EQ(PointInvariants(sim, Stratum::affine).values.size(), 3 * (8 - 4));
    EXPECT_EQ(PointInvariants(sim, Stratum::projective).values.size(), 3 * (8 - 5));
    // Named measurements.
    EXPECT_NEAR(Angle(sim, 0, 1, 2), Angle(Structure{Stratum::similarity, Map(S, X)}, 0, 1, 2),
                1e-9);
    EXPECT_NEAR(LengthRatio(sim, 0, 1, 2, 3),
                LengthRatio(Structure{Stratum::similarity, Map(S, X)}, 0, 1, 2, 3), 1e-9);
    const Structure aff{Stratum::affine, X};
    EXPECT_NEAR(VolumeRatio(aff, {0, 1, 2, 3}, {4, 5, 6, 7}),
                VolumeRatio(Structure{Stratum::affine, Map(A, X)}, {0, 1, 2, 3}, {4, 5, 6, 7}),
                1e-9);
    EXPECT_LE((Map(A, {Midpoint(aff, 0, 1)})[0].hnormalized() -
               Midpoint(Structure{Stratum::affine, Map(A, X)}, 0, 1).hnormalized())
                  .norm(),
              1e-9);
    // Refusals.
    const Structure proj{Stratum::projective, X};
    EXPECT_THROW(PointInvariants(proj, Stratum::affine), std::invalid_argument);
    EXPECT_THROW(Angle(proj, 0, 1, 2), std::invalid_argument);
    EXPECT_THROW(VolumeRatio(proj, {0, 1, 2, 3}, {4, 5, 6, 7}), std::invalid_argument);
    EXPECT_THROW(Length(sim, 0, 1), std::invalid_argument);
    EXPECT_THROW(LengthRatio(aff, 0, 1, 2, 3), std::invalid_argument);
  }
}

TEST(Stratified, AffineStructureFromAPlaneAtInfinityAndParallelRatios) {
  Random rng(34);
  const Vector4dList X = RandomPoints(rng, 6);
  const Eigen::Matrix4d H = rng.SpaceHomography();
  // π∞ of the distorted frame: H⁻ᵀ (0, 0, 0, 1).
  const Eigen::Vector4d pi = H.inverse().transpose() * Eigen::Vector4d::UnitW();
  const Structure a = AffineStructure(Map(H, X), pi);
  const Structure truth{Stratum::affine, X};
  const auto I = PointInvariants(a, Stratum::affine).values,
             J = PointInvariants(truth, Stratum::affine).values;
  EXPECT_LE((I - J).norm() / J.norm(), 1e-9);
  // Parallel segments: X1 → X1 + 2d, X3 → X3 + d.
  const Eigen::Vector3d d(0.3, -0.2, 0.5);
  Vector4dList Y = {X[0], (X[0].head<3>() + 2 * d).homogeneous(), X[2],
                    (X[2].head<3>() + d).homogeneous()};
  const Structure ya = AffineStructure(Map(H, Y), pi);
  EXPECT_NEAR(ParallelLengthRatio(ya, 0, 1, 2, 3), 2.0, 1e-9);
  EXPECT_THROW(ParallelLengthRatio(Structure{Stratum::affine, X}, 0, 1, 2, 3),
               std::invalid_argument);  // not parallel
  EXPECT_THROW(AffineStructure(X, Eigen::Vector4d::Zero()), std::invalid_argument);
}

}  // namespace
}  // namespace stratview
