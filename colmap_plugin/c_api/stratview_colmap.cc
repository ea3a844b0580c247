// The C API over stratview::colmap (stratview_colmap.h).
#include "stratview/stratview_colmap.h"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "context.h"
#include "stratview/colmap/database.h"
#include "stratview/colmap/model.h"
#include "stratview/colmap/pipeline.h"

using stratview::c_api::Fail;
using stratview::c_api::Guard;

struct sv_colmap_model {
  stratview::colmap::Model model;
};

struct sv_colmap_database {
  stratview::colmap::Database db;
};

namespace {

// A COLMAP folder or file read, with its failures as SV_ERROR_IO.
template <typename F>
int ReadOrIo(sv_context* ctx, const char* name, F&& read) {
  try {
    read();
  } catch (const std::exception& e) {
    return Fail(ctx, name, SV_ERROR_IO, e.what());
  }
  return SV_OK;
}

int WriteModel(sv_context* ctx, const char* name, const stratview::colmap::Model& m,
               const char* path, bool text) {
  try {
    std::filesystem::create_directories(path);
    if (text)
      stratview::colmap::WriteModelText(m, path);
    else
      stratview::colmap::WriteModelBinary(m, path);
  } catch (const std::exception& e) {
    return Fail(ctx, name, SV_ERROR_IO, e.what());
  }
  return SV_OK;
}

}  // namespace

extern "C" {

void sv_reconstruct_options_init(sv_reconstruct_options* o) {
  if (!o) return;
  const stratview::colmap::ReconstructOptions d;
  o->struct_size = sizeof(sv_reconstruct_options);
  o->intrinsics = SV_INTRINSICS_CONSTANT;
  o->camera_model = static_cast<int>(d.camera_model);
  o->min_inliers = d.min_inliers;
  o->text_output = 0;
  o->max_reprojection_error = d.outlier_threshold;
  o->metric_after_views = d.metric_after_views;
  o->calibrated_fallback = d.calibrated_fallback ? 1 : 0;
  o->ladder_min_track_views = d.ladder_min_track_views;
  o->distortion_rung = d.ladder.distortion_rung ? 1 : 0;
}

int sv_colmap_reconstruct(sv_context* ctx, const char* database_path, const char* output_path,
                          const sv_reconstruct_options* options) {
  static const char* kName = "sv_colmap_reconstruct";
  return Guard(ctx, kName, [&] {
    if (!database_path || !output_path)
      return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "NULL path");
    sv_reconstruct_options o;
    stratview::colmap::ReconstructOptions ro;
    const int rc = stratview::c_api::ReadModeOptions(ctx, kName, options, o,
                                                     sv_reconstruct_options_init, &ro.intrinsics);
    if (rc != SV_OK) return rc;
    ro.camera_model = static_cast<stratview::CameraModel>(o.camera_model);
    ro.min_inliers = o.min_inliers;
    ro.outlier_threshold = o.max_reprojection_error;
    ro.metric_after_views = o.metric_after_views;
    ro.calibrated_fallback = o.calibrated_fallback != 0;
    ro.ladder_min_track_views = o.ladder_min_track_views;
    ro.ladder.distortion_rung = o.distortion_rung != 0;
    ro.Check();  // std::invalid_argument → SV_ERROR_INVALID_ARGUMENT, before any I/O
    if (!std::ifstream(database_path, std::ios::binary))
      return Fail(ctx, kName, SV_ERROR_IO,
                  std::string("cannot open the database '") + database_path + "'");
    stratview::colmap::Database db;
    try {
      db = stratview::colmap::ReadDatabase(database_path);
    } catch (const std::exception& e) {
      return Fail(ctx, kName, SV_ERROR_IO, e.what());
    }
    const stratview::colmap::ReconstructResult r =
        stratview::colmap::ReconstructFromDatabase(db, ro);
    if (r.status != "ok" && r.status != "near-critical")
      return Fail(ctx, kName, SV_ERROR_DEGENERATE,
                  "no metric model: " + r.status + ": " + r.ladder.reason);
    return WriteModel(ctx, kName, r.model, output_path, o.text_output != 0);
  });
}

void sv_colmap_upgrade_options_init(sv_colmap_upgrade_options* o) {
  if (!o) return;
  const stratview::colmap::UpgradeOptions d;
  o->struct_size = sizeof(sv_colmap_upgrade_options);
  o->intrinsics = SV_INTRINSICS_CONSTANT;
  o->camera_model = static_cast<int>(d.camera_model);
  o->seed = d.seed;
  o->text_output = 0;
  o->distortion_rung = d.ladder.distortion_rung ? 1 : 0;
}

int sv_colmap_upgrade(sv_context* ctx, const char* input_path, const char* output_path,
                      const sv_colmap_upgrade_options* options) {
  static const char* kName = "sv_colmap_upgrade";
  return Guard(ctx, kName, [&] {
    if (!input_path || !output_path)
      return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "NULL path");
    sv_colmap_upgrade_options o;
    stratview::colmap::UpgradeOptions uo;
    int rc = stratview::c_api::ReadModeOptions(ctx, kName, options, o,
                                               sv_colmap_upgrade_options_init, &uo.intrinsics);
    if (rc != SV_OK) return rc;
    uo.camera_model = static_cast<stratview::CameraModel>(o.camera_model);
    uo.seed = o.seed;
    uo.ladder.distortion_rung = o.distortion_rung != 0;
    stratview::colmap::Model m;
    rc = ReadOrIo(ctx, kName, [&] { m = stratview::colmap::ReadModel(input_path); });
    if (rc != SV_OK) return rc;
    const stratview::colmap::UpgradeResult r = stratview::colmap::UpgradeModel(m, uo);
    if (!r.ladder.HasMetricModel())
      return Fail(ctx, kName, SV_ERROR_DEGENERATE,
                  std::string("no metric model: ") +
                      stratview::SelfCalibrationStatusName(r.ladder.status) + ": " +
                      r.ladder.reason);
    return WriteModel(ctx, kName, r.model, output_path, o.text_output != 0);
  });
}

int sv_colmap_model_read(sv_context* ctx, const char* path, sv_colmap_model** model) {
  static const char* kName = "sv_colmap_model_read";
  return Guard(ctx, kName, [&] {
    if (!path || !model) return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "NULL argument");
    *model = nullptr;
    auto out = std::make_unique<sv_colmap_model>();
    const int rc = ReadOrIo(ctx, kName, [&] { out->model = stratview::colmap::ReadModel(path); });
    if (rc == SV_OK) *model = out.release();
    return rc;
  });
}

int sv_colmap_model_write(sv_context* ctx, const sv_colmap_model* model, const char* path,
                          int text) {
  static const char* kName = "sv_colmap_model_write";
  return Guard(ctx, kName, [&] {
    if (!model || !path) return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "NULL argument");
    return WriteModel(ctx, kName, model->model, path, text != 0);
  });
}

size_t sv_colmap_model_num_images(const sv_colmap_model* model) {
  return model ? model->model.images.size() : 0;
}
size_t sv_colmap_model_num_points(const sv_colmap_model* model) {
  return model ? model->model.points3D.size() : 0;
}

int sv_colmap_model_image(const sv_colmap_model* model, size_t i, const char** name, double P[12],
                          double K[9]) {
  if (!model || i >= model->model.images.size()) return SV_ERROR_INVALID_ARGUMENT;
  const stratview::colmap::Image& im = model->model.images[i];
  if (name) *name = im.name.c_str();
  if (P || K) {
    Eigen::Matrix3d A;
    try {
      A = model->model.CameraById(im.camera_id).PinholeIntrinsics();
    } catch (const std::exception&) {
      return SV_ERROR_INVALID_ARGUMENT;  // no pinhole core (e.g. EQUIRECTANGULAR), or no camera
    }
    Eigen::Matrix<double, 3, 4> Rt;
    Rt << im.Rotation(), im.tvec;
    const Eigen::Matrix<double, 3, 4> M = A * Rt;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4 && P; ++c) P[4 * r + c] = M(r, c);
      for (int c = 0; c < 3 && K; ++c) K[3 * r + c] = A(r, c);
    }
  }
  return SV_OK;
}

int sv_colmap_model_point(const sv_colmap_model* model, size_t j, double X[3],
                          size_t* track_length) {
  if (!model || j >= model->model.points3D.size()) return SV_ERROR_INVALID_ARGUMENT;
  const auto& p = model->model.points3D[j];
  if (X)
    for (int k = 0; k < 3; ++k) X[k] = p.xyz(k);
  if (track_length) *track_length = p.track.size();
  return SV_OK;
}

void sv_colmap_model_destroy(sv_colmap_model* model) { delete model; }

int sv_colmap_database_read(sv_context* ctx, const char* path, sv_colmap_database** database) {
  static const char* kName = "sv_colmap_database_read";
  return Guard(ctx, kName, [&] {
    if (!path || !database) return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "NULL argument");
    *database = nullptr;
    if (!std::ifstream(path, std::ios::binary))
      return Fail(ctx, kName, SV_ERROR_IO, std::string("cannot open the database '") + path + "'");
    auto out = std::make_unique<sv_colmap_database>();
    const int rc = ReadOrIo(ctx, kName, [&] { out->db = stratview::colmap::ReadDatabase(path); });
    if (rc == SV_OK) *database = out.release();
    return rc;
  });
}

size_t sv_colmap_database_num_images(const sv_colmap_database* d) {
  return d ? d->db.images.size() : 0;
}
size_t sv_colmap_database_num_two_view_geometries(const sv_colmap_database* d) {
  return d ? d->db.two_view_geometries.size() : 0;
}

int sv_colmap_database_image(const sv_colmap_database* d, size_t i, const char** name,
                             unsigned int* image_id, size_t* num_keypoints) {
  if (!d || i >= d->db.images.size()) return SV_ERROR_INVALID_ARGUMENT;
  const auto& im = d->db.images[i];
  if (name) *name = im.name.c_str();
  if (image_id) *image_id = im.image_id;
  if (num_keypoints) {
    const auto it = d->db.keypoints.find(im.image_id);
    *num_keypoints = it == d->db.keypoints.end() ? 0 : it->second.size();
  }
  return SV_OK;
}

void sv_colmap_database_destroy(sv_colmap_database* database) { delete database; }

}  // extern "C"
