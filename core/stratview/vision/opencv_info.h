// stratview::vision — the only part of stratview that includes OpenCV. Later issues add feature
// matching → F, LSD lines, conic fitting, vanishing points and drawing here.
#pragma once

#include <string>

namespace stratview::vision {

// The OpenCV version this library was built against (e.g. "4.6.0").
std::string OpenCvVersion();

}  // namespace stratview::vision
