// The C API over stratview::core (stratview.h): argument checks, row-major copies, the
// exception → status boundary.
#include "stratview/stratview.h"

#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "context.h"
#include "stratview/camera/camera.h"
#include "stratview/invariants/space.h"
#include "stratview/metric/self_calibration.h"
#include "stratview/projective/two_view.h"

using stratview::c_api::Fail;
using stratview::c_api::Guard;

struct sv_upgrade_result {
  stratview::SelfCalibrationResult r;
  int status = SV_STATUS_FAILED;
  std::string report;
};

namespace {

stratview::Matrix3x4d CameraFromRowMajor(const double* p) {
  stratview::Matrix3x4d P;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) P(r, c) = p[4 * r + c];
  return P;
}

bool AllFinite(const double* a, size_t n) {
  for (size_t i = 0; i < n; ++i)
    if (!std::isfinite(a[i])) return false;
  return true;
}

static_assert(static_cast<int>(stratview::SelfCalibrationStatus::kOk) == SV_STATUS_OK &&
                  static_cast<int>(stratview::SelfCalibrationStatus::kNearCritical) == SV_STATUS_NEAR_CRITICAL &&
                  static_cast<int>(stratview::SelfCalibrationStatus::kCritical) == SV_STATUS_CRITICAL &&
                  static_cast<int>(stratview::SelfCalibrationStatus::kFailed) == SV_STATUS_FAILED,
              "SV_STATUS_* mirror SelfCalibrationStatus");

}  // namespace

extern "C" {

const char* sv_version(void) { return SV_VERSION_STRING; }

sv_context* sv_context_create(void) { return new (std::nothrow) sv_context(); }

void sv_context_destroy(sv_context* ctx) { delete ctx; }

const char* sv_context_last_error(const sv_context* ctx) {
  return ctx ? ctx->last_error.c_str() : "sv_context_last_error: NULL context";
}

int sv_fundamental_from_projections(sv_context* ctx, const double P1[12], const double P2[12], double F[9]) {
  return Guard(ctx, "sv_fundamental_from_projections", [&] {
    if (!P1 || !P2 || !F) return Fail(ctx, "sv_fundamental_from_projections", SV_ERROR_INVALID_ARGUMENT, "NULL array");
    if (!AllFinite(P1, 12) || !AllFinite(P2, 12))
      return Fail(ctx, "sv_fundamental_from_projections", SV_ERROR_INVALID_ARGUMENT, "a camera is not finite");
    const stratview::Matrix3x4d A = CameraFromRowMajor(P1), B = CameraFromRowMajor(P2);
    stratview::CheckCameraMatrix(A, "P1");  // rank < 3: not a camera (invalid argument)
    stratview::CheckCameraMatrix(B, "P2");
    Eigen::Matrix3d f;
    try {
      f = stratview::FundamentalFromProjections(A, B);
    } catch (const std::invalid_argument& e) {  // two cameras: only coincident centres are left
      return Fail(ctx, "sv_fundamental_from_projections", SV_ERROR_DEGENERATE, e.what());
    }
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) F[3 * r + c] = f(r, c);
    return SV_OK;
  });
}

int sv_six_point_invariants(sv_context* ctx, const double X[18], double invariants[3]) {
  return Guard(ctx, "sv_six_point_invariants", [&] {
    if (!X || !invariants) return Fail(ctx, "sv_six_point_invariants", SV_ERROR_INVALID_ARGUMENT, "NULL array");
    if (!AllFinite(X, 18)) return Fail(ctx, "sv_six_point_invariants", SV_ERROR_INVALID_ARGUMENT, "X is not finite");
    stratview::Vector4dList P;
    for (int i = 0; i < 6; ++i) P.emplace_back(X[3 * i], X[3 * i + 1], X[3 * i + 2], 1.0);
    Eigen::Vector3d v;
    try {
      v = stratview::SixPointInvariants(P);
    } catch (const std::invalid_argument& e) {
      // The only input left to refuse here is a degenerate configuration (coplanar points).
      return Fail(ctx, "sv_six_point_invariants", SV_ERROR_DEGENERATE, e.what());
    }
    for (int k = 0; k < 3; ++k) invariants[k] = v(k);
    return SV_OK;
  });
}

void sv_upgrade_options_init(sv_upgrade_options* o) {
  if (!o) return;
  const stratview::SelfCalibrationOptions d;
  o->struct_size = sizeof(sv_upgrade_options);
  o->intrinsics = SV_INTRINSICS_CONSTANT;
  o->camera_model = SV_CAMERA_PINHOLE;
  o->projective_refine = d.projective_refine ? 1 : 0;
  o->metric_refine = d.metric_refine ? 1 : 0;
  o->max_metric_rms_ratio = d.max_metric_rms_ratio;
}

int sv_upgrade(sv_context* ctx, size_t n_cameras, const double* cameras, size_t n_points, const double* points,
               size_t n_observations, const double* observations, const sv_upgrade_options* options,
               sv_upgrade_result** result) {
  static const char* kName = "sv_upgrade";
  return Guard(ctx, kName, [&] {
    if (!result) return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "NULL result pointer");
    *result = nullptr;
    if (!cameras) return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "NULL cameras");
    if (n_points > 0 && !points) return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "NULL points with n_points > 0");
    if (n_observations > 0 && !observations)
      return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "NULL observations with n_observations > 0");
    sv_upgrade_options o;
    sv_upgrade_options_init(&o);
    if (options) {
      if (options->struct_size < sizeof(size_t) || options->struct_size > sizeof(sv_upgrade_options))
        return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "options->struct_size not set (call sv_upgrade_options_init)");
      std::memcpy(&o, options, options->struct_size);  // an older caller's struct: its fields only
    }
    stratview::SelfCalibrationOptions so;
    so.intrinsics = stratview::c_api::IntrinsicsName(o.intrinsics);
    if (so.intrinsics.empty())
      return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "unknown intrinsics model " + std::to_string(o.intrinsics));
    if (!stratview::c_api::KnownCameraModel(o.camera_model))
      return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "unknown camera model " + std::to_string(o.camera_model));
    so.camera_model = static_cast<stratview::CameraModel>(o.camera_model);
    so.projective_refine = o.projective_refine != 0;
    so.metric_refine = o.metric_refine != 0;
    so.max_metric_rms_ratio = o.max_metric_rms_ratio;
    stratview::Matrix34dList Ps;
    for (size_t i = 0; i < n_cameras; ++i) Ps.push_back(CameraFromRowMajor(cameras + 12 * i));
    stratview::Vector4dList X;
    for (size_t j = 0; j < n_points; ++j) X.emplace_back(points[3 * j], points[3 * j + 1], points[3 * j + 2], 1.0);
    std::vector<stratview::Observation> obs;
    for (size_t k = 0; k < n_observations; ++k) {
      const double* row = observations + 4 * k;
      if (!AllFinite(row, 4) || row[0] < 0 || row[1] < 0 || row[0] != std::floor(row[0]) || row[1] != std::floor(row[1]))
        return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "observation " + std::to_string(k) + " is not (camera, point, x, y) with integer indices");
      obs.push_back({static_cast<int>(row[0]), static_cast<int>(row[1]), Eigen::Vector2d(row[2], row[3])});
    }
    auto out = std::make_unique<sv_upgrade_result>();
    out->r = stratview::SelfCalibrate(Ps, X, obs, so);  // throws std::invalid_argument for bad input
    out->status = static_cast<int>(out->r.status);  // SV_STATUS_* = SelfCalibrationStatus
    out->report = out->r.Report();
    *result = out.release();
    return SV_OK;
  });
}

int sv_upgrade_result_status(const sv_upgrade_result* result) {
  return result ? result->status : SV_ERROR_INVALID_ARGUMENT;
}

size_t sv_upgrade_result_num_cameras(const sv_upgrade_result* result) {
  if (!result || (result->status != SV_STATUS_OK && result->status != SV_STATUS_NEAR_CRITICAL)) return 0;
  return result->r.cameras.size();
}

int sv_upgrade_result_camera(const sv_upgrade_result* result, size_t i, double P[12], double K[9]) {
  if (!result || i >= sv_upgrade_result_num_cameras(result) || i >= result->r.A.size()) return SV_ERROR_INVALID_ARGUMENT;
  const auto& Pm = result->r.cameras[i];
  const Eigen::Matrix3d A = result->r.A[i] / result->r.A[i](2, 2);
  if (P)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) P[4 * r + c] = Pm(r, c);
  if (K)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) K[3 * r + c] = A(r, c);
  return SV_OK;
}

int sv_upgrade_result_point(const sv_upgrade_result* result, size_t j, double X[3]) {
  if (!result || !X || j >= result->r.points.size() || sv_upgrade_result_num_cameras(result) == 0)
    return SV_ERROR_INVALID_ARGUMENT;
  const Eigen::Vector4d& p = result->r.points[j];
  if (p(3) == 0.0) return SV_ERROR_DEGENERATE;
  for (int k = 0; k < 3; ++k) X[k] = p(k) / p(3);
  return SV_OK;
}

double sv_upgrade_result_metric_rms(const sv_upgrade_result* result) { return result ? result->r.metric_rms : -1.0; }
double sv_upgrade_result_projective_rms(const sv_upgrade_result* result) {
  return result ? result->r.projective_rms : -1.0;
}
const char* sv_upgrade_result_reason(const sv_upgrade_result* result) { return result ? result->r.reason.c_str() : ""; }
const char* sv_upgrade_result_report(const sv_upgrade_result* result) { return result ? result->report.c_str() : ""; }
void sv_upgrade_result_destroy(sv_upgrade_result* result) { delete result; }

}  // extern "C"
