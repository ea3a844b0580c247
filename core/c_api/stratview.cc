// The C API over stratview::core (stratview.h): argument checks, row-major copies, the
// exception → status boundary.
#include "stratview/stratview.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "context.h"
#include "stratview/affine/chirality.h"
#include "stratview/affine/infinity_homography.h"
#include "stratview/affine/propagation.h"
#include "stratview/base/check.h"
#include "stratview/camera/camera.h"
#include "stratview/invariants/plane.h"
#include "stratview/invariants/space.h"
#include "stratview/invariants/transfer.h"
#include "stratview/invariants/uncertainty.h"
#include "stratview/metric/absolute_pose.h"
#include "stratview/metric/composition.h"
#include "stratview/metric/euclidean.h"
#include "stratview/metric/self_calibration.h"
#include "stratview/projective/multi_view.h"
#include "stratview/projective/tracks.h"
#include "stratview/projective/two_view.h"
#include "stratview/recognition/index.h"

using stratview::c_api::Fail;
using stratview::c_api::Guard;
using stratview::c_api::ReadOptions;

struct sv_upgrade_result {
  stratview::SelfCalibrationResult r;
  int status = SV_STATUS_FAILED;
  std::string report;
};

struct sv_index {
  stratview::InvariantIndex index;
};

struct sv_query_result {
  stratview::QueryResult r;
};

struct sv_tracks {
  std::vector<std::vector<int>> tracks;
  stratview::TrackStatistics stats;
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

template <typename M>
void ToRowMajor(const M& m, double* out) {
  if (!out) return;
  for (int r = 0; r < m.rows(); ++r)
    for (int c = 0; c < m.cols(); ++c) out[m.cols() * r + c] = m(r, c);
}

// The input covariance: the caller's (n × n row-major; finite and symmetric) or σ² I.
Eigen::MatrixXd InputCovariance(int n, const double* cov, double sigma) {
  if (!cov) {
    STRATVIEW_CHECK(std::isfinite(sigma) && sigma >= 0,
                    "sigma must be finite and ≥ 0, got " << sigma);
    return stratview::IsotropicCovariance(n, sigma);
  }
  Eigen::MatrixXd C(n, n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) C(r, c) = cov[n * r + c];
  STRATVIEW_CHECK(C.allFinite(), "input_covariance is not finite");
  STRATVIEW_CHECK((C - C.transpose()).norm() <= 1e-12 * std::max(1.0, C.norm()),
                  "input_covariance is not symmetric");
  return C;
}

// Runs f, turning std::invalid_argument — what the core throws for degenerate configurations once
// the arguments were checked — into SV_ERROR_DEGENERATE.
template <typename F>
int Degenerate(sv_context* ctx, const char* name, F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return Fail(ctx, name, SV_ERROR_DEGENERATE, e.what());
  }
  return SV_OK;
}

stratview::Stratum IndexLevel(int level) {
  switch (level) {
    case SV_LEVEL_PROJECTIVE:
      return stratview::Stratum::projective;
    case SV_LEVEL_AFFINE:
      return stratview::Stratum::affine;
    case SV_LEVEL_EUCLIDEAN:
      return stratview::Stratum::similarity;
    default:
      stratview::ThrowInvalid("unknown level " + std::to_string(level));
  }
}

stratview::Vector3dList ImagePoints(const Eigen::VectorXd& v) {
  stratview::Vector3dList p;
  for (int i = 0; i + 1 < v.size(); i += 2) p.emplace_back(v(i), v(i + 1), 1.0);
  return p;
}

stratview::Vector4dList SpacePoints(const Eigen::VectorXd& v) {
  stratview::Vector4dList p;
  for (int i = 0; i + 2 < v.size(); i += 3) p.emplace_back(v(i), v(i + 1), v(i + 2), 1.0);
  return p;
}

// Invariants f of the flat input x (n values) with or without covariance (k outputs).
int Invariants(sv_context* ctx, const char* name, const double* x, int n,
               const stratview::FlatFunction& f, bool with_cov, const double* cov, double sigma,
               double* invariants, double* covariance, int k) {
  if (!x || !invariants) return Fail(ctx, name, SV_ERROR_INVALID_ARGUMENT, "NULL array");
  if (!AllFinite(x, static_cast<size_t>(n)))
    return Fail(ctx, name, SV_ERROR_INVALID_ARGUMENT, "the points are not finite");
  const Eigen::VectorXd v = Eigen::Map<const Eigen::VectorXd>(x, n);
  Eigen::VectorXd value;
  Eigen::MatrixXd c;
  const Eigen::MatrixXd C =
      with_cov ? InputCovariance(n, cov, sigma) : Eigen::MatrixXd();  // bad: invalid argument
  const int rc = Degenerate(ctx, name, [&] {
    if (with_cov) {
      const stratview::Uncertain u = stratview::PropagateCovariance(f, v, C);
      value = u.value;
      c = u.covariance;
    } else {
      value = f(v);
    }
  });
  if (rc != SV_OK) return rc;
  for (int i = 0; i < k; ++i) invariants[i] = value(i);
  if (with_cov && covariance) ToRowMajor(c, covariance);
  return SV_OK;
}

const stratview::FlatFunction kFive = [](const Eigen::VectorXd& v) -> Eigen::VectorXd {
  return stratview::FivePointInvariants(ImagePoints(v));
};
const stratview::FlatFunction kSix = [](const Eigen::VectorXd& v) -> Eigen::VectorXd {
  return stratview::SixPointInvariants(SpacePoints(v));
};

bool QueryOptionsOf(const sv_query_options* given, stratview::QueryOptions& q) {
  sv_query_options o;
  if (!ReadOptions(given, o, sv_query_options_init)) return false;
  q.top_k = o.top_k;
  q.tolerance_sigmas = o.tolerance_sigmas;
  q.accept_log_lr = o.accept_log_lr;
  q.max_models = o.max_models;
  q.max_votes_per_code = o.max_votes_per_code;
  q.max_hits_per_code = o.max_hits_per_code;
  q.affine_deviation = o.affine_deviation;
  return true;
}

// n × 4 rows (camera, point, x, y) as observations; SV_ERROR_INVALID_ARGUMENT (reported) for a
// row that is not finite or whose indices are not non-negative integers.
int ReadObservations(sv_context* ctx, const char* name, size_t n, const double* rows,
                     std::vector<stratview::Observation>* obs) {
  for (size_t k = 0; k < n; ++k) {
    const double* row = rows + 4 * k;
    if (!AllFinite(row, 4) || row[0] < 0 || row[1] < 0 || row[0] != std::floor(row[0]) ||
        row[1] != std::floor(row[1]))
      return Fail(ctx, name, SV_ERROR_INVALID_ARGUMENT,
                  "observation " + std::to_string(k) +
                      " is not (camera, point, x, y) with integer indices");
    obs->push_back(
        {static_cast<int>(row[0]), static_cast<int>(row[1]), Eigen::Vector2d(row[2], row[3])});
  }
  return SV_OK;
}

static_assert(static_cast<int>(stratview::SelfCalibrationStatus::kOk) == SV_STATUS_OK &&
                  static_cast<int>(stratview::SelfCalibrationStatus::kNearCritical) ==
                      SV_STATUS_NEAR_CRITICAL &&
                  static_cast<int>(stratview::SelfCalibrationStatus::kCritical) ==
                      SV_STATUS_CRITICAL &&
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

int sv_fundamental_from_projections(sv_context* ctx, const double P1[12], const double P2[12],
                                    double F[9]) {
  return Guard(ctx, "sv_fundamental_from_projections", [&] {
    if (!P1 || !P2 || !F)
      return Fail(ctx, "sv_fundamental_from_projections", SV_ERROR_INVALID_ARGUMENT, "NULL array");
    if (!AllFinite(P1, 12) || !AllFinite(P2, 12))
      return Fail(ctx, "sv_fundamental_from_projections", SV_ERROR_INVALID_ARGUMENT,
                  "a camera is not finite");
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

int sv_absolute_pose(sv_context* ctx, const double K[9], const double distortion[4], size_t n,
                     const double* X, const double* x, double max_error, double R[9], double t[3],
                     unsigned char* inlier, size_t* num_inliers) {
  static const char* const kName = "sv_absolute_pose";
  return Guard(ctx, kName, [&] {
    if (!K || !X || !x || !R || !t)
      return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "NULL array");
    if (n < 4) return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "need at least 4 points");
    Eigen::Matrix3d A;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) A(r, c) = K[3 * r + c];
    Eigen::Vector4d d = Eigen::Vector4d::Zero();
    if (distortion) d = Eigen::Vector4d(distortion[0], distortion[1], distortion[2], distortion[3]);
    stratview::Vector3dList P(n);
    stratview::Vector2dList p(n);
    for (size_t i = 0; i < n; ++i)
      P[i] = Eigen::Vector3d(X[3 * i], X[3 * i + 1], X[3 * i + 2]),
      p[i] = Eigen::Vector2d(x[2 * i], x[2 * i + 1]);
    stratview::AbsolutePoseOptions o;
    if (max_error > 0.0) o.max_error = max_error;
    const auto r = stratview::EstimateAbsolutePose(A, d, P, p, o);  // bad input throws: invalid
    if (!r) return Fail(ctx, kName, SV_ERROR_DEGENERATE, "no pose has four inliers");
    for (int a = 0; a < 3; ++a) {
      t[a] = r->pose.t(a);
      for (int b = 0; b < 3; ++b) R[3 * a + b] = r->pose.R(a, b);
    }
    if (inlier)
      for (size_t i = 0; i < n; ++i) inlier[i] = r->inlier[i] ? 1 : 0;
    if (num_inliers) *num_inliers = static_cast<size_t>(r->num_inliers);
    return SV_OK;
  });
}

int sv_six_point_invariants(sv_context* ctx, const double X[18], double invariants[3]) {
  return Guard(ctx, "sv_six_point_invariants", [&] {
    if (!X || !invariants)
      return Fail(ctx, "sv_six_point_invariants", SV_ERROR_INVALID_ARGUMENT, "NULL array");
    if (!AllFinite(X, 18))
      return Fail(ctx, "sv_six_point_invariants", SV_ERROR_INVALID_ARGUMENT, "X is not finite");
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
  o->verified_modulus_starts = d.verified_modulus_starts;
  o->hypotheses_refined = d.hypotheses_refined;
  o->screen_iterations = d.screen_iterations;
  o->screen_points_per_view = d.screen_points_per_view;
  o->modulus_num_starts = d.modulus.num_starts;
  o->modulus_max_moduli_ratio = d.modulus.max_moduli_ratio;
  o->modulus_give_up_starts = d.modulus_give_up_starts;
  o->predict_rungs = d.predict_rungs ? 1 : 0;
  o->trust_region_radius = d.trust_region_radius;
  o->calibration_points_per_view = d.calibration_points_per_view;
  o->distortion_rung = d.distortion_rung ? 1 : 0;
}

int sv_upgrade(sv_context* ctx, size_t n_cameras, const double* cameras, size_t n_points,
               const double* points, size_t n_observations, const double* observations,
               const sv_upgrade_options* options, sv_upgrade_result** result) {
  static const char* kName = "sv_upgrade";
  return Guard(ctx, kName, [&] {
    if (!result) return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "NULL result pointer");
    *result = nullptr;
    if (!cameras) return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "NULL cameras");
    if (n_points > 0 && !points)
      return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "NULL points with n_points > 0");
    if (n_observations > 0 && !observations)
      return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT,
                  "NULL observations with n_observations > 0");
    sv_upgrade_options o;
    stratview::SelfCalibrationOptions so;
    const int rc = stratview::c_api::ReadModeOptions(ctx, kName, options, o,
                                                     sv_upgrade_options_init, &so.intrinsics);
    if (rc != SV_OK) return rc;
    so.camera_model = static_cast<stratview::CameraModel>(o.camera_model);
    so.projective_refine = o.projective_refine != 0;
    so.metric_refine = o.metric_refine != 0;
    so.max_metric_rms_ratio = o.max_metric_rms_ratio;
    so.verified_modulus_starts = o.verified_modulus_starts;
    so.hypotheses_refined = o.hypotheses_refined;
    so.screen_iterations = o.screen_iterations;
    so.screen_points_per_view = o.screen_points_per_view;
    so.modulus.num_starts = o.modulus_num_starts;
    so.modulus.max_moduli_ratio = o.modulus_max_moduli_ratio;
    so.modulus_give_up_starts = o.modulus_give_up_starts;
    so.predict_rungs = o.predict_rungs != 0;
    so.trust_region_radius = o.trust_region_radius;
    so.calibration_points_per_view = o.calibration_points_per_view;
    so.distortion_rung = o.distortion_rung != 0;
    stratview::Matrix34dList Ps;
    for (size_t i = 0; i < n_cameras; ++i) Ps.push_back(CameraFromRowMajor(cameras + 12 * i));
    stratview::Vector4dList X;
    for (size_t j = 0; j < n_points; ++j)
      X.emplace_back(points[3 * j], points[3 * j + 1], points[3 * j + 2], 1.0);
    std::vector<stratview::Observation> obs;
    if (const int orc = ReadObservations(ctx, kName, n_observations, observations, &obs);
        orc != SV_OK)
      return orc;
    auto out = std::make_unique<sv_upgrade_result>();
    out->r =
        stratview::SelfCalibrate(Ps, X, obs, so);   // throws std::invalid_argument for bad input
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
  if (!result || (result->status != SV_STATUS_OK && result->status != SV_STATUS_NEAR_CRITICAL))
    return 0;
  return result->r.cameras.size();
}

int sv_upgrade_result_camera(const sv_upgrade_result* result, size_t i, double P[12], double K[9]) {
  if (!result || i >= sv_upgrade_result_num_cameras(result) || i >= result->r.A.size())
    return SV_ERROR_INVALID_ARGUMENT;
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

double sv_upgrade_result_metric_rms(const sv_upgrade_result* result) {
  return result ? result->r.metric_rms : -1.0;
}
double sv_upgrade_result_projective_rms(const sv_upgrade_result* result) {
  return result ? result->r.projective_rms : -1.0;
}

double sv_upgrade_result_focal_uncertainty(const sv_upgrade_result* result) {
  return result ? result->r.focal_uncertainty : -1.0;
}
int sv_upgrade_result_principal_point_uncertainty(const sv_upgrade_result* result,
                                                  double sigma[2]) {
  if (!result || !sigma) return SV_ERROR_INVALID_ARGUMENT;
  sigma[0] = result->r.principal_point_uncertainty(0);
  sigma[1] = result->r.principal_point_uncertainty(1);
  return SV_OK;
}
const char* sv_upgrade_result_reason(const sv_upgrade_result* result) {
  return result ? result->r.reason.c_str() : "";
}
const char* sv_upgrade_result_report(const sv_upgrade_result* result) {
  return result ? result->report.c_str() : "";
}
void sv_upgrade_result_destroy(sv_upgrade_result* result) { delete result; }

int sv_canonical_two_view(sv_context* ctx, int level, const double P1[12], const double P2[12],
                          double first[12], double second[12], double T[16]) {
  static const char* kName = "sv_canonical_two_view";
  return Guard(ctx, kName, [&] {
    if (!P1 || !P2) return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "NULL camera");
    if (!AllFinite(P1, 12) || !AllFinite(P2, 12))
      return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "a camera is not finite");
    if (level < SV_LEVEL_PROJECTIVE || level > SV_LEVEL_EUCLIDEAN)
      return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "unknown level " + std::to_string(level));
    const stratview::Matrix3x4d A = CameraFromRowMajor(P1), B = CameraFromRowMajor(P2);
    stratview::CheckCameraMatrix(A, "P1");
    stratview::CheckCameraMatrix(B, "P2");
    stratview::Matrix3x4d f, g;
    Eigen::Matrix4d t;
    const int rc = Degenerate(ctx, kName, [&] {
      if (level == SV_LEVEL_PROJECTIVE) {
        const auto c = stratview::CanonicalProjective(A, B);
        f = c.first, g = c.second, t = c.T;
      } else if (level == SV_LEVEL_AFFINE) {
        const auto c = stratview::CanonicalAffine(A, B);
        f = c.first, g = c.second, t = c.T;
      } else {
        const auto c = stratview::CanonicalEuclidean(A, B);
        f = c.first, g = c.second, t = c.T;
      }
    });
    if (rc != SV_OK) return rc;
    ToRowMajor(f, first);
    ToRowMajor(g, second);
    ToRowMajor(t, T);
    return SV_OK;
  });
}

int sv_canonical_n_view(sv_context* ctx, int level, size_t n, const double* cameras,
                        double* canonical, double T[16]) {
  static const char* kName = "sv_canonical_n_view";
  return Guard(ctx, kName, [&] {
    if (!cameras) return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "NULL cameras");
    if (n < 2)
      return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT,
                  "needs at least 2 cameras, got " + std::to_string(n));
    if (!AllFinite(cameras, 12 * n))
      return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "a camera is not finite");
    if (level < SV_LEVEL_PROJECTIVE || level > SV_LEVEL_EUCLIDEAN)
      return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "unknown level " + std::to_string(level));
    stratview::Matrix34dList Ps;
    for (size_t i = 0; i < n; ++i) {
      Ps.push_back(CameraFromRowMajor(cameras + 12 * i));
      stratview::CheckCameraMatrix(Ps.back(), "camera");
    }
    stratview::Matrix34dList out;
    Eigen::Matrix4d t;
    const int rc = Degenerate(ctx, kName, [&] {
      if (level == SV_LEVEL_PROJECTIVE) {
        const auto c = stratview::CanonicalProjectiveNView(Ps);
        out = c.cameras, t = c.T;
      } else if (level == SV_LEVEL_AFFINE) {
        const auto c = stratview::CanonicalAffineNViewFromProjections(Ps);
        out = c.cameras, t = c.T;
      } else {
        const auto c = stratview::CanonicalEuclideanNViewFromProjections(Ps);
        out = c.cameras, t = c.T;
      }
    });
    if (rc != SV_OK) return rc;
    if (canonical)
      for (size_t i = 0; i < n; ++i) ToRowMajor(out[i], canonical + 12 * i);
    ToRowMajor(t, T);
    return SV_OK;
  });
}

int sv_check_quasi_affine(sv_context* ctx, size_t n_cameras, const double* cameras, size_t n_points,
                          const double* points, size_t n_observations, const double* observations,
                          const double plane[4], int* points_counted, int* point_violations,
                          int* camera_violations) {
  static const char* kName = "sv_check_quasi_affine";
  return Guard(ctx, kName, [&] {
    if (!cameras || !points || !observations || !plane)
      return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT,
                  "NULL cameras, points, observations or plane");
    if (!AllFinite(cameras, 12 * n_cameras) || !AllFinite(points, 4 * n_points) ||
        !AllFinite(plane, 4))
      return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT,
                  "a camera, point or the plane is not finite");
    stratview::Matrix34dList Ps;
    for (size_t i = 0; i < n_cameras; ++i) Ps.push_back(CameraFromRowMajor(cameras + 12 * i));
    stratview::Vector4dList X;
    for (size_t j = 0; j < n_points; ++j)
      X.emplace_back(points[4 * j], points[4 * j + 1], points[4 * j + 2], points[4 * j + 3]);
    std::vector<stratview::Observation> obs;
    if (const int rc = ReadObservations(ctx, kName, n_observations, observations, &obs);
        rc != SV_OK)
      return rc;
    const stratview::QuasiAffineCheck q = stratview::CheckQuasiAffine(
        Ps, X, obs, Eigen::Vector4d(plane[0], plane[1], plane[2], plane[3]));
    if (points_counted) *points_counted = q.points;
    if (point_violations) *point_violations = q.point_violations;
    if (camera_violations) *camera_violations = q.camera_violations;
    return SV_OK;
  });
}

int sv_five_point_invariants(sv_context* ctx, const double x[10], double invariants[2]) {
  return Guard(ctx, "sv_five_point_invariants", [&] {
    return Invariants(ctx, "sv_five_point_invariants", x, 10, kFive, false, nullptr, 0, invariants,
                      nullptr, 2);
  });
}

int sv_five_point_invariants_with_covariance(sv_context* ctx, const double x[10],
                                             const double* input_covariance, double sigma,
                                             double invariants[2], double covariance[4]) {
  static const char* kName = "sv_five_point_invariants_with_covariance";
  return Guard(ctx, kName, [&] {
    return Invariants(ctx, kName, x, 10, kFive, true, input_covariance, sigma, invariants,
                      covariance, 2);
  });
}

int sv_six_point_invariants_with_covariance(sv_context* ctx, const double X[18],
                                            const double* input_covariance, double sigma,
                                            double invariants[3], double covariance[9]) {
  static const char* kName = "sv_six_point_invariants_with_covariance";
  return Guard(ctx, kName, [&] {
    return Invariants(ctx, kName, X, 18, kSix, true, input_covariance, sigma, invariants,
                      covariance, 3);
  });
}

int sv_epipolar_transfer(sv_context* ctx, const double F13[9], const double F23[9],
                         const double x1[2], const double x2[2], double x3[2]) {
  static const char* kName = "sv_epipolar_transfer";
  return Guard(ctx, kName, [&] {
    if (!F13 || !F23 || !x1 || !x2 || !x3)
      return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "NULL array");
    if (!AllFinite(F13, 9) || !AllFinite(F23, 9) || !AllFinite(x1, 2) || !AllFinite(x2, 2))
      return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "an input is not finite");
    const Eigen::Matrix3d A = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(F13);
    const Eigen::Matrix3d B = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(F23);
    const stratview::TransferPoint t = stratview::EpipolarTransfer(
        A, B, Eigen::Vector3d(x1[0], x1[1], 1), Eigen::Vector3d(x2[0], x2[1], 1));
    if (t.degenerate || t.x(2) == 0.0)
      return Fail(ctx, kName, SV_ERROR_DEGENERATE, t.reason.empty() ? "degenerate" : t.reason);
    x3[0] = t.x(0) / t.x(2);
    x3[1] = t.x(1) / t.x(2);
    return SV_OK;
  });
}

int sv_trifocal_transfer(sv_context* ctx, const double P1[12], const double P2[12],
                         const double P3[12], const double x1[2], const double x2[2],
                         double x3[2]) {
  static const char* kName = "sv_trifocal_transfer";
  return Guard(ctx, kName, [&] {
    if (!P1 || !P2 || !P3 || !x1 || !x2 || !x3)
      return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "NULL array");
    if (!AllFinite(P1, 12) || !AllFinite(P2, 12) || !AllFinite(P3, 12) || !AllFinite(x1, 2) ||
        !AllFinite(x2, 2))
      return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "an input is not finite");
    const stratview::Matrix3x4d A = CameraFromRowMajor(P1), B = CameraFromRowMajor(P2),
                                C = CameraFromRowMajor(P3);
    stratview::CheckCameraMatrix(A, "P1");
    stratview::CheckCameraMatrix(B, "P2");
    stratview::CheckCameraMatrix(C, "P3");
    stratview::TransferPoint t;
    const int rc = Degenerate(ctx, kName, [&] {
      t = stratview::TrifocalTransfer(stratview::TrifocalTensorFromCameras(A, B, C),
                                      Eigen::Vector3d(x1[0], x1[1], 1),
                                      Eigen::Vector3d(x2[0], x2[1], 1));
    });
    if (rc != SV_OK) return rc;
    if (t.degenerate || t.x(2) == 0.0)
      return Fail(ctx, kName, SV_ERROR_DEGENERATE, t.reason.empty() ? "degenerate" : t.reason);
    x3[0] = t.x(0) / t.x(2);
    x3[1] = t.x(1) / t.x(2);
    return SV_OK;
  });
}

void sv_index_options_init(sv_index_options* o) {
  if (!o) return;
  const stratview::IndexOptions d;
  o->struct_size = sizeof(sv_index_options);
  o->kind = SV_INDEX_PLANE;
  o->level = SV_LEVEL_PROJECTIVE;
  o->sigma = d.sigma;
  o->structure = SV_INDEX_KDTREE;
  o->group = d.group;
  o->neighbours = d.neighbours;
  o->local_affine = d.local_affine ? 1 : 0;
}

int sv_index_create(sv_context* ctx, const sv_index_options* options, sv_index** index) {
  static const char* kName = "sv_index_create";
  return Guard(ctx, kName, [&] {
    if (!index) return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "NULL index pointer");
    *index = nullptr;
    sv_index_options o;
    if (!ReadOptions(options, o, sv_index_options_init))
      return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT,
                  "options->struct_size not set (call sv_index_options_init)");
    if (o.kind != SV_INDEX_PLANE && o.kind != SV_INDEX_SPACE)
      return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT,
                  "unknown index kind " + std::to_string(o.kind));
    if (o.structure != SV_INDEX_KDTREE && o.structure != SV_INDEX_HASH)
      return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT,
                  "unknown index structure " + std::to_string(o.structure));
    stratview::IndexOptions io;
    io.kind = o.kind == SV_INDEX_PLANE ? stratview::IndexKind::plane : stratview::IndexKind::space;
    io.level = IndexLevel(o.level);
    io.sigma = o.sigma;
    io.structure = o.structure == SV_INDEX_KDTREE ? stratview::IndexStructure::kdtree
                                                  : stratview::IndexStructure::hash;
    io.group = o.group;
    io.neighbours = o.neighbours;
    io.local_affine = o.local_affine != 0;
    *index = new sv_index{stratview::InvariantIndex(io)};  // the constructor checks the options
    return SV_OK;
  });
}

int sv_index_add_model(sv_context* ctx, sv_index* index, const char* name, size_t n,
                       const double* points) {
  static const char* kName = "sv_index_add_model";
  return Guard(ctx, kName, [&] {
    if (!index || !name || (n > 0 && !points))
      return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "NULL argument");
    const bool plane = index->index.options().kind == stratview::IndexKind::plane;
    const size_t d = plane ? 2 : 3;
    if (!AllFinite(points, d * n))
      return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "the points are not finite");
    if (plane) {
      stratview::Vector2dList p;
      for (size_t i = 0; i < n; ++i) p.emplace_back(points[2 * i], points[2 * i + 1]);
      index->index.AddModel(name, p);
    } else {
      stratview::Vector3dList p;
      for (size_t i = 0; i < n; ++i)
        p.emplace_back(points[3 * i], points[3 * i + 1], points[3 * i + 2]);
      index->index.AddModel(name, p);
    }
    return SV_OK;
  });
}

int sv_index_build(sv_context* ctx, sv_index* index) {
  return Guard(ctx, "sv_index_build", [&] {
    if (!index) return Fail(ctx, "sv_index_build", SV_ERROR_INVALID_ARGUMENT, "NULL index");
    index->index.Build();
    return SV_OK;
  });
}

int sv_index_save(sv_context* ctx, const sv_index* index, const char* path) {
  static const char* kName = "sv_index_save";
  return Guard(ctx, kName, [&] {
    if (!index || !path) return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "NULL argument");
    if (!std::ofstream(path, std::ios::binary | std::ios::app))
      return Fail(ctx, kName, SV_ERROR_IO, std::string("cannot write '") + path + "'");
    index->index.Save(path);
    return SV_OK;
  });
}

int sv_index_load(sv_context* ctx, const char* path, sv_index** index) {
  static const char* kName = "sv_index_load";
  return Guard(ctx, kName, [&] {
    if (!index || !path) return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "NULL argument");
    *index = nullptr;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec) || !std::ifstream(path, std::ios::binary))
      return Fail(ctx, kName, SV_ERROR_IO, std::string("cannot open the file '") + path + "'");
    try {
      *index = new sv_index{stratview::InvariantIndex::Load(path)};
    } catch (const std::exception& e) {  // a file that is not an index, or a damaged one
      return Fail(ctx, kName, SV_ERROR_IO, e.what());
    }
    return SV_OK;
  });
}

size_t sv_index_num_models(const sv_index* index) { return index ? index->index.num_models() : 0; }
size_t sv_index_num_codes(const sv_index* index) { return index ? index->index.num_codes() : 0; }
void sv_index_destroy(sv_index* index) { delete index; }

void sv_query_options_init(sv_query_options* o) {
  if (!o) return;
  const stratview::QueryOptions d;
  o->struct_size = sizeof(sv_query_options);
  o->top_k = d.top_k;
  o->tolerance_sigmas = d.tolerance_sigmas;
  o->accept_log_lr = d.accept_log_lr;
  o->max_models = d.max_models;
  o->max_votes_per_code = d.max_votes_per_code;
  o->max_hits_per_code = d.max_hits_per_code;
  o->affine_deviation = d.affine_deviation;
}

int sv_index_query(sv_context* ctx, const sv_index* index, size_t n, const double* points,
                   const sv_query_options* options, sv_query_result** result) {
  static const char* kName = "sv_index_query";
  return Guard(ctx, kName, [&] {
    if (!index || !result || (n > 0 && !points))
      return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "NULL argument");
    *result = nullptr;
    stratview::QueryOptions q;
    if (!QueryOptionsOf(options, q))
      return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT,
                  "options->struct_size not set (call sv_query_options_init)");
    if (!AllFinite(points, 2 * n))
      return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "the points are not finite");
    stratview::Vector2dList p;
    for (size_t i = 0; i < n; ++i) p.emplace_back(points[2 * i], points[2 * i + 1]);
    auto out = std::make_unique<sv_query_result>();
    out->r = index->index.Query(p, q);  // a space index, bad options: std::invalid_argument
    *result = out.release();
    return SV_OK;
  });
}

int sv_index_query_space(sv_context* ctx, const sv_index* index, size_t n_points,
                         const double* points, size_t n_cameras, const double* cameras,
                         const double* observations, const sv_query_options* options,
                         sv_query_result** result) {
  static const char* kName = "sv_index_query_space";
  return Guard(ctx, kName, [&] {
    if (!index || !result || !cameras || !observations || (n_points > 0 && !points))
      return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "NULL argument");
    *result = nullptr;
    stratview::QueryOptions q;
    if (!QueryOptionsOf(options, q))
      return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT,
                  "options->struct_size not set (call sv_query_options_init)");
    if (!AllFinite(points, 3 * n_points) || !AllFinite(cameras, 12 * n_cameras))
      return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "the points or cameras are not finite");
    stratview::SpaceQuery sq;
    for (size_t j = 0; j < n_points; ++j)
      sq.points.emplace_back(points[3 * j], points[3 * j + 1], points[3 * j + 2], 1.0);
    for (size_t c = 0; c < n_cameras; ++c) {
      sq.cameras.push_back(CameraFromRowMajor(cameras + 12 * c));
      stratview::Vector2dList o;
      for (size_t j = 0; j < n_points; ++j) {
        const double* xy = observations + 2 * (c * n_points + j);
        o.emplace_back(xy[0], xy[1]);  // NaN: unseen
      }
      sq.observations.push_back(std::move(o));
    }
    auto out = std::make_unique<sv_query_result>();
    out->r = index->index.Query(sq, q);
    *result = out.release();
    return SV_OK;
  });
}

size_t sv_query_result_num_matches(const sv_query_result* result) {
  return result ? result->r.matches.size() : 0;
}

int sv_query_result_match(const sv_query_result* result, size_t i, const char** name, double* score,
                          int* accepted, int* inliers, double transform[12]) {
  if (!result || i >= result->r.matches.size()) return SV_ERROR_INVALID_ARGUMENT;
  const stratview::RecognitionMatch& m = result->r.matches[i];
  if (name) *name = m.name.c_str();
  if (score) *score = m.score;
  if (accepted) *accepted = m.accepted ? 1 : 0;
  if (inliers) *inliers = m.inliers;
  if (transform) {
    if (m.kind == stratview::IndexKind::space)
      ToRowMajor(m.camera, transform);
    else
      ToRowMajor(m.transform, transform);
  }
  return SV_OK;
}

const char* sv_query_result_status(const sv_query_result* result) {
  return result ? result->r.status.c_str() : "";
}
void sv_query_result_destroy(sv_query_result* result) { delete result; }

int sv_build_tracks(sv_context* ctx, size_t n_nodes, const int* node_view, size_t n_matches,
                    const int* matches, int min_length, sv_tracks** tracks) {
  static const char* kName = "sv_build_tracks";
  return Guard(ctx, kName, [&] {
    if (!tracks || (n_nodes > 0 && !node_view) || (n_matches > 0 && !matches))
      return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "NULL argument");
    *tracks = nullptr;
    if (n_nodes > static_cast<size_t>(std::numeric_limits<int>::max()))
      return Fail(ctx, kName, SV_ERROR_INVALID_ARGUMENT, "more features than an int can number");
    const std::vector<int> views(node_view, node_view + n_nodes);
    std::vector<std::pair<int, int>> m(n_matches);
    for (size_t k = 0; k < n_matches; ++k) m[k] = {matches[2 * k], matches[2 * k + 1]};
    auto out = std::make_unique<sv_tracks>();
    out->tracks = stratview::BuildTracks(views, m, min_length, &out->stats);  // bad input throws
    *tracks = out.release();
    return SV_OK;
  });
}

size_t sv_tracks_count(const sv_tracks* tracks) { return tracks ? tracks->tracks.size() : 0; }

size_t sv_tracks_length(const sv_tracks* tracks, size_t i) {
  return tracks && i < tracks->tracks.size() ? tracks->tracks[i].size() : 0;
}

int sv_tracks_features(const sv_tracks* tracks, size_t i, int* features) {
  if (!tracks || !features || i >= tracks->tracks.size()) return SV_ERROR_INVALID_ARGUMENT;
  std::copy(tracks->tracks[i].begin(), tracks->tracks[i].end(), features);
  return SV_OK;
}

int sv_tracks_statistics(const sv_tracks* tracks, int statistics[6]) {
  if (!tracks || !statistics) return SV_ERROR_INVALID_ARGUMENT;
  const stratview::TrackStatistics& t = tracks->stats;
  const int v[6] = {t.matches, t.supported, t.refused, t.ambiguous, t.ambiguous_features, t.tracks};
  std::copy(v, v + 6, statistics);
  return SV_OK;
}

void sv_tracks_destroy(sv_tracks* tracks) { delete tracks; }

}  // extern "C"
