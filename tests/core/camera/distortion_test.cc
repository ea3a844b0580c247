#include "stratview/camera/distortion.h"

#include <gtest/gtest.h>

#include "stratview/base/random.h"
#include "stratview/camera/camera.h"
#include "stratview/metric/bundle_adjustment.h"

namespace stratview {
namespace {

TEST(CameraModel, NamesRoundTripAndUnknownNamesThrow) {
  for (CameraModel m : {CameraModel::kSimplePinhole, CameraModel::kPinhole,
                        CameraModel::kSimpleRadial, CameraModel::kRadial, CameraModel::kOpenCV})
    EXPECT_EQ(CameraModelFromName(CameraModelName(m)), m);
  EXPECT_THROW(CameraModelFromName("FISHEYE"), std::invalid_argument);
  EXPECT_TRUE(HasSquarePixels(CameraModel::kSimpleRadial));
  EXPECT_FALSE(HasSquarePixels(CameraModel::kOpenCV));
  EXPECT_EQ(RadialCoefficients(CameraModel::kRadial), 2);
  EXPECT_TRUE(HasTangential(CameraModel::kOpenCV));
}

TEST(Distort, MatchesTheOpenCVFormulas) {
  const double d[4] = {-0.1, 0.02, 0.001, -0.002};
  const double u = 0.3, v = -0.2, r2 = u * u + v * v, radial = 1 + d[0] * r2 + d[1] * r2 * r2;
  double ud, vd;
  Distort(d, u, v, &ud, &vd);
  EXPECT_NEAR(ud, u * radial + 2 * d[2] * u * v + d[3] * (r2 + 2 * u * u), 1e-15);
  EXPECT_NEAR(vd, v * radial + d[2] * (r2 + 2 * v * v) + 2 * d[3] * u * v, 1e-15);
  const double zero[4] = {0, 0, 0, 0};
  Distort(zero, u, v, &ud, &vd);
  EXPECT_EQ(ud, u);
  EXPECT_EQ(vd, v);
}

// Observations through a radially distorted camera: the metric BA recovers k1 (k1, k2) and
// reaches zero cost from a pinhole start.
TEST(BundleAdjustMetric, RecoversRadialDistortion) {
  Random rng(311);
  for (int radial = 1; radial <= 2; ++radial) {
    Eigen::Matrix3d A = rng.Intrinsics();
    A(0, 1) = 0.0;
    A(1, 1) = A(0, 0);
    const Eigen::Vector4d d(-0.08, radial == 2 ? 0.03 : 0.0, 0.0, 0.0);
    Matrix34dList P;
    for (int i = 0; i < 5; ++i) P.push_back(rng.CameraWithIntrinsics(A));
    Vector3dList X;
    std::vector<Observation> obs;
    for (int p = 0; p < 80; ++p) {
      X.push_back(rng.PointNearOrigin().head<3>());
      for (int i = 0; i < 5; ++i) {
        const CameraDecomposition c = DecomposeCamera(P[i]);
        obs.push_back({i, p, ProjectWithDistortion(c.A, d, c.R * X.back() + c.T)});
      }
    }
    MetricBundleOptions o;
    o.square_pixels = true;
    o.zero_skew = true;
    o.radial_coefficients = radial;
    o.max_iterations = 200;
    const MetricBundleResult r = BundleAdjustMetric(P, X, obs, o);
    EXPECT_GT(r.initial_rms, 0.1);
    EXPECT_LT(r.final_rms, 1e-6) << "radial " << radial;
    EXPECT_NEAR(r.distortion[0](0), d(0), 1e-6);
    EXPECT_NEAR(r.distortion[0](1), d(1), 1e-6);
    EXPECT_EQ(r.distortion[0](2), 0.0);  // not estimated
    EXPECT_NEAR(r.A[0](0, 0), A(0, 0), 1e-6 * A(0, 0));
    // Project() includes the distortion.
    EXPECT_LT((r.Project(obs[3].camera, r.points[obs[3].point]) - obs[3].x).norm(), 1e-5);
  }
}

TEST(BundleAdjustMetric, FocalPriorPullsAnUnconstrainedFocalLength) {
  Random rng(312);
  Eigen::Matrix3d A = rng.Intrinsics();
  A(0, 1) = 0.0;
  Matrix34dList P;
  for (int i = 0; i < 3; ++i) P.push_back(rng.CameraWithIntrinsics(A));
  Vector3dList X;
  std::vector<Observation> obs;
  for (int p = 0; p < 30; ++p) {
    X.push_back(rng.PointNearOrigin().head<3>());
    for (int i = 0; i < 3; ++i)
      obs.push_back({i, p, (P[i] * X.back().homogeneous()).hnormalized()});
  }
  MetricBundleOptions o;
  o.focal_prior = A(0, 0);
  o.focal_prior_sigma = 0.1 * A(0, 0);
  const MetricBundleResult r = BundleAdjustMetric(P, X, obs, o);  // exact data and prior: no cost
  EXPECT_LT(r.cost, 1e-12);
  o.focal_prior_sigma = -1.0;
  EXPECT_THROW(BundleAdjustMetric(P, X, obs, o), std::invalid_argument);
  o.focal_prior_sigma = 1.0;
  o.radial_coefficients = 3;
  EXPECT_THROW(BundleAdjustMetric(P, X, obs, o), std::invalid_argument);
}

}  // namespace
}  // namespace stratview
