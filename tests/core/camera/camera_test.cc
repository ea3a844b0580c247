#include "stratview/camera/camera.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <limits>

#include "stratview/base/homogeneous.h"
#include "stratview/base/random.h"
#include "testing/matchers.h"

namespace stratview {
namespace {

using testing::kIdentityTol;

TEST(DecomposeCamera, ReproducesTheCameraExactly) {
  Random rng(1);
  for (int trial = 0; trial < 50; ++trial) {
    const Matrix3x4d P = rng.Camera();
    const CameraDecomposition d = DecomposeCamera(P);
    EXPECT_MATRIX_NEAR(ComposeCamera(d.A, d.R, d.T, d.scale), P, kIdentityTol);
    EXPECT_LE((d.R.transpose() * d.R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(d.R.determinant(), 1.0, 1e-12);
    EXPECT_GT(d.A(0, 0), 0.0);
    EXPECT_GT(d.A(1, 1), 0.0);
    EXPECT_EQ(d.A(2, 2), 1.0);
    EXPECT_EQ(d.A(1, 0), 0.0);
    EXPECT_EQ(d.A(2, 0), 0.0);
    EXPECT_EQ(d.A(2, 1), 0.0);
    // Sign of λ_w is that of det P (so R_w is a rotation).
    EXPECT_EQ(d.scale > 0.0, P.leftCols<3>().determinant() > 0.0);
  }
}

TEST(DecomposeCamera, RecoversTheGeneratingIntrinsicsAndPose) {
  Random rng(2);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Matrix3d A = rng.Intrinsics();
    const Eigen::Matrix3d R = rng.Rotation();
    const Eigen::Vector3d T(rng.Normal(), rng.Normal(), rng.Normal() + 5.0);
    const double scale = rng.Uniform(-3.0, 3.0) + 0.01;
    const CameraDecomposition d = DecomposeCamera(ComposeCamera(A, R, T, scale));
    EXPECT_MATRIX_NEAR(d.A, A, kIdentityTol);
    EXPECT_MATRIX_NEAR(d.R, R, kIdentityTol);
    EXPECT_MATRIX_NEAR(d.T, T, kIdentityTol);
    EXPECT_NEAR(d.scale, scale, kIdentityTol * std::abs(scale));
  }
}

TEST(OpticalCenter, IsTheKernelGivenByEquationFour) {
  Random rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    const Matrix3x4d P = rng.Camera();
    const Eigen::Vector4d C = OpticalCenter(P);
    EXPECT_EQ(C(3), 1.0);
    EXPECT_VANISHES(P * C, P.norm() * C.norm(), 1e-12);
    EXPECT_UP_TO_SCALE(OpticalCenterHomogeneous(P), C, 1e-12);
    EXPECT_MATRIX_NEAR(DecomposeCamera(P).center, C.head<3>(), kIdentityTol);
  }
}

TEST(IsFiniteCamera, IsFalseExactlyWhenTheCentreIsAtInfinity) {
  Random rng(4);
  Matrix3x4d P = rng.Camera();
  EXPECT_TRUE(IsFiniteCamera(P));
  // Make det P = 0 with rank 3: replace the third column of P by a combination of the first two.
  P.col(2) = 0.3 * P.col(0) - 1.7 * P.col(1);
  EXPECT_FALSE(IsFiniteCamera(P));
  const Eigen::Vector4d C = OpticalCenterHomogeneous(P);
  EXPECT_NEAR(C(3), 0.0, 1e-12);
  EXPECT_THROW(OpticalCenter(P), std::invalid_argument);
  EXPECT_THROW(DecomposeCamera(P), std::invalid_argument);
  EXPECT_EQ(ClassifyCamera(P), CameraClass::kGeneralProjective);
  // FiniteCameraDefect names what CheckFiniteCamera throws for, without throwing.
  EXPECT_TRUE(FiniteCameraDefect(rng.Camera()).empty());
  EXPECT_NE(FiniteCameraDefect(P, "view 3").find("view 3 has its optical centre at infinity"),
            std::string::npos);
  EXPECT_NE(FiniteCameraDefect(Matrix3x4d::Zero()).find("zero matrix"), std::string::npos);
  Matrix3x4d rank2 = rng.Camera();
  rank2.row(2) = rank2.row(0) + rank2.row(1);
  EXPECT_NE(FiniteCameraDefect(rank2).find("rank < 3"), std::string::npos);
  Matrix3x4d nan = rng.Camera();
  nan(1, 1) = std::nan("");
  EXPECT_NE(FiniteCameraDefect(nan).find("NaN"), std::string::npos);
}

TEST(KruppaMatrix, RoundTripsThroughIntrinsics) {
  Random rng(5);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Matrix3d A = rng.Intrinsics();
    const Eigen::Matrix3d K = KruppaFromIntrinsics(A);
    EXPECT_MATRIX_NEAR(K, A * A.transpose(), 1e-15);
    EXPECT_MATRIX_NEAR(IntrinsicsFromKruppa(K), A, kIdentityTol);
    // K is only defined up to a positive scale.
    EXPECT_MATRIX_NEAR(IntrinsicsFromKruppa(37.5 * K), A, kIdentityTol);
  }
}

TEST(ImageOfAbsoluteConic, ContainsTheImagesOfIsotropicDirections) {
  // For a direction d at infinity, x = P d satisfies xᵀ B x = λ²‖d‖²; so the image of the
  // absolute conic (dᵀd = 0) is the conic B. Tested with real d via the quadratic form.
  Random rng(6);
  for (int trial = 0; trial < 30; ++trial) {
    const Matrix3x4d P = rng.Camera();
    const CameraDecomposition dec = DecomposeCamera(P);
    const Eigen::Matrix3d B = ImageOfAbsoluteConic(dec.A);
    EXPECT_MATRIX_NEAR(B, KruppaFromIntrinsics(dec.A).inverse(), kIdentityTol);
    for (int k = 0; k < 5; ++k) {
      const Eigen::Vector3d d(rng.Normal(), rng.Normal(), rng.Normal());
      const Eigen::Vector3d x = P.leftCols<3>() * d;
      EXPECT_NEAR(x.dot(B * x), dec.scale * dec.scale * d.squaredNorm(),
                  kIdentityTol * dec.scale * dec.scale * d.squaredNorm());
    }
  }
}

TEST(ClassifyCamera, FollowsTheHierarchyOfSeed001) {
  Random rng(7);
  const Eigen::Matrix3d R = rng.Rotation();
  const Eigen::Vector3d T(0.1, -0.2, 5.0);
  Eigen::Matrix3d A;
  A << 800, 2.0, 320, 0, 900, 240, 0, 0, 1;
  EXPECT_EQ(ClassifyCamera(ComposeCamera(A, R, T, 2.0)), CameraClass::kFinite);
  A(0, 1) = 0.0;
  EXPECT_EQ(ClassifyCamera(ComposeCamera(A, R, T, 2.0)), CameraClass::kZeroSkew);
  A(1, 1) = 800.0;
  EXPECT_EQ(ClassifyCamera(ComposeCamera(A, R, T, -2.0)), CameraClass::kPinhole);
  EXPECT_EQ(ClassifyCamera(ComposeCamera(Eigen::Matrix3d::Identity(), R, T, 0.5)),
            CameraClass::kCalibrated);
  EXPECT_EQ(CameraClassName(CameraClass::kZeroSkew), "zero_skew");
  CameraClassOptions bad;
  bad.skew_tol = -1.0;
  EXPECT_THROW(ClassifyCamera(ComposeCamera(A, R, T), bad), std::invalid_argument);
}

TEST(CameraInput, RejectsNanRankDeficientAndBadKruppa) {
  Random rng(8);
  Matrix3x4d P = rng.Camera();
  P(1, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(DecomposeCamera(P), std::invalid_argument);
  P = rng.Camera();
  P(0, 0) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(OpticalCenter(P), std::invalid_argument);
  P = rng.Camera();
  P.row(2) = 2.0 * P.row(0);  // rank 2
  EXPECT_THROW(OpticalCenterHomogeneous(P), std::invalid_argument);
  EXPECT_THROW(ClassifyCamera(P), std::invalid_argument);
  EXPECT_THROW(DecomposeCamera(Matrix3x4d::Zero()), std::invalid_argument);

  Eigen::Matrix3d K = Eigen::Vector3d(1.0, -2.0, 3.0).asDiagonal();  // indefinite
  EXPECT_THROW(IntrinsicsFromKruppa(K), std::invalid_argument);
  EXPECT_THROW(IntrinsicsFromKruppa(-Eigen::Matrix3d::Identity()), std::invalid_argument);
  K = Eigen::Matrix3d::Identity();
  K(0, 1) = 0.5;  // not symmetric
  EXPECT_THROW(IntrinsicsFromKruppa(K), std::invalid_argument);
  Eigen::Matrix3d A = rng.Intrinsics();
  A(2, 0) = 0.1;  // not upper triangular
  EXPECT_THROW(KruppaFromIntrinsics(A), std::invalid_argument);
  EXPECT_THROW(ImageOfAbsoluteConic(-Eigen::Matrix3d::Identity()), std::invalid_argument);
}

}  // namespace
}  // namespace stratview
