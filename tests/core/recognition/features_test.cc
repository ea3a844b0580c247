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
    T << rng.Uniform(0.8, 1.2), rng.Uniform(-0.3, 0.3), rng.Uniform(-40, 40),
        rng.Uniform(-0.3, 0.3), rng.Uniform(0.8, 1.2), rng.Uniform(-40, 40),
        rng.Uniform(-3e-4, 3e-4), rng.Uniform(-3e-4, 3e-4), 1;
    std::vector<Segment> moved;
    for (const auto& s : segs)
      moved.push_back((Segment() << (T * s.head<2>().homogeneous()).hnormalized(),
                       (T * s.tail<2>().homogeneous()).hnormalized())
                          .finished());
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
    const Eigen::Matrix2d Q =
        (Eigen::Matrix2d() << 1 / 400.0, 1 / 2000.0, 1 / 2000.0, 1 / 100.0).finished();
    C.topLeftCorner<2, 2>() = Q;
    C.topRightCorner<2, 1>() = -Q * c;
    C.bottomLeftCorner<1, 2>() = (-Q * c).transpose();
    C(2, 2) = c.dot(Q * c) - 1;
    const Eigen::Matrix3d Ai = A.inverse();
    const Eigen::Matrix3d C2 = Ai.transpose() * C * Ai;  // C′ = T⁻ᵀ C T⁻¹
    const Vector2dList a = ConicCentres({C}, Stratum::affine),
                       b = ConicCentres({C2}, Stratum::similarity);
    EXPECT_LT((a[0] - c).norm(), 1e-9 * (1 + c.norm()));
    EXPECT_LT((b[0] - (A * c.homogeneous()).hnormalized()).norm(), 1e-9 * (1 + c.norm()));
  }
  Eigen::Matrix3d parabola = Eigen::Matrix3d::Zero();
  parabola(0, 0) = 1;
  parabola(1, 2) = parabola(2, 1) = -0.5;
  EXPECT_THROW(ConicCentres({parabola}, Stratum::affine), std::invalid_argument);
  EXPECT_THROW(ConicCentres({Eigen::Matrix3d::Identity()}, Stratum::projective),
               std::invalid_argument);
  EXPECT_THROW(SegmentIntersectionPoints({Segment(1, 1, 1, 1)}), std::invalid_argument);
  DerivedPointOptions bad;
  bad.reach = 0;
  EXPECT_THROW(SegmentIntersectionPoints({}, bad), std::invalid_argument);
}

// The 12 edges of a box (corners c ± h), each shortened by `gap` at both ends (detected edges
// rarely reach the corner).
std::vector<Segment3> BoxEdges(const Eigen::Vector3d& c, const Eigen::Vector3d& h, double gap,
                               Vector3dList* corners) {
  std::vector<Segment3> out;
  for (int k = 0; k < 8; ++k)
    corners->push_back(c + Eigen::Vector3d(k & 1 ? h.x() : -h.x(), k & 2 ? h.y() : -h.y(),
                                           k & 4 ? h.z() : -h.z()));
  for (int a = 0; a < 8; ++a)
    for (int b = a + 1; b < 8; ++b) {
      const int diff = a ^ b;
      if (diff != 1 && diff != 2 && diff != 4) continue;  // an edge: one coordinate differs
      const Eigen::Vector3d p = (*corners)[static_cast<size_t>(a)],
                            q = (*corners)[static_cast<size_t>(b)];
      const Eigen::Vector3d u = (q - p).normalized();
      out.push_back((Segment3() << p + gap * u, q - gap * u).finished());
    }
  return out;
}

TEST(FeatureOptions, CheckTheirRanges) {
  EXPECT_NO_THROW(DerivedPointOptions().Check());
  EXPECT_NO_THROW(JunctionOptions().Check());
  DerivedPointOptions d;
  d.merge_px = -1;
  EXPECT_THROW(d.Check(), std::invalid_argument);
  EXPECT_THROW(FeaturePoints({}, {Segment(0, 0, 1, 1)}, {}, Stratum::affine, d),
               std::invalid_argument);
  d = DerivedPointOptions();
  d.neighbours = 0;
  EXPECT_THROW(SegmentIntersectionPoints({Segment(0, 0, 1, 1)}, d), std::invalid_argument);
  JunctionOptions j;
  j.min_angle_deg = 90;
  EXPECT_THROW(j.Check(), std::invalid_argument);
  j = JunctionOptions();
  j.meet = 0;
  EXPECT_THROW(SpaceLineJunctions({}, j), std::invalid_argument);
  j = JunctionOptions();
  j.merge = std::nan("");
  EXPECT_THROW(j.Check(), std::invalid_argument);
}

TEST(SpaceLineJunctions, BoxEdgesMeetAtTheCornersAndTransformWithTheLines) {
  Random rng(5);
  Vector3dList corners;
  const auto edges =
      BoxEdges(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(1.0, 0.7, 0.5), 0.05, &corners);
  ASSERT_EQ(edges.size(), 12u);
  JunctionOptions o;
  o.merge = 0.01;
  const Vector3dList j = SpaceFeaturePoints({}, edges, o);
  ASSERT_EQ(j.size(), 8u);  // three edges per corner, merged
  for (const auto& c : corners) {
    double best = 1e9;
    for (const auto& x : j) best = std::min(best, (x - c).norm());
    EXPECT_LT(best, 1e-12) << c.transpose();
  }
  // Under a random 3D projectivity that keeps the box finite, the junctions of the mapped edges
  // are the mapped junctions (intersections are projective constructions).
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity() + 0.2 * rng.NormalMatrix(4, 4);
  T.row(3) << 0.02 * rng.Normal(), 0.02 * rng.Normal(), 0.02 * rng.Normal(), 1;
  auto map = [&](const Eigen::Vector3d& x) {
    return Eigen::Vector3d((T * x.homogeneous()).hnormalized());
  };
  std::vector<Segment3> moved;
  for (const auto& e : edges)
    moved.push_back((Segment3() << map(e.head<3>()), map(e.tail<3>())).finished());
  const Vector3dList jm = SpaceLineJunctions(moved);
  ASSERT_FALSE(jm.empty());
  for (const auto& x : jm) {
    double best = 1e9;
    for (const auto& c : corners) best = std::min(best, (map(c) - x).norm());
    EXPECT_LT(best, 1e-9 * (1 + x.norm()));
  }
  // Skew lines do not meet; parallel ones neither.
  const Segment3 a = (Segment3() << 0, 0, 0, 1, 0, 0).finished(),
                 b = (Segment3() << 0.5, -0.5, 0.2, 0.5, 0.5, 0.2).finished(),
                 c = (Segment3() << 0, 0.1, 0, 1, 0.1, 0).finished();
  EXPECT_TRUE(SpaceLineJunctions({a, b}).empty());
  EXPECT_TRUE(SpaceLineJunctions({a, c}).empty());
  EXPECT_THROW(SpaceLineJunctions({a, (Segment3() << 1, 1, 1, 1, 1, 1).finished()}),
               std::invalid_argument);
  JunctionOptions bad;
  bad.meet = 0;
  EXPECT_THROW(SpaceLineJunctions({a, b}, bad), std::invalid_argument);
}

}  // namespace
}  // namespace stratview
