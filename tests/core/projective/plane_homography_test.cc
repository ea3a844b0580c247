#include "stratview/projective/plane_homography.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <limits>
#include <optional>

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

Eigen::Vector4d RandomPlane(Random& rng) {
  const Eigen::Vector3d n = Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
  return Eigen::Vector4d(n.x(), n.y(), n.z(), rng.Uniform(-0.5, 0.5));
}

// A point on the plane π near the origin.
Eigen::Vector4d PointOnPlane(Random& rng, const Eigen::Vector4d& pi) {
  Eigen::Vector3d X(rng.Normal(), rng.Normal(), rng.Normal());
  const Eigen::Vector3d n = pi.head<3>();
  X -= n * (n.dot(X) + pi(3)) / n.squaredNorm();
  return Eigen::Vector4d(X.x(), X.y(), X.z(), 1.0);
}

TEST(PlaneHomography, IsCompatibleWithFAndMapsPlanePoints) {
  Random rng(31);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera();
    const Eigen::Vector4d pi = RandomPlane(rng);
    const Eigen::Matrix3d H = PlaneHomographyFromProjections(P1, P2, pi);
    const Eigen::Matrix3d F = FundamentalFromProjections(P1, P2);
    EXPECT_LE(CompatibilityResidual(H, F), 1e-12);  // eq. (19)
    EXPECT_TRUE(IsCompatibleHomography(H, F));
    EXPECT_MATRIX_NEAR(Skew(SecondEpipole(P1, P2)) * H, F, kIdentityTol);  // eq. (20), scale kept
    for (int k = 0; k < 5; ++k) {
      const Eigen::Vector4d X = PointOnPlane(rng, pi);
      EXPECT_UP_TO_SCALE(H * (P1 * X), P2 * X, kIdentityTol);
    }
    // H e1 ∼ e2 (eq. 22), and with the scale-consistent epipoles H e1 = −e2 (eq. 30 for H∞).
    EXPECT_UP_TO_SCALE(H * FirstEpipole(P1, P2), SecondEpipole(P1, P2), kIdentityTol);
  }
}

TEST(PlaneHomography, CompatibilityConditionsNineteenAndTwentyAreEquivalent) {
  Random rng(32);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Eigen::Matrix3d F = FundamentalFromProjections(rng.Camera(), rng.Camera());
    const Eigen::Vector3d e2 = Epipoles(F).e2;
    // Random compatible matrix: S + e2 rᵀ, scaled.
    const Eigen::Vector3d r(rng.Normal(), rng.Normal(), rng.Normal());
    const Eigen::Matrix3d H = 3.7 * HomographyFromPlaneVector(F, r);
    EXPECT_TRUE(IsCompatibleHomography(H, F));
    EXPECT_UP_TO_SCALE(Skew(e2) * H, F, kIdentityTol);
    // A random matrix is neither.
    const Eigen::Matrix3d R = rng.NormalMatrix(3, 3);
    EXPECT_FALSE(IsCompatibleHomography(R, F));
    EXPECT_GT(RelativeErrorUpToScale(Skew(e2) * R, F), 1e-3);
  }
}

TEST(PlaneVector, RoundTripsThroughEquationTwentyFive) {
  Random rng(33);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Eigen::Matrix3d F = FundamentalFromProjections(rng.Camera(), rng.Camera());
    // r of the size of S, so that H = S + e2 rᵀ is a generic mix of the two terms (a tiny r
    // would only measure the cancellation in Hᵀe2 = Sᵀe2 + r).
    const Eigen::Vector3d r =
        EpipolarProjection(F).norm() * Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal());
    const Eigen::Matrix3d H = HomographyFromPlaneVector(F, r);
    EXPECT_MATRIX_NEAR(PlaneVector(H, F), r, kIdentityTol);
    EXPECT_MATRIX_NEAR(PlaneVector(-0.25 * H, F), r, kIdentityTol);  // any scale of H
  }
}

TEST(HomographyFromFundamentalAndPoints, RecoversThePlaneOfThreePoints) {
  Random rng(34);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera();
    const Eigen::Vector4d pi = RandomPlane(rng);
    Vector3dList x1, x2;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector4d X = PointOnPlane(rng, pi);
      x1.push_back(P1 * X);
      x2.push_back(P2 * X);
    }
    const Eigen::Matrix3d F = FundamentalFromProjections(P1, P2);
    const Eigen::Matrix3d H = HomographyFromFundamentalAndPoints(F, x1, x2);
    EXPECT_UP_TO_SCALE(H, PlaneHomographyFromProjections(P1, P2, pi), 1e-8);
  }
}

TEST(HomographyFromFundamentalAndPoints, RejectsTooFewAndCollinearPoints) {
  Random rng(35);
  const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera();
  const Eigen::Matrix3d F = FundamentalFromProjections(P1, P2);
  const Eigen::Vector4d A = rng.PointNearOrigin(), B = rng.PointNearOrigin();
  Vector3dList x1, x2;
  for (double s : {0.0, 0.4, 1.0}) {  // three collinear space points
    const Eigen::Vector4d X = (1 - s) * A + s * B;
    x1.push_back(P1 * X);
    x2.push_back(P2 * X);
  }
  EXPECT_THROW(HomographyFromFundamentalAndPoints(F, x1, x2), std::invalid_argument);
  x1.pop_back();
  x2.pop_back();
  EXPECT_THROW(HomographyFromFundamentalAndPoints(F, x1, x2), std::invalid_argument);
  EXPECT_THROW(PlaneVector(rng.NormalMatrix(3, 3), F), std::invalid_argument);  // not compatible
}

// H up to scale and sign: the relative distance of the unit-norm representatives.
double HomographyDistance(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  const Eigen::Matrix3d a = A / A.norm(), b = B / B.norm();
  return std::min((a - b).norm(), (a + b).norm());
}

TEST(EstimateHomography, RecoversExactHomographiesFromFourAndMorePoints) {
  Random rng(131);
  for (int trial = 0; trial < kTrials; ++trial) {
    Eigen::Matrix3d H = Eigen::Matrix3d::Identity() + 0.3 * rng.NormalMatrix(3, 3);
    H.row(2).head<2>() *= 1e-3;  // a plausible image-to-image perspective part
    H.col(2).head<2>() *= 300.0;
    for (const int n : {4, 5, 12}) {
      Vector3dList x1, x2;
      for (int k = 0; k < n; ++k) {
        const Eigen::Vector3d p(rng.Uniform(0, 640), rng.Uniform(0, 480), 1.0);
        x1.push_back(p);
        x2.push_back(H * p);
      }
      const Eigen::Matrix3d E = EstimateHomography(x1, x2);
      EXPECT_LT(HomographyDistance(E, H), 1e-9) << "trial " << trial << ", " << n << " points";
      EXPECT_LT(HomographyTransferRms(E, x1, x2), 1e-7);
    }
  }
}

TEST(EstimateHomography, RejectsDegenerateAndTooFewPoints) {
  Random rng(132);
  const Eigen::Matrix3d H = Eigen::Matrix3d::Identity() + 0.2 * rng.NormalMatrix(3, 3);
  Vector3dList x1, x2;
  for (int k = 0; k < 4; ++k) {  // four collinear points
    const Eigen::Vector3d p(10.0 + 30.0 * k, 20.0 + 10.0 * k, 1.0);
    x1.push_back(p);
    x2.push_back(H * p);
  }
  EXPECT_THROW(EstimateHomography(x1, x2), std::invalid_argument);
  x1[3] = Eigen::Vector3d(300, 40, 1);  // three of four collinear: not unique either
  x2[3] = H * x1[3];
  EXPECT_THROW(EstimateHomography(x1, x2), std::invalid_argument);
  x1.pop_back();
  x2.pop_back();
  EXPECT_THROW(EstimateHomography(x1, x2), std::invalid_argument);  // three points
  x1.push_back(Eigen::Vector3d(1, 2, 0));                           // a point at infinity
  x2.push_back(Eigen::Vector3d(1, 2, 1));
  EXPECT_THROW(EstimateHomography(x1, x2), std::invalid_argument);
}

// The optional form: the same H on good data, std::nullopt (not an exception) for degenerate
// samples, and still an exception for bad input.
TEST(TryEstimateHomography, NulloptForDegenerateSamplesThrowsForBadInput) {
  Random rng(133);
  const Eigen::Matrix3d H = Eigen::Matrix3d::Identity() + 0.2 * rng.NormalMatrix(3, 3);
  Vector3dList x1, x2;
  for (int k = 0; k < 6; ++k) {
    x1.emplace_back(rng.Uniform(0, 640), rng.Uniform(0, 480), 1.0);
    x2.push_back(H * x1.back());
  }
  const std::optional<Eigen::Matrix3d> T = TryEstimateHomography(x1, x2);
  ASSERT_TRUE(T.has_value());
  EXPECT_EQ(*T, EstimateHomography(x1, x2));
  for (int n : {4, 6}) {  // collinear: the minimal QR path and the SVD path
    Vector3dList c1, c2;
    for (int k = 0; k < n; ++k) {
      c1.emplace_back(10.0 + 30.0 * k, 20.0 + 10.0 * k, 1.0);
      c2.push_back(H * c1.back());
    }
    EXPECT_FALSE(TryEstimateHomography(c1, c2).has_value()) << n << " points";
  }
  const Vector3dList same(4, Eigen::Vector3d(5, 5, 1));  // all points coincide
  EXPECT_FALSE(
      TryEstimateHomography(same, x2.size() > 4 ? Vector3dList(x2.begin(), x2.begin() + 4) : x2)
          .has_value());
  EXPECT_THROW(TryEstimateHomography(Vector3dList(x1.begin(), x1.begin() + 3),
                                     Vector3dList(x2.begin(), x2.begin() + 3)),
               std::invalid_argument);  // too few
  Vector3dList inf = x1;
  inf[0](2) = 0.0;
  EXPECT_THROW(TryEstimateHomography(inf, x2), std::invalid_argument);  // a point at infinity
  Vector3dList nan = x1;
  nan[1](0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(TryEstimateHomography(nan, x2), std::invalid_argument);
}

}  // namespace
}  // namespace stratview
