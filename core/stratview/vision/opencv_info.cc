#include "stratview/vision/opencv_info.h"

#include <opencv2/core/version.hpp>

namespace stratview::vision {

std::string OpenCvVersion() { return CV_VERSION; }

}  // namespace stratview::vision
