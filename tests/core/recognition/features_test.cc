// Points derived from segments and conics (recognition/features.h) transform with the features.
#include "stratview/recognition/features.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "stratview/base/random.h"

namespace stratview {
namespace {

std::vector<Segment> RandomSegments(Random& rng, int n) {
  std::vector<Segment> s;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d c(rng.Uniform(40, 600), rng.Uniform(40, 440));
    const double a = rng.Uniform(0, M_PI), h = rng.Uniform(15, 40);
    const Eigen::Vector2d d(h * std::cos(a), h * std::sin(a));
    s.push_back((Segment() << c - d, c + d).finished());
  }
  return s;
}

TEST(FeaturePoints, SegmentIntersectionsAreProjectivelyCovariant) {
  Random rng(3);
  for (int t = 0; t < 10; ++t) {
    const auto segs = RandomSegments(rng, 30);
    Eigen::Matrix3d T;
    T << rng.Uniform(0.8, 1.2), rng.Uniform(-0.3, 0.3), rng.Uniform(-40, 40), rng.Uniform(-0.3, 0.3), rng.Uniform(0.8, 1.2),
        rng.Uniform(-40, 40), rng.Uniform(-3e-4, 3e-4), rng.Uniform(-3e-4, 3e-4), 1;
    std::vector<Segment> moved;
    for (const auto& s : segs)
      moved.push_back((Segment() << (T * s.head<2>().homogeneous()).hnormalized(), (T * s.tail<2>().homogeneous()).hnormalized()).finished());
    const Vector2dList p = SegmentIntersectionPoints(segs), q = SegmentIntersectionPoints(moved);
    ASSERT_GT(p.size(), 15u);
    int same = 0;
    for (const auto& x : p) {
      const Eigen::Vector2d y = (T * x.homogeneous()).hnormalized();
      double best = 1e9;
      for (const auto& z : q) best = std::min(best, (z - y).norm());
      same += best < 1e-8 * (1 + y.norm());
    }
    // Neighbour choice and the reach test are not projective invariants: nearly all agree.
    EXPECT_GE(same, static_cast<int>(0.9 * static_cast<double>(p.size())));
  }
}

TEST(FeaturePoints, ConicCentresAreAffinelyCovariantAndBadInputIsAnError) {
  Random rng(4);
  Eigen::Matrix3d A = Eigen::Matrix3d::Identity();
  A.topLeftCorner<2, 2>() << 1.2, 0.3, -0.2, 0.9;
  A.topRightCorner<2, 1>() << 15, -7;
  for (int t = 0; t < 10; ++t) {
    const Eigen::Vector2d c(rng.Uniform(-100, 100), rng.Uniform(-100, 100));
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
    const Eigen::Matrix2d Q = (Eigen::Matrix2d() << 1 / 400.0, 1 / 2000.0, 1 / 2000.0, 1 / 100.0).finished();
    C.topLeftCorner<2, 2>() = Q;
    C.topRightCorner<2, 1>() = -Q * c;
    C.bottomLeftCorner<1, 2>() = (-Q * c).transpose();
    C(2, 2) = c.dot(Q * c) - 1;
    const Eigen::Matrix3d Ai = A.inverse();
    const Eigen::Matrix3d C2 = Ai.transpose() * C * Ai;  // C′ = T⁻ᵀ C T⁻¹
    const Vector2dList a = ConicCentres({C}, Stratum::affine), b = ConicCentres({C2}, Stratum::similarity);
    EXPECT_LT((a[0] - c).norm(), 1e-9 * (1 + c.norm()));
    EXPECT_LT((b[0] - (A * c.homogeneous()).hnormalized()).norm(), 1e-9 * (1 + c.norm()));
  }
  Eigen::Matrix3d parabola = Eigen::Matrix3d::Zero();
  parabola(0, 0) = 1;
  parabola(1, 2) = parabola(2, 1) = -0.5;
  EXPECT_THROW(ConicCentres({parabola}, Stratum::affine), std::invalid_argument);
  EXPECT_THROW(ConicCentres({Eigen::Matrix3d::Identity()}, Stratum::projective), std::invalid_argument);
  EXPECT_THROW(SegmentIntersectionPoints({Segment(1, 1, 1, 1)}), std::invalid_argument);
  DerivedPointOptions bad;
  bad.reach = 0;
  EXPECT_THROW(SegmentIntersectionPoints({}, bad), std::invalid_argument);
}

}  // namespace
}  // namespace stratview
