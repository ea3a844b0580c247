#include "stratview/metric/kruppa.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <limits>

#include "stratview/affine/affine_calibration.h"
#include "stratview/affine/infinity_homography.h"
#include "stratview/base/random.h"
#include "stratview/camera/camera.h"
#include "stratview/projective/two_view.h"
#include "testing/matchers.h"

namespace stratview {
namespace {

using testing::kIdentityTol;

Eigen::Matrix3d ZeroSkewIntrinsics(Random& rng) {
  Eigen::Matrix3d A = rng.Intrinsics();
  A(0, 1) = 0.0;
  return A;
}

TEST(UpdateCalibration, PropagatesTheKruppaMatrixByEquationSixtyThree) {
  Random rng(101);
  for (int trial = 0; trial < 30; ++trial) {
    // A zooming camera whose intrinsics keep det A (so det H∞ = 1 is the exact normalisation):
    // A2 = A1 · diag(s, 1/s, 1) has the same determinant.
    const Eigen::Matrix3d A1 = rng.Intrinsics();
    Eigen::Matrix3d A2 = A1;
    const double s = rng.Uniform(0.8, 1.25);
    A2.col(0) *= s;
    A2.col(1) /= s;
    const Eigen::Matrix3d R = rng.Rotation();
    const Eigen::Matrix3d H = A2 * R * A1.inverse();
    EXPECT_MATRIX_NEAR(UpdateCalibration(A1, -4.0 * H), A2, 1e-9);
  }
}

TEST(CalibrateFromInfinityHomographies, RecoversConstantIntrinsicsFromTwoMotions) {
  Random rng(102);
  for (int trial = 0; trial < 25; ++trial) {
    const Eigen::Matrix3d A = rng.Intrinsics();  // with skew: the general case
    std::vector<Matrix3x4d> P;
    for (int i = 0; i < 3; ++i) P.push_back(rng.CameraWithIntrinsics(A));
    const CalibrationResult r = CalibrateFromInfinityHomographies(
        {InfinityHomography(P[0], P[1]), 3.0 * InfinityHomography(P[0], P[2])});
    ASSERT_EQ(r.status, "ok");
    EXPECT_EQ(r.outcome, CalibrationOutcome::kOk);
    ASSERT_EQ(r.best, 0);
    EXPECT_MATRIX_NEAR(r.candidates[0].A, A, 1e-8);
    EXPECT_LE(r.candidates[0].residual, 1e-9);
  }
}

TEST(CalibrateFromInfinityHomographies, OneMotionGivesAFamilyResolvedByZeroSkew) {
  Random rng(103);
  int found = 0;
  for (int trial = 0; trial < 25; ++trial) {
    const Eigen::Matrix3d A = ZeroSkewIntrinsics(rng);
    const Matrix3x4d P1 = rng.CameraWithIntrinsics(A), P2 = rng.CameraWithIntrinsics(A);
    const Eigen::Matrix3d H = InfinityHomography(P1, P2);
    const CalibrationResult fam = CalibrateFromInfinityHomographies({H});
    EXPECT_EQ(fam.family.size(), 2u);
    EXPECT_TRUE(fam.candidates.empty());
    EXPECT_NE(fam.status.find("one-parameter family"), std::string::npos);
    EXPECT_EQ(fam.outcome, CalibrationOutcome::kOneParameterFamily);
    // K = AAᵀ lies in the family.
    const Eigen::Matrix3d K = KruppaFromIntrinsics(A);
    Eigen::Matrix<double, 9, 2> B;
    B.col(0) = Eigen::Map<const Eigen::Matrix<double, 9, 1>>(fam.family[0].data());
    B.col(1) = Eigen::Map<const Eigen::Matrix<double, 9, 1>>(fam.family[1].data());
    const Eigen::Map<const Eigen::Matrix<double, 9, 1>> k(K.data());
    const Eigen::Vector2d c = B.colPivHouseholderQr().solve(k);
    EXPECT_LE((B * c - k).norm() / k.norm(), 1e-9);
    CalibrationOptions o;
    o.zero_skew = true;
    const CalibrationResult r = CalibrateFromInfinityHomographies({H}, o);
    // Every real root is returned; the true A is among the non-degenerate ones.
    bool hit = false;
    for (const auto& cand : r.candidates)
      if (!cand.degenerate && RelativeError(cand.A, A) < 1e-7) hit = true;
    found += hit;
    for (const auto& cand : r.candidates)
      if (cand.degenerate) EXPECT_FALSE(cand.reason.empty());
  }
  EXPECT_EQ(found, 25);
}

TEST(CalibrateFromInfinityHomographies, KnownPrincipalPointResolvesTheFamilyLinearly) {
  Random rng(104);
  for (int trial = 0; trial < 25; ++trial) {
    const Eigen::Matrix3d A = ZeroSkewIntrinsics(rng);
    const Matrix3x4d P1 = rng.CameraWithIntrinsics(A), P2 = rng.CameraWithIntrinsics(A);
    CalibrationOptions o;
    o.principal_point = Eigen::Vector2d(A(0, 2), A(1, 2));
    const CalibrationResult r = CalibrateFromInfinityHomographies({InfinityHomography(P1, P2)}, o);
    ASSERT_GE(r.best, 0) << r.status;
    EXPECT_MATRIX_NEAR(r.candidates[r.best].A, A, 1e-7);
  }
}

TEST(CalibrateFromInfinityHomographies, ReportsPureTranslationAndBadInput) {
  const CalibrationResult r = CalibrateFromInfinityHomographies({Eigen::Matrix3d::Identity()});
  EXPECT_NE(r.status.find("pure translation"), std::string::npos);
  EXPECT_EQ(r.outcome, CalibrationOutcome::kPureTranslation);
  EXPECT_EQ(r.best, -1);
  EXPECT_THROW(CalibrateFromInfinityHomographies({}), std::invalid_argument);
  EXPECT_THROW(CalibrateFromInfinityHomographies({Eigen::Matrix3d::Zero()}), std::invalid_argument);
}

TEST(InfinityHomographyModuli, AreOneForEqualIntrinsicsOnly) {
  Random rng(105);
  for (int trial = 0; trial < 25; ++trial) {
    const Eigen::Matrix3d A = rng.Intrinsics();
    const Matrix3x4d P1 = rng.CameraWithIntrinsics(A), P2 = rng.CameraWithIntrinsics(A);
    const Eigen::Vector3d m = InfinityHomographyModuli(-2.5 * InfinityHomography(P1, P2));
    EXPECT_LE((m.array() - 1.0).abs().maxCoeff(), 1e-9);
    EXPECT_TRUE(ModuliSuggestEqualIntrinsics(InfinityHomography(P1, P2)));
    Eigen::Matrix3d A2 = A;
    A2(0, 0) *= 1.5;  // zoom in x
    const Matrix3x4d P3 = rng.CameraWithIntrinsics(A2);
    EXPECT_FALSE(ModuliSuggestEqualIntrinsics(InfinityHomography(P1, P3), 1e-3));
  }
  EXPECT_THROW(InfinityHomographyModuli(Eigen::Matrix3d::Zero()), std::invalid_argument);
  // The spread: 1 for equal intrinsics (any scale), the eigenvalue ratio otherwise, ∞ if singular.
  const Eigen::Matrix3d A = rng.Intrinsics();
  const Eigen::Matrix3d H =
      InfinityHomography(rng.CameraWithIntrinsics(A), rng.CameraWithIntrinsics(A));
  EXPECT_NEAR(InfinityHomographyModuliSpread(-3.0 * H), 1.0, 1e-9);
  EXPECT_NEAR(InfinityHomographyModuliSpread(Eigen::Vector3d(1.0, -2.0, 4.0).asDiagonal()), 4.0,
              1e-12);
  EXPECT_EQ(InfinityHomographyModuliSpread(Eigen::Matrix3d::Zero()),
            std::numeric_limits<double>::infinity());
  EXPECT_THROW(InfinityHomographyModuliSpread(Eigen::Matrix3d::Constant(std::nan(""))),
               std::invalid_argument);
}

TEST(AffineCalibration, VanishingPointsGiveTheInfinityHomography) {
  Random rng(106);
  for (int trial = 0; trial < 25; ++trial) {
    const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera();
    Vector3dList v1, v2;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector4d d(rng.Normal(), rng.Normal(), rng.Normal(), 0.0);
      v1.push_back(P1 * d);
      v2.push_back(P2 * d);
    }
    const Eigen::Matrix3d F = FundamentalFromProjections(P1, P2);
    EXPECT_UP_TO_SCALE(InfinityHomographyFromVanishingPoints(F, v1, v2), InfinityHomography(P1, P2),
                       1e-8);
    // Far points approximate it, better the farther they are.
    double prev = 1e300;
    for (double depth : {10.0, 100.0, 1000.0}) {
      Vector3dList f1, f2;
      for (int k = 0; k < 4; ++k) {
        Eigen::Vector4d X = rng.PointNearOrigin();
        X.head<3>() +=
            depth * Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
        f1.push_back(P1 * X);
        f2.push_back(P2 * X);
      }
      const double err = RelativeErrorUpToScale(InfinityHomographyFromFarPoints(F, f1, f2),
                                                InfinityHomography(P1, P2));
      EXPECT_LT(err, prev * 1.5);
      prev = err;
    }
    EXPECT_LT(prev, 0.05);
  }
  // Pure translation with unchanged intrinsics: H∞ = I is compatible with F.
  const Eigen::Matrix3d A = rng.Intrinsics();
  const Eigen::Matrix3d R = rng.Rotation();
  const Matrix3x4d P1 = ComposeCamera(A, R, Eigen::Vector3d(0.1, 0.2, 5.0));
  const Matrix3x4d P2 = ComposeCamera(A, R, Eigen::Vector3d(0.6, -0.1, 5.3));
  EXPECT_LE(PureTranslationResidual(FundamentalFromProjections(P1, P2)), 1e-12);
  EXPECT_GT(PureTranslationResidual(FundamentalFromProjections(rng.Camera(), rng.Camera())), 1e-3);
}

}  // namespace
}  // namespace stratview

namespace stratview {
namespace {

TEST(CalibrateFromInfinityHomographies, ReportsRotationsAboutParallelAxesAsAFamily) {
  // Planar motion / turntable-like: every rotation about the same axis u leaves K + μ(Au)(Au)ᵀ
  // undetermined, however many motions are used.
  Random rng(107);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Matrix3d A = rng.Intrinsics();
    const Eigen::Vector3d u =
        Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
    std::vector<Eigen::Matrix3d> H;
    for (double angle : {0.3, 0.7, -1.1})
      H.push_back(A * Eigen::AngleAxisd(angle, u).toRotationMatrix() * A.inverse());
    const CalibrationResult r = CalibrateFromInfinityHomographies(H);
    EXPECT_EQ(r.family.size(), 2u);
    EXPECT_EQ(r.best, -1);
    EXPECT_NE(r.status.find("parallel rotation axes"), std::string::npos) << r.status;
    // A rotation about another axis makes it unique again.
    H.push_back(A * rng.Rotation() * A.inverse());
    const CalibrationResult r2 = CalibrateFromInfinityHomographies(H);
    ASSERT_EQ(r2.best, 0) << r2.status;
    EXPECT_MATRIX_NEAR(r2.candidates[0].A, A, 1e-8);
  }
}

}  // namespace
}  // namespace stratview
