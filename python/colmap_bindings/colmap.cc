// stratview._colmap: bindings of colmap_plugin/ (COLMAP model formats). Built only with the
// plugin (SQLite3 and COLMAP formats stay out of the geometric core's module).
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "stratview/colmap/database.h"
#include "stratview/colmap/model.h"
#include "stratview/colmap/pipeline.h"

namespace py = pybind11;
using namespace pybind11::literals;
using namespace stratview::colmap;

namespace {

using Pixels = py::array_t<double, py::array::c_style | py::array::forcecast>;

template <typename F>
Eigen::MatrixXd MapPixels(const Pixels& xy, F f) {
  if (xy.ndim() != 2 || xy.shape(1) != 2) throw std::invalid_argument("xy must have shape (N, 2)");
  Eigen::MatrixXd out(xy.shape(0), 2);
  for (py::ssize_t i = 0; i < xy.shape(0); ++i)
    out.row(i) = f(Eigen::Vector2d(xy.at(i, 0), xy.at(i, 1))).transpose();
  return out;
}

// (camera_idx, point_idx, xy) arrays of observations.
py::tuple ObservationArrays(const std::vector<stratview::Observation>& obs) {
  Eigen::VectorXi c(obs.size()), q(obs.size());
  Eigen::MatrixXd xy(obs.size(), 2);
  for (size_t i = 0; i < obs.size(); ++i)
    c(i) = obs[i].camera, q(i) = obs[i].point, xy.row(i) = obs[i].x.transpose();
  return py::make_tuple(c, q, xy);
}

// (N, 4) rows of homogeneous points.
Eigen::MatrixXd PointRows(const stratview::Vector4dList& X) {
  Eigen::MatrixXd out(X.size(), 4);
  for (size_t i = 0; i < X.size(); ++i) out.row(i) = X[i].transpose();
  return out;
}

}  // namespace

PYBIND11_MODULE(_colmap, m) {
  m.doc() = "COLMAP sparse models (binary and text, rigs and frames), camera models, undistortion.";
  m.attr("INVALID_POINT3D_ID") = py::int_(kInvalidPoint3DId);
  m.def("camera_model_num_params", &CameraModelNumParams, "model_id"_a);
  m.def("camera_model_name", &CameraModelName, "model_id"_a);
  m.def("camera_model_id", &CameraModelIdFromName, "name"_a);

  py::class_<Camera>(m, "Camera", "A COLMAP camera: id, model id, width, height, params.")
      .def(py::init<>())
      .def(py::init([](std::uint32_t id, int model_id, std::uint64_t w, std::uint64_t h,
                       std::vector<double> p) {
             return Camera{id, model_id, w, h, std::move(p)};
           }),
           "camera_id"_a, "model_id"_a, "width"_a, "height"_a, "params"_a)
      .def_readwrite("camera_id", &Camera::camera_id)
      .def_readwrite("model_id", &Camera::model_id)
      .def_readwrite("width", &Camera::width)
      .def_readwrite("height", &Camera::height)
      .def_readwrite("params", &Camera::params)
      .def_property_readonly("model_name",
                             [](const Camera& c) { return CameraModelName(c.model_id); })
      .def("pinhole_intrinsics", &Camera::PinholeIntrinsics,
           "A = [fx 0 cx; 0 fy cy; 0 0 1] of the model's pinhole core.")
      .def(
          "undistort",
          [](const Camera& c, const Pixels& xy) {
            return MapPixels(xy, [&](auto p) { return c.Undistort(p); });
          },
          "xy"_a, "Distorted pixels (N, 2) → ideal pinhole pixels of pinhole_intrinsics().")
      .def(
          "distort",
          [](const Camera& c, const Pixels& xy) {
            return MapPixels(xy, [&](auto p) { return c.Distort(p); });
          },
          "xy"_a, "Ideal pinhole pixels (N, 2) → distorted pixels.");
  py::class_<Point2D>(m, "Point2D")
      .def(py::init<>())
      .def_readwrite("xy", &Point2D::xy)
      .def_readwrite("point3D_id", &Point2D::point3D_id);
  py::class_<Image>(m, "Image", "A registered image: cam_from_world (qvec = qw, qx, qy, qz; tvec).")
      .def(py::init<>())
      .def_readwrite("image_id", &Image::image_id)
      .def_readwrite("qvec", &Image::qvec)
      .def_readwrite("tvec", &Image::tvec)
      .def_readwrite("camera_id", &Image::camera_id)
      .def_readwrite("name", &Image::name)
      .def_readwrite("points2D", &Image::points2D)
      .def("rotation", &Image::Rotation)
      .def_property_readonly("xys",
                             [](const Image& im) {
                               Eigen::MatrixXd out(im.points2D.size(), 2);
                               for (size_t i = 0; i < im.points2D.size(); ++i)
                                 out.row(i) = im.points2D[i].xy.transpose();
                               return out;
                             })
      .def_property_readonly("point3D_ids", [](const Image& im) {
        std::vector<std::uint64_t> ids;
        for (const auto& p : im.points2D) ids.push_back(p.point3D_id);
        return ids;
      });
  py::class_<TrackElement>(m, "TrackElement")
      .def(py::init<>())
      .def_readwrite("image_id", &TrackElement::image_id)
      .def_readwrite("point2D_idx", &TrackElement::point2D_idx);
  py::class_<Point3D>(m, "Point3D")
      .def(py::init<>())
      .def_readwrite("point3D_id", &Point3D::point3D_id)
      .def_readwrite("xyz", &Point3D::xyz)
      .def_property(
          "rgb",
          [](const Point3D& p) {
            return std::vector<int>{p.rgb[0], p.rgb[1], p.rgb[2]};
          },
          [](Point3D& p, const std::vector<int>& c) {
            if (c.size() != 3) throw std::invalid_argument("rgb needs 3 values");
            for (int k = 0; k < 3; ++k) {
              if (c[k] < 0 || c[k] > 255)
                throw std::invalid_argument("rgb values must be in [0, 255]");
              p.rgb[k] = static_cast<std::uint8_t>(c[k]);
            }
          })
      .def_readwrite("error", &Point3D::error)
      .def_readwrite("track", &Point3D::track);
  py::class_<SensorId>(m, "SensorId")
      .def(py::init<>())
      .def_readwrite("type", &SensorId::type)
      .def_readwrite("id", &SensorId::id);
  py::class_<RigSensor>(m, "RigSensor")
      .def(py::init<>())
      .def_readwrite("sensor", &RigSensor::sensor)
      .def_readwrite("has_pose", &RigSensor::has_pose)
      .def_readwrite("qvec", &RigSensor::qvec)
      .def_readwrite("tvec", &RigSensor::tvec);
  py::class_<Rig>(m, "Rig")
      .def(py::init<>())
      .def_readwrite("rig_id", &Rig::rig_id)
      .def_readwrite("ref_sensor", &Rig::ref_sensor)
      .def_readwrite("sensors", &Rig::sensors);
  py::class_<FrameData>(m, "FrameData")
      .def(py::init<>())
      .def_readwrite("sensor", &FrameData::sensor)
      .def_readwrite("data_id", &FrameData::data_id);
  py::class_<Frame>(m, "Frame")
      .def(py::init<>())
      .def_readwrite("frame_id", &Frame::frame_id)
      .def_readwrite("rig_id", &Frame::rig_id)
      .def_readwrite("qvec", &Frame::qvec)
      .def_readwrite("tvec", &Frame::tvec)
      .def_readwrite("data", &Frame::data);
  py::class_<Model>(m, "Model", "cameras, images, points3D (file order), rigs, frames.")
      .def(py::init<>())
      .def_readwrite("cameras", &Model::cameras)
      .def_readwrite("images", &Model::images)
      .def_readwrite("points3D", &Model::points3D)
      .def_readwrite("rigs", &Model::rigs)
      .def_readwrite("frames", &Model::frames)
      .def_readwrite("has_rigs_and_frames", &Model::has_rigs_and_frames)
      .def("camera", &Model::CameraById, "camera_id"_a, py::return_value_policy::copy)
      .def("image", &Model::ImageById, "image_id"_a, py::return_value_policy::copy)
      .def("validate", &Model::Validate, "ValueError describing the first inconsistency, if any.")
      .def("__repr__", [](const Model& m) {
        return "<colmap.Model " + std::to_string(m.cameras.size()) + " cameras, " +
               std::to_string(m.images.size()) + " images, " + std::to_string(m.points3D.size()) +
               " points>";
      });
  // ---- database (read-only)
  m.def("pair_id", &PairId, "image_id1"_a, "image_id2"_a, "2147483647·min + max (COLMAP).");
  m.def("image_ids_from_pair_id", &ImageIdsFromPairId, "pair_id"_a);
  py::class_<DatabaseImage>(m, "DatabaseImage")
      .def_readonly("image_id", &DatabaseImage::image_id)
      .def_readonly("name", &DatabaseImage::name)
      .def_readonly("camera_id", &DatabaseImage::camera_id);
  auto pairs_to_array = [](const std::vector<std::pair<std::uint32_t, std::uint32_t>>& v) {
    py::array_t<std::uint32_t> a({static_cast<py::ssize_t>(v.size()), py::ssize_t{2}});
    auto r = a.mutable_unchecked<2>();
    for (size_t i = 0; i < v.size(); ++i) r(i, 0) = v[i].first, r(i, 1) = v[i].second;
    return a;
  };
  py::class_<TwoViewGeometry>(m, "TwoViewGeometry",
                              "config, F/E/H (has_F, …), inlier_matches (M, 2).")
      .def_readonly("config", &TwoViewGeometry::config)
      .def_readonly("has_F", &TwoViewGeometry::has_F)
      .def_readonly("has_E", &TwoViewGeometry::has_E)
      .def_readonly("has_H", &TwoViewGeometry::has_H)
      .def_readonly("F", &TwoViewGeometry::F)
      .def_readonly("E", &TwoViewGeometry::E)
      .def_readonly("H", &TwoViewGeometry::H)
      .def_property_readonly("inlier_matches", [pairs_to_array](const TwoViewGeometry& g) {
        return pairs_to_array(g.inlier_matches);
      });
  py::class_<Database>(m, "Database",
                       "A COLMAP database read strictly read-only (schema '3.8' or '4.x').")
      .def_readonly("schema", &Database::schema)
      .def_readonly("cameras", &Database::cameras)
      .def_readonly("images", &Database::images)
      .def(
          "keypoints",
          [](const Database& d, std::uint32_t id) {
            const auto it = d.keypoints.find(id);
            if (it == d.keypoints.end())
              throw std::invalid_argument("no keypoints for image " + std::to_string(id));
            Eigen::MatrixXd out(it->second.size(), 2);
            for (size_t i = 0; i < it->second.size(); ++i) out.row(i) = it->second[i].transpose();
            return out;
          },
          "image_id"_a, "(N, 2) keypoint positions (x, y).")
      .def(
          "matches",
          [pairs_to_array](const Database& d, std::uint32_t a, std::uint32_t b) {
            const auto it = d.matches.find({std::min(a, b), std::max(a, b)});
            if (it == d.matches.end()) throw std::invalid_argument("no matches for this pair");
            if (a <= b) return pairs_to_array(it->second);
            std::vector<std::pair<std::uint32_t, std::uint32_t>> swapped;
            for (const auto& [x, y] : it->second) swapped.emplace_back(y, x);
            return pairs_to_array(swapped);
          },
          "image_id1"_a, "image_id2"_a,
          "Raw matches (M, 2) as keypoint indices in (image_id1, image_id2).")
      .def(
          "two_view_geometry",
          [](const Database& d, std::uint32_t a, std::uint32_t b) {
            if (a > b)
              throw std::invalid_argument(
                  "give the pair as (smaller id, larger id): COLMAP stores F for id1 → id2");
            const auto it = d.two_view_geometries.find({a, b});
            if (it == d.two_view_geometries.end())
              throw std::invalid_argument("no two-view geometry for this pair");
            return it->second;
          },
          "image_id1"_a, "image_id2"_a)
      .def_property_readonly(
          "pairs",
          [](const Database& d) {
            std::vector<std::pair<std::uint32_t, std::uint32_t>> p;
            for (const auto& kv : d.two_view_geometries) p.push_back(kv.first);
            return p;
          },
          "Image-id pairs (id1 < id2) with a two-view geometry.")
      .def("__repr__", [](const Database& d) {
        return "<colmap.Database " + d.schema + ": " + std::to_string(d.cameras.size()) +
               " cameras, " + std::to_string(d.images.size()) + " images, " +
               std::to_string(d.two_view_geometries.size()) + " verified pairs>";
      });
  m.def("read_database", &ReadDatabase, "path"_a,
        "Reads a COLMAP database read-only (SQLite immutable URI: the file is never modified).");

  // ---- pipeline
  py::class_<ProjectiveImport>(
      m, "ProjectiveImport",
      "A model as a projective reconstruction: cameras P_i = A_i [R_i | t_i] H⁻¹, points H X, "
      "undistorted observations (camera_idx, point_idx, xy).")
      .def_readonly("cameras", &ProjectiveImport::cameras)
      .def_property_readonly("points",
                             [](const ProjectiveImport& p) { return PointRows(p.points); })
      .def_property_readonly(
          "observations",
          [](const ProjectiveImport& p) { return ObservationArrays(p.observations); })
      .def_readonly("keypoints", &ProjectiveImport::keypoints)
      .def_readonly("intrinsics", &ProjectiveImport::intrinsics)
      .def_readonly("H", &ProjectiveImport::H)
      .def("__repr__", [](const ProjectiveImport& p) {
        return "<ProjectiveImport " + std::to_string(p.cameras.size()) + " views, " +
               std::to_string(p.points.size()) + " points, " +
               std::to_string(p.observations.size()) + " observations>";
      });
  m.def("import_projective", &ImportProjective, "model"_a,
        "H"_a = Eigen::Matrix4d::Identity().eval());
  m.def("random_space_homography", &RandomSpaceHomography, "seed"_a);
  m.def("metric_model", &MetricModel, "source"_a, "imported"_a, "result"_a);
  py::class_<ReconstructOptions>(m, "ReconstructOptions")
      .def(py::init<>())
      .def_readwrite("intrinsics", &ReconstructOptions::intrinsics)
      .def_readwrite("min_inliers", &ReconstructOptions::min_inliers)
      .def_readwrite("outlier_threshold", &ReconstructOptions::outlier_threshold)
      .def_readwrite("retry_outlier_thresholds", &ReconstructOptions::retry_outlier_thresholds)
      .def_readwrite("projective", &ReconstructOptions::projective,
                     "IncrementalOptions of the projective stage (outlier_threshold and progress "
                     "are set from this struct's own)")
      .def("check", &ReconstructOptions::Check, "ValueError for an option out of its range.")
      .def_readwrite("square_pixels", &ReconstructOptions::square_pixels)
      .def_readwrite("camera_model", &ReconstructOptions::camera_model)
      .def_readwrite("min_track_length", &ReconstructOptions::min_track_length)
      .def("metric_after_views_for", &ReconstructOptions::MetricAfterViews, "num_images"_a,
           "N used for this many images (0: the incremental stage stays projective)")
      .def_readwrite("metric_after_views", &ReconstructOptions::metric_after_views,
                     "constant intrinsics, ≥ 2N images: the incremental stage goes metric once "
                     "N views self-calibrate (−1: a third of the images, 5 to 100; 0: projective "
                     "throughout)")
      .def_readwrite("calibrated_fallback", &ReconstructOptions::calibrated_fallback,
                     "constant intrinsics: when self-calibration gives no model, a calibrated "
                     "start at the focal guess (ladder.focal_prior, else 1.2 · max(w, h)) — "
                     "status near-critical, the guess stated in ladder.fixed")
      .def_readwrite("ladder_min_track_views", &ReconstructOptions::ladder_min_track_views,
                     "the ladder fits the tracks seen in at least this many views when they hold "
                     "≥ 30 % of the observations and ≥ 30 of every view's; the others are placed "
                     "by its metric cameras after, within its outlier gate (2: every track)")
      .def_readwrite("ladder", &ReconstructOptions::ladder)
      .def_readwrite(
          "progress", &ReconstructOptions::progress,
          "None, or a callable (stage: str, done: int, total: int) called as stages start "
          "and as views are registered.");
  py::class_<ReconstructResult>(m, "ReconstructResult")
      .def_readonly("model", &ReconstructResult::model)
      .def_readonly("ladder", &ReconstructResult::ladder)
      .def_readonly("projective", &ReconstructResult::projective)
      .def_readonly("image_ids", &ReconstructResult::image_ids)
      .def_readonly("ladder_cameras", &ReconstructResult::ladder_cameras)
      .def_property_readonly("ladder_points",
                             [](const ReconstructResult& r) { return PointRows(r.ladder_points); })
      .def_property_readonly(
          "ladder_observations",
          [](const ReconstructResult& r) { return ObservationArrays(r.ladder_observations); },
          "(camera_idx, point_idx, xy) of the ladder's input.")
      .def_readonly("num_tracks", &ReconstructResult::num_tracks)
      .def_readonly("num_observations", &ReconstructResult::num_observations)
      .def_readonly("num_pairs", &ReconstructResult::num_pairs)
      .def_readonly("track_statistics", &ReconstructResult::track_statistics)
      .def_readonly("outlier_threshold", &ReconstructResult::outlier_threshold)
      .def_readonly("status", &ReconstructResult::status)
      .def("__repr__",
           [](const ReconstructResult& r) { return "<ReconstructResult " + r.status + ">"; });
  m.def("reconstruct_from_database", &ReconstructFromDatabase, "database"_a,
        py::arg_v("options", ReconstructOptions(), "ReconstructOptions()"));

  m.def("read_model", &ReadModel, "path"_a, "Reads a model folder (binary preferred, else text).");
  m.def("read_model_binary", &ReadModelBinary, "path"_a);
  m.def("read_model_text", &ReadModelText, "path"_a);
  m.def("write_model_binary", &WriteModelBinary, "model"_a, "path"_a);
  m.def("write_model_text", &WriteModelText, "model"_a, "path"_a);
}
