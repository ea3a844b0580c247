#include "stratview/projective/bundle_adjustment.h"

#include <gtest/gtest.h>

#include <memory>

#include "stratview/base/random.h"
#include "stratview/projective/fundamental_estimation.h"
#include "stratview/projective/projective_cost.h"
#include "stratview/projective/two_view.h"
#include "testing/matchers.h"
#include "testing/scenes.h"

namespace stratview {
namespace {

// The analytic residual against its autodiff form: values and both Jacobian blocks.
TEST(ProjectiveReprojectionAnalytic, MatchesAutomaticDifferentiation) {
  Random rng(407);
  for (int trial = 0; trial < 40; ++trial) {
    const Eigen::Vector2d x(rng.Uniform(0, 640), rng.Uniform(0, 480));
    const Matrix3x4d P = rng.NormalMatrix(3, 4);
    Eigen::Vector4d X = rng.NormalMatrix(4, 1);
    if ((P * X).z() < 0.1) X *= -1.0;
    const double* params[2] = {P.data(), X.data()};
    const ProjectiveReprojectionAnalytic analytic(x);
    const std::unique_ptr<ceres::CostFunction> autodiff(ProjectiveReprojectionCost::Create(x));
    double ra[2], rb[2], ja[2][24], jb[2][24];
    double* Ja[2] = {ja[0], ja[1]};
    double* Jb[2] = {jb[0], jb[1]};
    ASSERT_TRUE(analytic.Evaluate(params, ra, Ja));
    ASSERT_TRUE(autodiff->Evaluate(params, rb, Jb));
    for (int i = 0; i < 2; ++i) EXPECT_NEAR(ra[i], rb[i], 1e-12 * (1 + std::abs(rb[i])));
    const int sizes[2] = {12, 4};
    for (int b = 0; b < 2; ++b) {
      const Eigen::Map<const Eigen::MatrixXd> A(ja[b], 1, 2 * sizes[b]), B(jb[b], 1, 2 * sizes[b]);
      EXPECT_LE((A - B).norm(), 1e-12 * B.norm()) << "trial " << trial << ", block " << b;
    }
  }
  Matrix3x4d P = Matrix3x4d::Zero();
  P.leftCols<3>().setIdentity();
  const Eigen::Vector4d X(1, 1, 0, 1);  // on the principal plane: projects to infinity
  const double* params[2] = {P.data(), X.data()};
  double r[2];
  EXPECT_FALSE(ProjectiveReprojectionAnalytic(Eigen::Vector2d(1, 2)).Evaluate(params, r, nullptr));
}

TEST(BundleAdjustProjective, ConstantCamerasStayFixedAndTheOthersReachTheTruth) {
  Random rng(501);
  Matrix34dList P;
  for (int v = 0; v < 5; ++v) P.push_back(rng.Camera());
  Vector4dList X;
  std::vector<Observation> obs;
  for (int p = 0; p < 60; ++p) {
    X.push_back(rng.PointNearOrigin());
    for (int v = 0; v < 5; ++v) obs.push_back({v, p, (P[v] * X.back()).hnormalized()});
  }
  // Cameras 0 and 1 exact and held (they fix the gauge); 2–4 and the points perturbed.
  Matrix34dList start = P;
  for (int v = 2; v < 5; ++v) start[v] += 1e-4 * P[v].cwiseProduct(Matrix3x4d::Random());
  Vector4dList Xs = X;
  for (auto& x : Xs) x += 1e-4 * Eigen::Vector4d::Random();
  BundleAdjustmentOptions o;
  o.constant_cameras = {1};
  o.dense_schur_max_cameras = 2;  // exercise the sparse Schur path on a small problem
  const BundleAdjustmentResult r = BundleAdjustProjective(start, Xs, obs, o);
  EXPECT_LE(r.final_rms, 1e-5);  // pixels, from 1e-4 relative perturbations
  EXPECT_UP_TO_SCALE(r.cameras[0], P[0], 1e-14);
  EXPECT_UP_TO_SCALE(r.cameras[1], P[1], 1e-14);
  for (int v = 2; v < 5; ++v) EXPECT_UP_TO_SCALE(r.cameras[v], P[v], 1e-6);
  o.constant_cameras = {5};
  EXPECT_THROW(BundleAdjustProjective(start, Xs, obs, o), std::invalid_argument);
  o.constant_cameras.clear();
  o.num_threads = -1;
  EXPECT_THROW(BundleAdjustProjective(start, Xs, obs, o), std::invalid_argument);
}

// Pixel cameras of a 3000 × 2000 image in a skewed projective frame (points squeezed towards a
// plane), 0.5 px noise, only the first camera held: the gauge-fixed, normalised adjustment reaches
// the optimum found from the truth in few iterations and returns the first camera unchanged.
TEST(BundleAdjustProjective, ReachesTheOptimumInFewIterationsOnAnIllConditionedProblem) {
  Random rng(503);
  const Eigen::Matrix4d G =
      rng.SpaceHomography() * Eigen::Vector4d(1.0, 1.0, 1.0, 1e-3).asDiagonal();
  Eigen::Matrix3d shift = Eigen::Matrix3d::Identity();
  shift(0, 2) = 1200.0, shift(1, 2) = 800.0;
  // Euclidean cameras and points, then perturbed copies (1 %), both taken to the frame of G.
  Matrix34dList P, start;
  for (int v = 0; v < 12; ++v) {
    const Matrix3x4d C = shift * rng.Camera();
    P.push_back(C * G);
    start.push_back((v == 0 ? C : Matrix3x4d(C + 1e-2 * C.cwiseProduct(Matrix3x4d::Random()))) * G);
  }
  Vector4dList X, Xs;
  std::vector<Observation> obs;
  for (int p = 0; p < 300; ++p) {
    const Eigen::Vector4d Y = rng.PointNearOrigin();
    X.push_back(G.inverse() * Y);
    Xs.push_back(G.inverse() * (Y + 1e-2 * Eigen::Vector4d::Random()));
    for (int v = 0; v < 12; ++v) {
      if (rng.Uniform(0, 1) < 0.3) continue;
      const Eigen::Vector2d noise(rng.Normal(0, 0.5), rng.Normal(0, 0.5));
      obs.push_back({v, p, (P[v] * X.back()).hnormalized() + noise});
    }
  }
  const BundleAdjustmentResult best = BundleAdjustProjective(P, X, obs);
  const BundleAdjustmentResult r = BundleAdjustProjective(start, Xs, obs);
  EXPECT_GT(r.initial_rms, 5.0 * best.final_rms);
  EXPECT_NEAR(r.final_rms, best.final_rms, 1e-6 * best.final_rms);
  EXPECT_LE(r.iterations, 30) << "from " << r.initial_rms << " px";
  EXPECT_UP_TO_SCALE(r.cameras[0], start[0], 1e-12);
  // The result is in the input frames: its reprojections give its RMS.
  double sum = 0.0;
  for (const auto& o : obs)
    sum += ((r.cameras[o.camera] * r.points[o.point]).hnormalized() - o.x).squaredNorm();
  EXPECT_NEAR(std::sqrt(sum / static_cast<double>(obs.size())), r.final_rms, 1e-12);
}

TEST(TryFundamentalEightPoint, NothingForCoincidentPointsTheMatrixOtherwise) {
  Random rng(502);
  const auto s = testing::MakeTwoViewScene(rng, 12);
  const std::optional<Eigen::Matrix3d> F = TryFundamentalEightPoint(s.x1, s.x2);
  ASSERT_TRUE(F.has_value());
  EXPECT_LE(RelativeErrorUpToScale(*F, FundamentalFromProjections(s.P1, s.P2)), 1e-8);
  const Vector3dList same(12, s.x1[0]);
  EXPECT_FALSE(TryFundamentalEightPoint(same, s.x2).has_value());
  EXPECT_THROW(FundamentalEightPoint(same, s.x2), std::invalid_argument);
  EXPECT_THROW(TryFundamentalEightPoint(Vector3dList(s.x1.begin(), s.x1.begin() + 7),
                                        Vector3dList(s.x2.begin(), s.x2.begin() + 7)),
               std::invalid_argument);
}

}  // namespace
}  // namespace stratview
