#include "stratview/metric/incremental_metric.h"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "stratview/base/check.h"
#include "stratview/camera/camera.h"
#include "stratview/metric/bundle_adjustment.h"
#include "stratview/metric/model_ladder.h"

namespace stratview {

void IncrementalMetricOptions::Check() const {
  STRATVIEW_CHECK(upgrade_after_views >= (calibrated_focal > 0.0 ? 2 : 3),
                  "upgrade_after_views must be ≥ 3 (≥ 2 with calibrated_focal)");
  STRATVIEW_CHECK(std::isfinite(calibrated_focal) && calibrated_focal >= 0.0,
                  "calibrated_focal must be ≥ 0 (0: self-calibrated upgrade)");
  STRATVIEW_CHECK(upgrade_points_per_view >= 0, "upgrade_points_per_view must be ≥ 0");
  self_calibration.Check();
  pose.Check();
  for (const auto& c : principal_points) CheckFinite(c, "principal point");
}

namespace {

struct MetricStratumState {
  IncrementalMetricOptions options;
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
};

// A point the metric stages can use: finite, not at infinity.
bool Finite(const Eigen::Vector4d& X) { return X.allFinite() && std::abs(X(3)) > 1e-12 * X.norm(); }

Matrix3x4d Compose(const Eigen::Matrix3d& K, const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  Matrix3x4d P;
  P << R, t;
  return K * P;
}

// The calibrated start (IncrementalMetricOptions::calibrated_focal).
bool CalibratedUpgrade(const MetricStratumState& s, const std::vector<int>& views,
                       Matrix34dList* cams, Vector4dList* pts, const std::vector<Observation>& obs,
                       Eigen::Matrix3d* K) {
  const auto& pp = s.options.principal_points;
  STRATVIEW_CHECK(!pp.empty(), "calibrated_focal needs principal_points");
  const Eigen::Vector2d c = pp.size() == 1 ? pp[0] : pp.at(views.at(0));
  Eigen::Matrix3d K0;
  K0 << s.options.calibrated_focal, 0.0, c(0), 0.0, s.options.calibrated_focal, c(1), 0.0, 0.0, 1.0;
  std::optional<ladder_internal::HypothesisStart> h =
      ladder_internal::EssentialHypothesis(*cams, obs, K0);
  if (!h || !ladder_internal::UsableHypothesis(*h, *pts, obs)) return false;
  *K = K0;
  *cams = h->cameras;
  const Eigen::Matrix4d Hi = h->H.inverse();
  for (Eigen::Vector4d& X : *pts) {
    const Eigen::Vector4d Y = Hi * X;
    X = Finite(Y) ? Eigen::Vector4d(Y / Y(3)) : Eigen::Vector4d::Zero();
  }
  return true;
}

bool Upgrade(const MetricStratumState& s, const std::vector<int>& views, Matrix34dList* cams,
             Vector4dList* pts, const std::vector<Observation>& obs, Eigen::Matrix3d* K) {
  if (s.options.calibrated_focal > 0.0) return CalibratedUpgrade(s, views, cams, pts, obs, K);
  SelfCalibrationOptions so = s.options.self_calibration;
  so.intrinsics = "constant";
  so.camera_model = CameraModel::kPinhole;
  so.projective_refine = false;
  const auto& pp = s.options.principal_points;
  if (!pp.empty()) {
    so.principal_points.clear();
    for (int v : views) {
      STRATVIEW_CHECK(pp.size() == 1 || (v >= 0 && static_cast<size_t>(v) < pp.size()),
                      "principal_points: one, or one per view (view " << v << ")");
      so.principal_points.push_back(pp.size() == 1 ? pp[0] : pp[v]);
    }
  }
  // The upgrade works on a calibration subset of the tracks; the mapper re-triangulates the
  // others from the metric cameras and adjusts every track right after.
  const std::vector<int> subset = ladder_internal::CalibrationSubset(
      static_cast<int>(cams->size()), static_cast<int>(pts->size()), obs,
      s.options.upgrade_points_per_view);
  Vector4dList Xs;
  std::vector<Observation> obs_s;
  ladder_internal::Subproblem(subset, *pts, obs, &Xs, &obs_s);
  SelfCalibrationResult r;
  try {
    r = SelfCalibrate(*cams, Xs, obs_s, so);
  } catch (const std::invalid_argument&) {
    return false;  // a degenerate registered set (e.g. coincident centres): try again later
  }
  if (r.status != SelfCalibrationStatus::kOk || !r.HasMetricModel() || r.A.empty()) return false;
  for (const Eigen::Matrix3d& A : r.A)
    if (!(A - r.A[0]).isZero(0.0)) return false;  // intrinsics changes: not one K
  *K = r.A[0];
  *cams = r.cameras;
  for (Eigen::Vector4d& X : *pts) X.setZero();
  for (size_t i = 0; i < subset.size(); ++i)
    if (Finite(r.points[i])) (*pts)[static_cast<size_t>(subset[i])] = r.points[i];
  return true;
}

std::optional<Matrix3x4d> Resect(const MetricStratumState& s, const Vector4dList& X4,
                                 const Vector2dList& x, double threshold,
                                 std::vector<bool>* inlier) {
  Vector3dList X;
  Vector2dList xs;
  std::vector<size_t> idx;
  for (size_t i = 0; i < X4.size(); ++i)
    if (Finite(X4[i]) && x[i].allFinite())
      X.push_back(X4[i].hnormalized()), xs.push_back(x[i]), idx.push_back(i);
  inlier->assign(X4.size(), false);
  if (X.size() < 4) return std::nullopt;
  AbsolutePoseOptions po = s.options.pose;
  if (threshold > 0.0) po.max_error = threshold;
  const std::optional<AbsolutePoseResult> a =
      EstimateAbsolutePose(s.K, Eigen::Vector4d::Zero(), X, xs, po);
  if (!a) return std::nullopt;
  for (size_t j = 0; j < idx.size(); ++j) (*inlier)[idx[j]] = a->inlier[j];
  return Compose(s.K, a->pose.R, a->pose.t);
}

BundleAdjustmentResult Adjust(MetricStratumState* s, const Matrix34dList& cams,
                              const Vector4dList& pts, const std::vector<Observation>& obs,
                              const BundleAdjustmentOptions& bo, bool global) {
  BundleAdjustmentResult out;
  out.cameras.resize(cams.size());
  for (size_t i = 0; i < cams.size(); ++i) {
    const CameraDecomposition d = DecomposeCamera(cams[i]);
    out.cameras[i] = Compose(s->K, d.R, d.T);
  }
  out.points = pts;
  // Points at infinity (or not finite) stay out of the problem, with their observations.
  std::vector<int> pmap(pts.size(), -1);
  Vector3dList X;
  for (size_t p = 0; p < pts.size(); ++p)
    if (Finite(pts[p])) pmap[p] = static_cast<int>(X.size()), X.push_back(pts[p].hnormalized());
  std::vector<Observation> sub;
  for (const Observation& o : obs)
    if (pmap[o.point] >= 0) sub.push_back({o.camera, pmap[o.point], o.x});
  if (sub.empty()) return out;
  MetricBundleOptions mo;
  mo.shared_intrinsics = true;
  mo.refine_focal = global;
  mo.refine_aspect = false;
  mo.refine_principal_point = global;
  mo.refine_skew = false;
  mo.huber_delta = bo.huber_delta;
  mo.max_iterations = bo.max_iterations;
  mo.function_tolerance = bo.function_tolerance;
  mo.num_threads = bo.num_threads;
  mo.dense_schur_max_cameras = bo.dense_schur_max_cameras;
  mo.constant_views = bo.constant_cameras;
  const MetricBundleAttempt a = TryBundleAdjustMetric(out.cameras, X, sub, mo);
  if (!a.result) return out;  // diverged: the start is kept (the mapper's gates judge it)
  const MetricBundleResult& r = *a.result;
  if (global) s->K = r.A[0];
  out.cameras = r.Cameras();
  for (size_t p = 0; p < pts.size(); ++p)
    if (pmap[p] >= 0) out.points[p] << r.points[pmap[p]], 1.0;
  out.initial_rms = r.initial_rms;
  out.final_rms = r.final_rms;
  out.iterations = r.iterations;
  return out;
}

}  // namespace

StratumHooks MetricStratumHooks(const IncrementalMetricOptions& options) {
  options.Check();
  auto s = std::make_shared<MetricStratumState>();
  s->options = options;
  StratumHooks h;
  h.upgrade_after_views = options.upgrade_after_views;
  h.upgrade = [s](const std::vector<int>& views, Matrix34dList* cams, Vector4dList* pts,
                  const std::vector<Observation>& obs) {
    return Upgrade(*s, views, cams, pts, obs, &s->K);
  };
  h.resect = [s](const Vector4dList& X, const Vector2dList& x, double threshold,
                 std::vector<bool>* inlier) { return Resect(*s, X, x, threshold, inlier); };
  h.adjust = [s](const Matrix34dList& cams, const Vector4dList& pts,
                 const std::vector<Observation>& obs, const BundleAdjustmentOptions& bo,
                 bool global) { return Adjust(s.get(), cams, pts, obs, bo, global); };
  return h;
}

}  // namespace stratview
