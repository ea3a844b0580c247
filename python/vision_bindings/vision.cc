// stratview._vision: bindings of stratview::vision (OpenCV adapters), built when
// STRATVIEW_BUILD_VISION is on. Errors: std::invalid_argument → ValueError.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <stdexcept>

#include "stratview/vision/image_features.h"
#include "stratview/vision/keypoints.h"
#include "stratview/vision/opencv_info.h"
#include "stratview/vision/shapes.h"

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

using Grey = py::array_t<unsigned char, py::array::c_style | py::array::forcecast>;

// Calls f(path) for a str / os.PathLike image, f(pixels, width, height) for a 2-D uint8 array.
template <typename F>
auto OnImage(const py::object& image, F&& f) {
  if (py::isinstance<py::str>(image) || py::hasattr(image, "__fspath__"))
    return f(py::module_::import("os").attr("fspath")(image).cast<std::string>());
  const py::array a = py::array::ensure(image);
  // By kind and size, not by identity: an unpickled array's dtype is an equal but distinct object.
  if (!a || a.ndim() != 2 || a.dtype().kind() != 'u' || a.dtype().itemsize() != 1)
    throw std::invalid_argument("an image is a path or a 2-D uint8 (grey) array");
  const Grey g = Grey::ensure(a);
  return f(g.data(), static_cast<int>(g.shape(1)), static_cast<int>(g.shape(0)));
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
  m.def(
      "detect_corners_file",
      [](const std::string& path, int max_corners, double quality, double min_distance) {
        return ToArray(
            stratview::vision::DetectCorners(path, Options(max_corners, quality, min_distance)));
      },
      "path"_a, "max_corners"_a = 300, "quality"_a = 0.01, "min_distance"_a = 8.0);
  m.def(
      "detect_corners_array",
      [](const py::array_t<unsigned char, py::array::c_style | py::array::forcecast>& grey,
         int max_corners, double quality, double min_distance) {
        if (grey.ndim() != 2) throw std::invalid_argument("a grey image must be a 2-D uint8 array");
        return ToArray(stratview::vision::DetectCorners(
            grey.data(), static_cast<int>(grey.shape(1)), static_cast<int>(grey.shape(0)),
            Options(max_corners, quality, min_distance)));
      },
      "grey"_a, "max_corners"_a = 300, "quality"_a = 0.01, "min_distance"_a = 8.0);
  m.def(
      "detect_segments",
      [](const py::object& image, double min_length) {
        stratview::vision::SegmentOptions o;
        o.min_length = min_length;
        const auto segs =
            OnImage(image, [&](auto&&... a) { return stratview::vision::DetectSegments(a..., o); });
        Eigen::MatrixXd out(static_cast<Eigen::Index>(segs.size()), 4);
        for (size_t i = 0; i < segs.size(); ++i)
          out.row(static_cast<Eigen::Index>(i)) = segs[i].transpose();
        return out;
      },
      "image"_a, "min_length"_a = 15.0);
  m.def(
      "detect_ellipses",
      [](const py::object& image, int min_points, double max_residual, double min_coverage,
         double min_axis) {
        stratview::vision::EllipseOptions o;
        o.min_points = min_points;
        o.max_residual = max_residual;
        o.min_coverage = min_coverage;
        o.min_axis = min_axis;
        return OnImage(image,
                       [&](auto&&... a) { return stratview::vision::DetectEllipses(a..., o); });
      },
      "image"_a, "min_points"_a = 24, "max_residual"_a = 0.75, "min_coverage"_a = 0.85,
      "min_axis"_a = 4.0);
  m.def(
      "detect_regions",
      [](const py::object& image, int delta, int min_area, int max_area, double min_separation) {
        stratview::vision::RegionOptions o;
        o.delta = delta;
        o.min_area = min_area;
        o.max_area = max_area;
        o.min_separation = min_separation;
        return ToArray(OnImage(
            image, [&](auto&&... a) { return stratview::vision::DetectRegionCentres(a..., o); }));
      },
      "image"_a, "delta"_a = stratview::vision::RegionOptions{}.delta,
      "min_area"_a = stratview::vision::RegionOptions{}.min_area,
      "max_area"_a = stratview::vision::RegionOptions{}.max_area,
      "min_separation"_a = stratview::vision::RegionOptions{}.min_separation);
  m.def(
      "image_feature_points",
      [](const py::object& image, const std::string& level, bool corners, bool segments,
         bool ellipses, int max_corners, double merge_px, bool regions) {
        stratview::vision::ImageFeatureOptions o;
        o.corners = corners;
        o.segments = segments;
        o.ellipses = ellipses;
        o.regions = regions;
        o.corner.max_corners = max_corners;
        o.derived.merge_px = merge_px;
        const stratview::Stratum s = stratview::StratumFromName(level);
        return ToArray(OnImage(
            image, [&](auto&&... a) { return stratview::vision::ImageFeaturePoints(a..., s, o); }));
      },
      "image"_a, "level"_a, "corners"_a = true, "segments"_a = true, "ellipses"_a = true,
      "max_corners"_a = 300, "merge_px"_a = 3.0, "regions"_a = false);
}
