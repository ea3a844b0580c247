// Internal to stratview::vision: 8-bit grey images from files or memory as cv::Mat, with the
// checks every detector shares.
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "stratview/base/check.h"

namespace stratview::vision::detail {

inline cv::Mat ReadGrey(const std::string& path) {
  STRATVIEW_CHECK(std::filesystem::is_regular_file(path), "cannot read image " << path);
  cv::Mat grey = cv::imread(path, cv::IMREAD_GRAYSCALE);
  STRATVIEW_CHECK(!grey.empty(), "cannot decode image " << path);
  return grey;
}

// A view of caller-owned pixels (row-major, width × height bytes); not copied.
inline cv::Mat WrapGrey(const unsigned char* grey, int width, int height) {
  STRATVIEW_CHECK(grey != nullptr && width > 0 && height > 0,
                  "an image needs pixels (" << width << " × " << height << ")");
  return cv::Mat(height, width, CV_8UC1, const_cast<unsigned char*>(grey));
}

inline void CheckSize(const cv::Mat& grey) {
  STRATVIEW_CHECK(!grey.empty() && grey.cols >= 8 && grey.rows >= 8,
                  "the image is empty or smaller than 8 × 8");
}

}  // namespace stratview::vision::detail
