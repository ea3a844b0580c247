#include "stratview/vision/keypoints.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "stratview/base/check.h"
#include "stratview/vision/grey_image.h"

namespace stratview::vision {

namespace {

Vector2dList Detect(const cv::Mat& grey, const CornerOptions& o) {
  STRATVIEW_CHECK(o.max_corners > 0, "max_corners must be positive, got " << o.max_corners);
  STRATVIEW_CHECK(o.quality > 0 && o.quality < 1, "quality must be in (0, 1), got " << o.quality);
  STRATVIEW_CHECK(o.min_distance >= 0, "min_distance must be ≥ 0, got " << o.min_distance);
  STRATVIEW_CHECK(o.block_size >= 3 && o.block_size % 2 == 1,
                  "block_size must be odd and ≥ 3, got " << o.block_size);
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

}  // namespace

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
