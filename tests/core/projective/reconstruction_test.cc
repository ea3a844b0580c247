#include "stratview/projective/reconstruction.h"

#include <gtest/gtest.h>

#include <limits>

#include "stratview/base/decompositions.h"
#include "stratview/base/random.h"
#include "stratview/camera/camera.h"
#include "stratview/projective/two_view.h"
#include "testing/matchers.h"
#include "testing/scenes.h"

namespace stratview {
namespace {

using testing::kIdentityTol;
using testing::kTrials;

TEST(TriangulatePoint, RecoversExactPointsFromTwoAndMoreViews) {
  Random rng(41);
  for (int trial = 0; trial < kTrials; ++trial) {
    const auto s = testing::MakeTwoViewScene(rng, 10);
    const Matrix3x4d P3 = rng.Camera();
    for (size_t i = 0; i < s.X.size(); ++i) {
      EXPECT_UP_TO_SCALE(TriangulatePoint({s.P1, s.P2}, {s.x1[i], s.x2[i]}), s.X[i], 1e-9);
      EXPECT_UP_TO_SCALE(TriangulatePoint({s.P1, s.P2, P3}, {s.x1[i], s.x2[i], P3 * s.X[i]}),
                         s.X[i], 1e-9);
    }
  }
}

TEST(TriangulateCanonicalPair, AgreesWithDltOnARealizationOfF) {
  // seed 001 §4.3 construction X = [x1; α].
  Random rng(42);
  for (int trial = 0; trial < kTrials; ++trial) {
    const auto s = testing::MakeTwoViewScene(rng, 10);
    const CameraPair p = CamerasFromFundamental(FundamentalFromProjections(s.P1, s.P2));
    for (size_t i = 0; i < s.X.size(); ++i) {
      const Eigen::Vector4d X = TriangulateCanonicalPair(p.P2, s.x1[i], s.x2[i]);
      EXPECT_UP_TO_SCALE(p.P1 * X, s.x1[i], kIdentityTol);
      EXPECT_UP_TO_SCALE(p.P2 * X, s.x2[i], 1e-8);
      EXPECT_UP_TO_SCALE(X, TriangulatePoint({p.P1, p.P2}, {s.x1[i], s.x2[i]}), 1e-8);
    }
  }
}

TEST(TriangulatePointRefined, ReducesTheReprojectionErrorOfNoisyData) {
  Random rng(43);
  int improved = 0, total = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const auto s = testing::MakeTwoViewScene(rng, 5);
    const Matrix3x4d P3 = rng.Camera();
    for (size_t i = 0; i < s.X.size(); ++i) {
      Vector3dList xs = {s.x1[i], s.x2[i], P3 * s.X[i]};
      for (auto& x : xs) {
        x = x / x.z();
        x.head<2>() += Eigen::Vector2d(rng.Normal(0, 1.0), rng.Normal(0, 1.0));
      }
      const Matrix34dList Ps = {s.P1, s.P2, P3};
      const double e_lin = ReprojectionError(Ps, xs, TriangulatePoint(Ps, xs));
      const double e_opt = ReprojectionError(Ps, xs, TriangulatePointRefined(Ps, xs));
      EXPECT_LE(e_opt, e_lin + 1e-9);
      improved += e_opt < e_lin - 1e-6;
      ++total;
    }
  }
  EXPECT_GT(improved, total / 2);
}

TEST(TriangulatePoint, RejectsDegenerateAndBadInput) {
  Random rng(44);
  const auto s = testing::MakeTwoViewScene(rng, 1);
  EXPECT_THROW(TriangulatePoint({s.P1}, {s.x1[0]}), std::invalid_argument);
  EXPECT_THROW(TriangulatePoint({s.P1, s.P2}, {s.x1[0]}), std::invalid_argument);
  // The same camera twice: the ray does not determine a point.
  EXPECT_THROW(TriangulatePoint({s.P1, s.P1}, {s.x1[0], s.x1[0]}), std::invalid_argument);
  Eigen::Vector3d bad = s.x2[0];
  bad(1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(TriangulatePoint({s.P1, s.P2}, {s.x1[0], bad}), std::invalid_argument);
  EXPECT_THROW(TriangulatePoint({s.P1, s.P2}, {s.x1[0], Eigen::Vector3d::Zero()}),
               std::invalid_argument);
}

TEST(TryTriangulatePoint, ReturnsNothingForADegenerateGeometryAndThePointOtherwise) {
  Random rng(45);
  const auto s = testing::MakeTwoViewScene(rng, 3);
  EXPECT_FALSE(TryTriangulatePoint({s.P1, s.P1}, {s.x1[0], s.x1[0]}).has_value());
  const std::optional<Eigen::Vector4d> X = TryTriangulatePoint({s.P1, s.P2}, {s.x1[1], s.x2[1]});
  ASSERT_TRUE(X.has_value());
  EXPECT_LE((*X - TriangulatePoint({s.P1, s.P2}, {s.x1[1], s.x2[1]})).norm(), 1e-12);
}

TEST(TriangulateSegment, EndPointsLieOnTheLineAndProjectOntoTheFirstSegment) {
  Random rng(77);
  int solved = 0;
  for (int t = 0; t < 50; ++t) {
    const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera();
    const Eigen::Vector3d A = rng.PointNearOrigin().hnormalized(),
                          B = rng.PointNearOrigin().hnormalized();
    // Image segments of the line AB with different extents in the two views.
    auto img = [](const Matrix3x4d& P, const Eigen::Vector3d& X) {
      return Eigen::Vector2d((P * X.homogeneous()).hnormalized());
    };
    const Eigen::Vector3d A1 = A + 0.2 * (B - A), B1 = A + 0.9 * (B - A), A2 = A - 0.1 * (B - A),
                          B2 = A + 0.6 * (B - A);
    const Eigen::Vector4d s1 = (Eigen::Vector4d() << img(P1, A1), img(P1, B1)).finished();
    const Eigen::Vector4d s2 = (Eigen::Vector4d() << img(P2, A2), img(P2, B2)).finished();
    std::pair<Eigen::Vector3d, Eigen::Vector3d> X;
    try {
      X = TriangulateSegment(P1, s1, P2, s2);
    } catch (const std::invalid_argument&) {
      continue;  // a near-epipolar draw
    }
    EXPECT_LT((X.first - A1).norm(), 1e-7 * (1 + A1.norm()));
    EXPECT_LT((X.second - B1).norm(), 1e-7 * (1 + B1.norm()));
    ++solved;
  }
  EXPECT_GE(solved, 45);
  // A segment on an epipolar line: its two planes coincide.
  const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera();
  Eigen::JacobiSVD<Matrix3x4d> svd(P1, Eigen::ComputeFullV);
  const Eigen::Vector4d C1 = svd.matrixV().col(3);
  const Eigen::Vector3d X = rng.PointNearOrigin().hnormalized();
  const Eigen::Vector4d Y = X.homogeneous() + 0.5 * C1 / C1(3);  // on the ray through C1 and X
  auto img = [](const Matrix3x4d& P, const Eigen::Vector4d& Z) {
    return Eigen::Vector2d((P * Z).hnormalized());
  };
  const Eigen::Vector4d e1 = (Eigen::Vector4d() << img(P1, X.homogeneous()),
                              img(P1, X.homogeneous()) + Eigen::Vector2d(30, 20))
                                 .finished();
  const Eigen::Vector4d e2 = (Eigen::Vector4d() << img(P2, X.homogeneous()), img(P2, Y)).finished();
  EXPECT_THROW(TriangulateSegment(P1, e1, P2, e2), std::invalid_argument);
  EXPECT_THROW(TriangulateSegment(P1, Eigen::Vector4d(1, 1, 1, 1), P2, e2), std::invalid_argument);
}

}  // namespace
}  // namespace stratview
