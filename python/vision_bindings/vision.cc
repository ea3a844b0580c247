// stratview._vision: bindings of stratview::vision (OpenCV adapters), built when
// STRATVIEW_BUILD_VISION is on. Errors: std::invalid_argument → ValueError.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <stdexcept>

#include "stratview/vision/keypoints.h"
#include "stratview/vision/opencv_info.h"

namespace py = pybind11;
using namespace pybind11::literals;

namespace {

Eigen::MatrixXd ToArray(const stratview::Vector2dList& p) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(p.size()), 2);
  for (size_t i = 0; i < p.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = p[i].transpose();
  return out;
}

stratview::vision::CornerOptions Options(int max_corners, double quality, double min_distance) {
  stratview::vision::CornerOptions o;
  o.max_corners = max_corners;
  o.quality = quality;
  o.min_distance = min_distance;
  return o;
}

}  // namespace

PYBIND11_MODULE(_vision, m) {
  m.doc() = "stratview::vision — OpenCV adapters (corners for the invariant index)";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  m.def("opencv_version", &stratview::vision::OpenCvVersion);
  m.def("detect_corners_file",
        [](const std::string& path, int max_corners, double quality, double min_distance) {
          return ToArray(stratview::vision::DetectCorners(path, Options(max_corners, quality, min_distance)));
        },
        "path"_a, "max_corners"_a = 300, "quality"_a = 0.01, "min_distance"_a = 8.0);
  m.def("detect_corners_array",
        [](const py::array_t<unsigned char, py::array::c_style | py::array::forcecast>& grey, int max_corners,
           double quality, double min_distance) {
          if (grey.ndim() != 2) throw std::invalid_argument("a grey image must be a 2-D uint8 array");
          return ToArray(stratview::vision::DetectCorners(grey.data(), static_cast<int>(grey.shape(1)),
                                                          static_cast<int>(grey.shape(0)),
                                                          Options(max_corners, quality, min_distance)));
        },
        "grey"_a, "max_corners"_a = 300, "quality"_a = 0.01, "min_distance"_a = 8.0);
}
