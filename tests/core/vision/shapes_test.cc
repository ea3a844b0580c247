// Line segments and ellipses (stratview::vision) on synthetic images with known geometry.
#include "stratview/vision/shapes.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <functional>
#include <vector>

#include "stratview/base/random.h"
#include "stratview/vision/image_features.h"

namespace stratview::vision {
namespace {

// A white w × h image with black shapes, 4 × 4 supersampled; `inside(x, y)` in pixel coordinates
// ((0, 0) the centre of the top-left pixel).
std::vector<unsigned char> Render(int w, int h, const std::function<bool(double, double)>& inside) {
  std::vector<unsigned char> img(static_cast<size_t>(w * h));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int n = 0;
      for (int sy = 0; sy < 4; ++sy)
        for (int sx = 0; sx < 4; ++sx) n += inside(x - 0.375 + 0.25 * sx, y - 0.375 + 0.25 * sy);
      img[static_cast<size_t>(y * w + x)] = static_cast<unsigned char>(255 - (255 * n) / 16);
    }
  return img;
}

struct Ellipse {
  Eigen::Vector2d c;
  double a, b, th;
  bool Inside(double x, double y) const {
    const Eigen::Vector2d q = Eigen::Rotation2Dd(-th) * (Eigen::Vector2d(x, y) - c);
    return std::pow(q.x() / a, 2) + std::pow(q.y() / b, 2) <= 1;
  }
};

TEST(EllipseConic, HoldsTheEllipsePointsAndIsNegativeInside) {
  Random rng(1);
  for (int t = 0; t < 20; ++t) {
    const Eigen::Vector2d c(rng.Uniform(-100, 100), rng.Uniform(-100, 100));
    const double a = rng.Uniform(2, 50), b = rng.Uniform(2, 50), th = rng.Uniform(-3, 3);
    const Eigen::Matrix3d C = EllipseConic(c, a, b, th);
    EXPECT_NEAR(C.norm(), 1.0, 1e-12);
    EXPECT_NEAR((C - C.transpose()).norm(), 0.0, 1e-15);
    for (double s = 0; s < 6.28; s += 0.5) {
      const Eigen::Vector2d p =
          c + Eigen::Rotation2Dd(th) * Eigen::Vector2d(a * std::cos(s), b * std::sin(s));
      EXPECT_NEAR(p.homogeneous().dot(C * p.homogeneous()), 0.0, 1e-12);
    }
    EXPECT_LT(c.homogeneous().dot(C * c.homogeneous()), 0);
    // The centre is the pole of the line at infinity: C⁻¹ (0, 0, 1)ᵀ.
    const Eigen::Vector3d pole = C.inverse() * Eigen::Vector3d::UnitZ();
    EXPECT_LT((pole.hnormalized() - c).norm(), 1e-9 * (1 + c.norm()));
  }
  EXPECT_THROW(EllipseConic(Eigen::Vector2d::Zero(), 0, 1, 0), std::invalid_argument);
}

TEST(DetectEllipses, FindsEachEllipseOnceWithItsCentreToSubPixelAccuracy) {
  const int w = 320, h = 240;
  const std::vector<Ellipse> truth = {{{70.3, 60.7}, 30, 18, 0.4},
                                      {{200.6, 70.2}, 22, 22, 0},
                                      {{110.1, 170.4}, 40, 14, -0.9},
                                      {{250.8, 170.9}, 16, 10, 1.3}};
  // A square and a triangle too: they are not ellipses.
  auto inside = [&](double x, double y) {
    for (const auto& e : truth)
      if (e.Inside(x, y)) return true;
    if (x > 150 && x < 175 && y > 120 && y < 145) return true;
    return x > 20 && y > 200 && y < 230 && (x - 20) < (y - 200) * 1.5;
  };
  const auto img = Render(w, h, inside);
  const auto found = DetectEllipses(img.data(), w, h);
  ASSERT_EQ(found.size(), truth.size());
  for (const auto& e : truth) {
    double best = 1e9;
    for (const auto& C : found)
      best = std::min(best, ((C.inverse() * Eigen::Vector3d::UnitZ()).hnormalized() - e.c).norm());
    EXPECT_LT(best, 0.25) << e.c.transpose();
  }
}

TEST(DetectSegments, FindsTheEdgesOfPolygons) {
  const int w = 320, h = 240;
  // A rotated square: its four edges, 60 px long.
  const Eigen::Vector2d c(160.3, 120.6);
  const double th = 0.3;
  std::vector<Eigen::Vector2d> v;
  for (int k = 0; k < 4; ++k)
    v.push_back(c +
                Eigen::Rotation2Dd(th + k * M_PI / 2) * Eigen::Vector2d(30 * std::sqrt(2.0), 0));
  auto inside = [&](double x, double y) {
    const Eigen::Vector2d q = Eigen::Rotation2Dd(-th - M_PI / 4) * (Eigen::Vector2d(x, y) - c);
    return std::abs(q.x()) <= 30 && std::abs(q.y()) <= 30;
  };
  const auto img = Render(w, h, inside);
  const auto segs = DetectSegments(img.data(), w, h);
  ASSERT_GE(segs.size(), 4u);
  // Each edge's line is found: both its end points lie on some detected segment's line.
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d p = v[static_cast<size_t>(k)], q = v[static_cast<size_t>((k + 1) % 4)];
    double best = 1e9;
    for (const auto& s : segs) {
      const Eigen::Vector3d l =
          Eigen::Vector3d(s(0), s(1), 1).cross(Eigen::Vector3d(s(2), s(3), 1));
      const double n = l.head<2>().norm();
      best = std::min(
          best, std::max(std::abs(l.dot(p.homogeneous())), std::abs(l.dot(q.homogeneous()))) / n);
    }
    EXPECT_LT(best, 1.0) << "edge " << k;
  }
  for (const auto& s : segs) EXPECT_GE((s.tail<2>() - s.head<2>()).norm(), 15.0);
}

TEST(ImageFeaturePoints, VerticesOnceAndEllipseCentresAtTheAffineLevelOnly) {
  const int w = 320, h = 240;
  const Ellipse e{{230.4, 80.6}, 28, 16, 0.5};
  // An axis-aligned rectangle [60.2, 140.7] × [50.3, 110.9] and the ellipse.
  const std::vector<Eigen::Vector2d> vertices = {
      {60.2, 50.3}, {140.7, 50.3}, {140.7, 110.9}, {60.2, 110.9}};
  auto inside = [&](double x, double y) {
    return e.Inside(x, y) || (x >= 60.2 && x <= 140.7 && y >= 50.3 && y <= 110.9);
  };
  const auto img = Render(w, h, inside);
  auto nearest = [](const Vector2dList& pts, const Eigen::Vector2d& p, int* count) {
    double best = 1e9;
    *count = 0;
    for (const auto& x : pts) {
      best = std::min(best, (x - p).norm());
      *count += (x - p).norm() < 5.0;
    }
    return best;
  };
  const Vector2dList affine = ImageFeaturePoints(img.data(), w, h, Stratum::affine);
  for (const auto& v : vertices) {
    int n = 0;
    EXPECT_LT(nearest(affine, v, &n), 0.5) << v.transpose();
    EXPECT_EQ(n, 1) << "vertex " << v.transpose() << " found " << n << " times";
  }
  int n = 0;
  EXPECT_LT(nearest(affine, e.c, &n), 0.25);
  const Vector2dList projective = ImageFeaturePoints(img.data(), w, h, Stratum::projective);
  EXPECT_GT(nearest(projective, e.c, &n), 5.0);  // a centre is not a projective construction
  ImageFeatureOptions none;
  none.corners = none.segments = none.ellipses = false;
  EXPECT_THROW(ImageFeaturePoints(img.data(), w, h, Stratum::affine, none), std::invalid_argument);
  EXPECT_THROW(ImageFeaturePoints(img.data(), w, h, Stratum::euclidean), std::invalid_argument);
}

// Stable regions: dark blobs on white are extremal regions at every threshold between their grey
// and the background's; the nested regions share one centre, each blob's centroid. The same
// blobs under an affinity (an affine image of an ellipse is an ellipse about the mapped centre)
// give the mapped centres: area centroids are affine-covariant.
TEST(DetectRegionCentres, FindsEachBlobOnceAtItsCentroidAndIsAffineCovariant) {
  const int w = 320, h = 240;
  const std::vector<Ellipse> truth = {{{70.3, 60.7}, 14, 8, 0.4},
                                      {{200.6, 70.2}, 10, 10, 0},
                                      {{110.1, 170.4}, 20, 7, -0.9},
                                      {{250.8, 170.9}, 8, 5, 1.3},
                                      {{160.2, 120.6}, 12, 9, 2.0}};
  Eigen::Matrix2d A;
  A << 0.9, 0.25, -0.1, 0.8;
  const Eigen::Vector2d t(20, 15);
  for (const bool warped : {false, true}) {
    SCOPED_TRACE(warped ? "affine image" : "image");
    auto inside = [&](double x, double y) {
      // The warped image shows the blob whose affine image covers (x, y).
      const Eigen::Vector2d p = warped ? Eigen::Vector2d(A.inverse() * (Eigen::Vector2d(x, y) - t))
                                       : Eigen::Vector2d(x, y);
      for (const auto& e : truth)
        if (e.Inside(p.x(), p.y())) return true;
      return false;
    };
    const auto img = Render(w, h, inside);
    const Vector2dList found = DetectRegionCentres(img.data(), w, h);
    ASSERT_EQ(found.size(), truth.size());  // nested regions counted once
    for (const auto& e : truth) {
      const Eigen::Vector2d c = warped ? Eigen::Vector2d(A * e.c + t) : e.c;
      double best = 1e9;
      for (const auto& p : found) best = std::min(best, (p - c).norm());
      EXPECT_LT(best, 0.2) << c.transpose();
    }
    // As an image feature kind, alone.
    ImageFeatureOptions o;
    o.corners = o.segments = o.ellipses = false;
    o.regions = true;
    EXPECT_EQ(ImageFeaturePoints(img.data(), w, h, Stratum::projective, o).size(), truth.size());
  }
  std::vector<unsigned char> flat(100 * 100, 128);
  RegionOptions bad;
  bad.max_area = bad.min_area;
  EXPECT_THROW(DetectRegionCentres(flat.data(), 100, 100, bad), std::invalid_argument);
  bad = RegionOptions();
  bad.delta = 0;
  EXPECT_THROW(DetectRegionCentres(flat.data(), 100, 100, bad), std::invalid_argument);
  EXPECT_THROW(DetectRegionCentres("/nonexistent.png"), std::invalid_argument);
  EXPECT_TRUE(DetectRegionCentres(flat.data(), 100, 100).empty());
}

TEST(DetectShapes, BadInputIsAClearError) {
  std::vector<unsigned char> tiny(16, 0), flat(100 * 100, 128);
  EXPECT_THROW(DetectSegments(tiny.data(), 4, 4), std::invalid_argument);
  EXPECT_THROW(DetectEllipses(tiny.data(), 4, 4), std::invalid_argument);
  EXPECT_THROW(DetectEllipses(nullptr, 10, 10), std::invalid_argument);
  EXPECT_THROW(DetectSegments("/nonexistent.png"), std::invalid_argument);
  EXPECT_THROW(DetectEllipses("/nonexistent.png"), std::invalid_argument);
  EllipseOptions o;
  o.max_residual = 0;
  EXPECT_THROW(DetectEllipses(flat.data(), 100, 100, o), std::invalid_argument);
  SegmentOptions so;
  so.min_length = -1;
  EXPECT_THROW(DetectSegments(flat.data(), 100, 100, so), std::invalid_argument);
  EXPECT_TRUE(DetectSegments(flat.data(), 100, 100).empty());
  EXPECT_TRUE(DetectEllipses(flat.data(), 100, 100).empty());
  // Every detector's options check themselves; the defaults pass.
  EXPECT_NO_THROW(CornerOptions().Check());
  EXPECT_NO_THROW(RegionOptions().Check());
  EXPECT_NO_THROW(SegmentOptions().Check());
  EXPECT_NO_THROW(EllipseOptions().Check());
  EXPECT_NO_THROW(ImageFeatureOptions().Check());
  EXPECT_THROW(o.Check(), std::invalid_argument);
  EXPECT_THROW(so.Check(), std::invalid_argument);
  CornerOptions co;
  co.block_size = 4;
  EXPECT_THROW(co.Check(), std::invalid_argument);
  RegionOptions ro;
  ro.max_area = ro.min_area;
  EXPECT_THROW(ro.Check(), std::invalid_argument);
  ImageFeatureOptions fo;
  fo.corners = fo.segments = fo.ellipses = fo.regions = false;
  EXPECT_THROW(fo.Check(), std::invalid_argument);
  fo.regions = true;
  fo.region.delta = 0;  // a selected detector's options count
  EXPECT_THROW(fo.Check(), std::invalid_argument);
  fo.regions = false;
  fo.corners = true;
  EXPECT_NO_THROW(fo.Check());  // the unselected detector's do not
  fo.derived.reach = 0;
  EXPECT_THROW(fo.Check(), std::invalid_argument);
}

}  // namespace
}  // namespace stratview::vision
