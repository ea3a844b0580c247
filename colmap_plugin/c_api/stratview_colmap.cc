// The C API over stratview::colmap (stratview_colmap.h).
#include "stratview/stratview_colmap.h"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "context.h"
#include "stratview/colmap/database.h"
#include "stratview/colmap/model.h"
#include "stratview/colmap/pipeline.h"

using stratview::c_api::Fail;
using stratview::c_api::Guard;

extern "C" {

void sv_reconstruct_options_init(sv_reconstruct_options* o) {
  if (!o) return;
  const stratview::colmap::ReconstructOptions d;
  o->struct_size = sizeof(sv_reconstruct_options);
  o->intrinsics = SV_INTRINSICS_CONSTANT;
  o->camera_model = static_cast<int>(d.camera_model);
  o->min_inliers = d.min_inliers;
  o->text_output = 0;
}

int sv_colmap_reconstruct(sv_context* ctx, const char* database_path, const char* output_path,
                          const sv_reconstruct_options* options) {
  static const char* kName = "sv_colmap_reconstruct";
  return Guard(ctx, kName, [&] {
    if (!database_path || !output_path) return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "NULL path");
    sv_reconstruct_options o;
    sv_reconstruct_options_init(&o);
    if (options) {
      if (options->struct_size < sizeof(size_t) || options->struct_size > sizeof(sv_reconstruct_options))
        return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "options->struct_size not set (call sv_reconstruct_options_init)");
      std::memcpy(&o, options, options->struct_size);  // an older caller's struct: its fields only
    }
    stratview::colmap::ReconstructOptions ro;
    ro.intrinsics = stratview::c_api::IntrinsicsName(o.intrinsics);
    if (ro.intrinsics.empty())
      return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "unknown intrinsics model " + std::to_string(o.intrinsics));
    if (!stratview::c_api::KnownCameraModel(o.camera_model))
      return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "unknown camera model " + std::to_string(o.camera_model));
    ro.camera_model = static_cast<stratview::CameraModel>(o.camera_model);
    ro.min_inliers = o.min_inliers;
    if (!std::ifstream(database_path, std::ios::binary))
      return Fail(ctx, kName, SV_ERROR_IO, std::string("cannot open the database '") + database_path + "'");
    stratview::colmap::Database db;
    try {
      db = stratview::colmap::ReadDatabase(database_path);
    } catch (const std::exception& e) {
      return Fail(ctx, kName, SV_ERROR_IO, e.what());
    }
    const stratview::colmap::ReconstructResult r = stratview::colmap::ReconstructFromDatabase(db, ro);
    if (r.status != "ok" && r.status != "near-critical")
      return Fail(ctx, kName, SV_ERROR_DEGENERATE, "no metric model: " + r.status + ": " + r.ladder.reason);
    try {
      std::filesystem::create_directories(output_path);
      if (o.text_output) stratview::colmap::WriteModelText(r.model, output_path);
      else stratview::colmap::WriteModelBinary(r.model, output_path);
    } catch (const std::exception& e) {
      return Fail(ctx, kName, SV_ERROR_IO, e.what());
    }
    return SV_OK;
  });
}

}  // extern "C"
