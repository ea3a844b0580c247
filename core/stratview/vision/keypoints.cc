#include "stratview/vision/keypoints.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <unordered_map>

#include "stratview/base/check.h"
#include "stratview/vision/grey_image.h"

namespace stratview::vision {

void CornerOptions::Check() const {
  STRATVIEW_CHECK(max_corners > 0, "max_corners must be positive, got " << max_corners);
  STRATVIEW_CHECK(quality > 0 && quality < 1, "quality must be in (0, 1), got " << quality);
  STRATVIEW_CHECK(min_distance >= 0, "min_distance must be ≥ 0, got " << min_distance);
  STRATVIEW_CHECK(block_size >= 3 && block_size % 2 == 1,
                  "block_size must be odd and ≥ 3, got " << block_size);
}

void RegionOptions::Check() const {
  STRATVIEW_CHECK(delta > 0, "delta must be positive, got " << delta);
  STRATVIEW_CHECK(
      min_area > 0 && max_area > min_area,
      "areas must satisfy 0 < min_area < max_area, got " << min_area << ", " << max_area);
  STRATVIEW_CHECK(std::isfinite(min_separation) && min_separation >= 0,
                  "min_separation must be ≥ 0, got " << min_separation);
}

namespace {

Vector2dList Detect(const cv::Mat& grey, const CornerOptions& o) {
  o.Check();
  detail::CheckSize(grey);
  std::vector<cv::Point2f> c;
  cv::goodFeaturesToTrack(grey, c, o.max_corners, o.quality, o.min_distance, cv::noArray(),
                          o.block_size);
  if (o.subpixel && !c.empty())
    cv::cornerSubPix(grey, c, cv::Size(2, 2), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 40, 0.001));
  Vector2dList out;
  for (const auto& p : c) out.emplace_back(p.x, p.y);
  return out;
}

Vector2dList Regions(const cv::Mat& grey, const RegionOptions& o) {
  o.Check();
  detail::CheckSize(grey);
  const cv::Ptr<cv::MSER> mser = cv::MSER::create(o.delta, o.min_area, o.max_area);
  std::vector<std::vector<cv::Point>> regions;
  std::vector<cv::Rect> boxes;
  mser->detectRegions(grey, regions, boxes);
  Vector2dList out;
  // Nested regions share a centre: a grid of min_separation cells finds the kept centres near one.
  const double cell = std::max(o.min_separation, 1e-9);
  std::unordered_map<std::int64_t, std::vector<size_t>> grid;
  auto key = [&](long x, long y) {
    return (static_cast<std::int64_t>(x) << 32) ^ (y & 0xffffffff);
  };
  for (const auto& r : regions) {
    if (r.empty()) continue;
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (const auto& p : r) c += Eigen::Vector2d(p.x, p.y);
    c /= static_cast<double>(r.size());
    const long cx = static_cast<long>(std::floor(c.x() / cell)),
               cy = static_cast<long>(std::floor(c.y() / cell));
    bool near = false;
    for (long dx = -1; dx <= 1 && !near; ++dx)
      for (long dy = -1; dy <= 1 && !near; ++dy) {
        const auto it = grid.find(key(cx + dx, cy + dy));
        if (it == grid.end()) continue;
        for (const size_t i : it->second) near |= (out[i] - c).norm() <= o.min_separation;
      }
    if (near) continue;
    grid[key(cx, cy)].push_back(out.size());
    out.push_back(c);
  }
  return out;
}

}  // namespace

Vector2dList DetectRegionCentres(const std::string& image_path, const RegionOptions& options) {
  return Regions(detail::ReadGrey(image_path), options);
}

Vector2dList DetectRegionCentres(const unsigned char* grey, int width, int height,
                                 const RegionOptions& options) {
  return Regions(detail::WrapGrey(grey, width, height), options);
}

Vector2dList DetectCorners(const std::string& image_path, const CornerOptions& options) {
  return Detect(detail::ReadGrey(image_path), options);
}

Vector2dList DetectCorners(const unsigned char* grey, int width, int height,
                           const CornerOptions& options) {
  return Detect(detail::WrapGrey(grey, width, height), options);
}

bool IsImagePath(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  for (const char* x : {".png", ".jpg", ".jpeg", ".tif", ".tiff", ".bmp", ".pgm", ".ppm"})
    if (e == x) return true;
  return false;
}

}  // namespace stratview::vision
