// Corners (stratview::vision) on synthetic images with known corner positions.
#include "stratview/vision/keypoints.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <vector>

namespace stratview::vision {
namespace {

// A white image with black axis-aligned squares; their corners are at known positions
// (pixel centres at integers: a square covering pixels [x0, x1) has corners at x0 − 0.5, x1 − 0.5).
std::vector<unsigned char> Squares(int w, int h, std::vector<Eigen::Vector2d>* corners) {
  std::vector<unsigned char> img(static_cast<size_t>(w * h), 255);
  for (int sx = 0; sx < 4; ++sx)
    for (int sy = 0; sy < 3; ++sy) {
      const int x0 = 20 + 45 * sx, y0 = 20 + 45 * sy, s = 20;
      for (int y = y0; y < y0 + s; ++y)
        for (int x = x0; x < x0 + s; ++x) img[static_cast<size_t>(y * w + x)] = 0;
      for (int cx : {x0, x0 + s})
        for (int cy : {y0, y0 + s}) corners->emplace_back(cx - 0.5, cy - 0.5);
    }
  return img;
}

TEST(DetectCorners, FindsTheCornersOfSquaresToSubPixelAccuracy) {
  const int w = 220, h = 170;
  std::vector<Eigen::Vector2d> truth;
  const auto img = Squares(w, h, &truth);
  const Vector2dList c = DetectCorners(img.data(), w, h);
  ASSERT_EQ(c.size(), truth.size());
  for (const auto& t : truth) {
    double best = 1e9;
    for (const auto& p : c) best = std::min(best, (p - t).norm());
    EXPECT_LT(best, 0.5) << t.transpose();
  }
}

TEST(DetectCorners, BadInputIsAClearError) {
  std::vector<unsigned char> tiny(16, 0);
  EXPECT_THROW(DetectCorners(tiny.data(), 4, 4), std::invalid_argument);
  EXPECT_THROW(DetectCorners(nullptr, 10, 10), std::invalid_argument);
  std::vector<unsigned char> img(100 * 100, 128);
  CornerOptions o;
  o.max_corners = 0;
  EXPECT_THROW(DetectCorners(img.data(), 100, 100, o), std::invalid_argument);
  EXPECT_TRUE(DetectCorners(img.data(), 100, 100).empty());  // a flat image has no corner
  EXPECT_THROW(DetectCorners("/nonexistent.png"), std::invalid_argument);
  const auto bad = std::filesystem::temp_directory_path() / "stratview_not_an_image.png";
  std::ofstream(bad) << "not an image";
  EXPECT_THROW(DetectCorners(bad.string()), std::invalid_argument);
  std::filesystem::remove(bad);
  EXPECT_TRUE(IsImagePath("a/b.JPG"));
  EXPECT_FALSE(IsImagePath("a/b.txt"));
}

}  // namespace
}  // namespace stratview::vision
