#include "stratview/projective/bundle_adjustment.h"

#include <gtest/gtest.h>

#include "stratview/base/random.h"
#include "stratview/projective/fundamental_estimation.h"
#include "stratview/projective/two_view.h"
#include "testing/matchers.h"
#include "testing/scenes.h"

namespace stratview {
namespace {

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
