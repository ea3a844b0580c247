// Affine calibration approximations (seed 000 §7.2): the average homography.
#include "stratview/affine/affine_calibration.h"

#include <gtest/gtest.h>

#include "stratview/base/homogeneous.h"
#include "stratview/base/random.h"
#include "stratview/camera/camera.h"
#include "testing/matchers.h"

namespace stratview {
namespace {

TEST(InfinityHomographyAverage, ExactForPureRotationApproximateWithTranslation) {
  Random rng(621);
  const Eigen::Matrix3d A = rng.Intrinsics();
  const Eigen::Matrix3d R1 = rng.Rotation(), R2 = rng.Rotation();
  const Eigen::Vector3d C(0.3, -0.2, -6.0);
  auto cam = [&](const Eigen::Matrix3d& R, const Eigen::Vector3d& c) {
    return ComposeCamera(A, R, -R * c);
  };
  Vector3dList x1, x2, y2;
  const Matrix3x4d P1 = cam(R1, C), P2 = cam(R2, C),
                   P3 = cam(R2, C + Eigen::Vector3d(0.2, 0.1, 0.0));
  for (int i = 0; i < 30; ++i) {
    const Eigen::Vector4d X = rng.PointNearOrigin();
    x1.push_back(P1 * X);
    x2.push_back(P2 * X);
    y2.push_back(P3 * X);
  }
  const Eigen::Matrix3d H_true = A * R2 * R1.transpose() * A.inverse();
  EXPECT_UP_TO_SCALE(InfinityHomographyAverage(x1, x2), H_true, 1e-9);
  const double err = RelativeErrorUpToScale(InfinityHomographyAverage(x1, y2), H_true);
  EXPECT_GT(err, 1e-6);  // parallax: an approximation only
  EXPECT_LT(err, 0.2);
  EXPECT_THROW(InfinityHomographyAverage({x1[0], x1[1], x1[2]}, {x2[0], x2[1], x2[2]}),
               std::invalid_argument);
}

}  // namespace
}  // namespace stratview
