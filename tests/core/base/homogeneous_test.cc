#include "stratview/base/homogeneous.h"

#include <gtest/gtest.h>

#include "stratview/base/random.h"
#include "testing/matchers.h"

namespace stratview {
namespace {

TEST(Skew, IsTheCrossProductMatrix) {
  Random rng(1);
  for (int k = 0; k < 20; ++k) {
    const Eigen::Vector3d a(rng.Normal(), rng.Normal(), rng.Normal());
    const Eigen::Vector3d b(rng.Normal(), rng.Normal(), rng.Normal());
    EXPECT_MATRIX_NEAR(Skew(a) * b, a.cross(b), 1e-15);
    EXPECT_MATRIX_NEAR(Unskew(Skew(a)), a, 1e-15);
    // eq. (10): ‖v‖² I = v vᵀ − [v]ₓ²
    EXPECT_MATRIX_NEAR(a.squaredNorm() * Eigen::Matrix3d::Identity(),
                       a * a.transpose() - Skew(a) * Skew(a), 1e-14);
  }
}

TEST(RelativeErrorUpToScale, IgnoresScaleAndSign) {
  const Eigen::Matrix3d A = Eigen::Matrix3d::Random();
  EXPECT_LE(RelativeErrorUpToScale(A, -3.0 * A), 1e-15);
  EXPECT_GT(RelativeErrorUpToScale(A, A + Eigen::Matrix3d::Identity()), 1e-3);
  EXPECT_THROW(RelativeErrorUpToScale(A, Eigen::Matrix3d::Zero()), std::invalid_argument);
}

TEST(TransformCamera, PreservesImages) {
  Random rng(2);
  const Matrix3x4d P = rng.Camera();
  const Eigen::Matrix4d H = rng.SpaceHomography();
  const Eigen::Vector4d X = rng.PointNearOrigin();
  EXPECT_UP_TO_SCALE(TransformCamera(P, H) * TransformPoint(X, H), P * X, 1e-12);
  EXPECT_THROW(TransformCamera(P, Eigen::Matrix4d::Zero()), std::invalid_argument);
}

TEST(Dehomogenize, RejectsPointsAtInfinity) {
  EXPECT_THROW(Dehomogenize(Eigen::Vector3d(1, 2, 0)), std::invalid_argument);
  EXPECT_MATRIX_NEAR(Dehomogenize(Eigen::Vector3d(2, 4, 2)), Eigen::Vector2d(1, 2), 0.0);
}

}  // namespace
}  // namespace stratview
