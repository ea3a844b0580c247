// Bindings for the self-calibration ladder (core/stratview/metric/self_calibration.h) and the
// direct projective → metric methods (dual_quadric.h, kruppa_equations.h).
#include "stratview/metric/self_calibration.h"

#include "common.h"
#include "stratview/camera/distortion.h"
#include "stratview/metric/dual_quadric.h"
#include "stratview/metric/focal_sweep.h"
#include "stratview/metric/incremental_metric.h"
#include "stratview/metric/kruppa.h"
#include "stratview/metric/kruppa_equations.h"

namespace stratview::python {

namespace {

std::vector<Eigen::Vector2d> ToPoints2List(const py::object& pts, const char* name) {
  std::vector<Eigen::Vector2d> out;
  if (pts.is_none()) return out;
  const Array a = Array::ensure(pts);
  STRATVIEW_CHECK(a, name << " must be an array");
  if (a.ndim() == 1) {
    out.push_back(ToFixed<2, 1>(a, name));
    return out;
  }
  STRATVIEW_CHECK(a.ndim() == 2 && a.shape(1) == 2,
                  name << " must have shape (2,) or (N, 2), got " << ShapeString(a));
  for (py::ssize_t i = 0; i < a.shape(0); ++i) {
    out.emplace_back(a.at(i, 0), a.at(i, 1));
    CheckFinite(out.back(), name);
  }
  return out;
}

std::vector<Eigen::Matrix3d> ToMat3List(const py::object& seq, const char* name) {
  std::vector<Eigen::Matrix3d> out;
  for (const py::handle h : seq) out.push_back(ToMat3(Array::ensure(h), name));
  return out;
}

}  // namespace

void BindSelfCalibration(py::module_& m) {
  // Keyword defaults come from the options structs (the defaults live in C++).
  const DualQuadricOptions kDualQuadric;
  const KruppaOptions kKruppa;
  using namespace pybind11::literals;

  // ---- the absolute dual quadric
  py::enum_<DualQuadricOutcome>(m, "DualQuadricOutcome",
                                "Outcome of the linear dual quadric (DualQuadricResult.status says "
                                "why in words).")
      .value("ok", DualQuadricOutcome::kOk)
      .value("approximate", DualQuadricOutcome::kApproximate)
      .value("too_few_views", DualQuadricOutcome::kTooFewViews)
      .value("degenerate", DualQuadricOutcome::kDegenerate);
  py::class_<DualQuadricResult>(
      m, "DualQuadricResult",
      "Q (rank 3, PSD), H (metric cameras Ps[i] @ H), plane_at_infinity, A per view.")
      .def_readonly("Q", &DualQuadricResult::Q)
      .def_readonly("H", &DualQuadricResult::H)
      .def_readonly("plane_at_infinity", &DualQuadricResult::plane_at_infinity)
      .def_readonly("cameras", &DualQuadricResult::cameras)
      .def_readonly("A", &DualQuadricResult::A)
      .def_readonly("eigenvalues", &DualQuadricResult::eigenvalues)
      .def_readonly("residual", &DualQuadricResult::residual)
      .def_readonly("condition", &DualQuadricResult::condition)
      .def_readonly("outcome", &DualQuadricResult::outcome)
      .def_readonly("status", &DualQuadricResult::status);
  m.def(
      "self_calibrate_dual_quadric",
      [](const py::object& Ps, const py::object& principal_points, bool square_pixels, double scale,
         double focal_prior_weight, int reweight_iterations) {
        DualQuadricOptions o;
        o.principal_points = ToPoints2List(principal_points, "principal_points");
        o.square_pixels = square_pixels;
        o.scale = scale;
        o.focal_prior_weight = focal_prior_weight;
        o.reweight_iterations = reweight_iterations;
        return SelfCalibrateDualQuadric(ToCameras(Ps, "Ps"), o);
      },
      "Ps"_a, "principal_points"_a, "square_pixels"_a = kDualQuadric.square_pixels,
      "scale"_a = kDualQuadric.scale, "focal_prior_weight"_a = kDualQuadric.focal_prior_weight,
      "reweight_iterations"_a = kDualQuadric.reweight_iterations,
      "Linear absolute dual quadric: K_i ∼ P_i Q* P_iᵀ with zero skew, known principal points "
      "(one (2,) or (N, 2)), square pixels optional, free focal length per view.");

  // ---- the Kruppa equations
  m.def(
      "kruppa_residual",
      [](const Array& F, const Array& K) { return KruppaResidual(ToMat3(F, "F"), ToMat3(K, "K")); },
      "F"_a, "K"_a,
      "F K Fᵀ ∼ [e2]ₓ K [e2]ₓᵀ: the 6 entries of the difference of the normalised sides.");
  py::class_<KruppaResult>(m, "KruppaResult")
      .def_readonly("A", &KruppaResult::A)
      .def_readonly("residual", &KruppaResult::residual)
      .def_readonly("iterations", &KruppaResult::iterations)
      .def_readonly("status", &KruppaResult::status);
  m.def(
      "calibrate_kruppa",
      [](const py::object& Fs, bool zero_skew, bool square_pixels,
         const py::object& principal_point, const py::object& initial_principal_point,
         double initial_focal, int max_iterations) {
        KruppaOptions o;
        o.zero_skew = zero_skew;
        o.square_pixels = square_pixels;
        if (!principal_point.is_none())
          o.principal_point = ToFixed<2, 1>(Array::ensure(principal_point), "principal_point");
        if (!initial_principal_point.is_none())
          o.initial_principal_point =
              ToFixed<2, 1>(Array::ensure(initial_principal_point), "initial_principal_point");
        o.initial_focal = initial_focal;
        o.max_iterations = max_iterations;
        return CalibrateKruppa(ToMat3List(Fs, "F"), o);
      },
      "Fs"_a, "zero_skew"_a = kKruppa.zero_skew, "square_pixels"_a = kKruppa.square_pixels,
      "principal_point"_a = py::none(), "initial_principal_point"_a = py::none(),
      "initial_focal"_a = kKruppa.initial_focal, "max_iterations"_a = kKruppa.max_iterations,
      "Constant intrinsics from fundamental matrices by the Kruppa equations (seed 001 §5), "
      "Ceres LM from a 1-D focal search.");

  // ---- calibration updating
  py::class_<CalibrationSequence>(m, "CalibrationSequence",
                                  "A per view, changed flags, moduli_equal flags, segments.")
      .def_readonly("A", &CalibrationSequence::A)
      .def_readonly("changed", &CalibrationSequence::changed)
      .def_readonly("moduli_equal", &CalibrationSequence::moduli_equal)
      .def_readonly("segments", &CalibrationSequence::segments);
  m.def(
      "propagate_calibration",
      [](const Array& A0, const py::object& Hs, double change_tol, double moduli_tol) {
        return PropagateCalibration(ToMat3(A0, "A0"), ToMat3List(Hs, "H_inf"), change_tol,
                                    moduli_tol);
      },
      "A0"_a, "H_inf_from_first"_a, "change_tol"_a = 1e-6, "moduli_tol"_a = 1e-6,
      "K_i ∼ H∞0i K_0 H∞0iᵀ along a sequence (eq. 63), flagging where the intrinsics change.");

  // ---- plane at infinity from an assumed calibration; focal sweep (metric/focal_sweep.h)
  py::class_<CalibratedPlane>(m, "CalibratedPlane")
      .def_readonly("plane", &CalibratedPlane::plane)
      .def_readonly("residual", &CalibratedPlane::residual);
  m.def(
      "plane_at_infinity_from_calibration",
      [](const py::object& Ps, const Array& A) {
        return PlaneAtInfinityFromCalibration(ToCameras(Ps, "Ps"), ToMat3(A, "A"));
      },
      "Ps"_a, "A"_a,
      "π∞ from ≥ 3 projective cameras and their assumed constant calibration A (eq. 63 made linear "
      "in "
      "a = ωv, b = vᵀωv, λ_i); residual 0 when A is exactly right.");
  py::class_<FocalSweepOptions>(m, "FocalSweepOptions")
      .def(py::init<>())
      .def_readwrite("principal_point", &FocalSweepOptions::principal_point)
      .def_readwrite("scale", &FocalSweepOptions::scale)
      .def_readwrite("min_focal", &FocalSweepOptions::min_focal)
      .def_readwrite("max_focal", &FocalSweepOptions::max_focal)
      .def_readwrite("steps", &FocalSweepOptions::steps)
      .def_readwrite("max_candidates", &FocalSweepOptions::max_candidates)
      .def_readwrite("max_views", &FocalSweepOptions::max_views);
  py::class_<FocalCandidate>(m, "FocalCandidate")
      .def_readonly("focal", &FocalCandidate::focal)
      .def_readonly("plane", &FocalCandidate::plane);
  m.def(
      "focal_sweep",
      [](const py::object& Ps, const FocalSweepOptions& o) {
        return FocalSweep(ToCameras(Ps, "Ps"), o);
      },
      "Ps"_a, "options"_a,
      "Local minima over a log-spaced focal sweep (zero skew, square pixels, given principal "
      "point) of "
      "the calibrated-plane residual, best first.");

  // ---- options
  py::enum_<CameraModel>(m, "CameraModel", "Camera models of the metric stage (COLMAP's names).")
      .value("SIMPLE_PINHOLE", CameraModel::kSimplePinhole)
      .value("PINHOLE", CameraModel::kPinhole)
      .value("SIMPLE_RADIAL", CameraModel::kSimpleRadial)
      .value("RADIAL", CameraModel::kRadial)
      .value("OPENCV", CameraModel::kOpenCV);
  m.def("camera_model_from_name", &CameraModelFromName, "name"_a,
        "CameraModel from COLMAP's name (SIMPLE_PINHOLE, PINHOLE, SIMPLE_RADIAL, RADIAL, OPENCV); "
        "ValueError otherwise.");
  m.def(
      "distort",
      [](const Eigen::Vector4d& d, double u, double v) {
        double ud, vd;
        Distort(d.data(), u, v, &ud, &vd);
        return Eigen::Vector2d(ud, vd);
      },
      "d"_a, "u"_a, "v"_a,
      "Distorted normalised coordinates of (u, v) with d = (k1, k2, p1, p2) (COLMAP / OpenCV "
      "formulas).");
  m.def(
      "undistort",
      [](const Eigen::Vector4d& d, double ud, double vd) {
        CheckFinite(d, "d");
        const auto u = UndistortNormalized(d, Eigen::Vector2d(ud, vd));
        STRATVIEW_CHECK(u.has_value(),
                        "undistortion did not converge (beyond the distortion's fold)");
        return *u;
      },
      "d"_a, "ud"_a, "vd"_a,
      "The inverse of distort: normalised (u, v) with distort(d, u, v) = (ud, vd) (Newton); "
      "ValueError where it does not converge.");
  py::class_<CalibrationOptions>(m, "CalibrationOptions")
      .def(py::init<>())
      .def_readwrite("zero_skew", &CalibrationOptions::zero_skew)
      .def_readwrite("square_pixels", &CalibrationOptions::square_pixels)
      .def_readwrite("principal_point", &CalibrationOptions::principal_point)
      .def_readwrite("null_space_tol", &CalibrationOptions::null_space_tol)
      .def_readwrite("max_residual", &CalibrationOptions::max_residual)
      .def_readwrite("family_dimension", &CalibrationOptions::family_dimension);
  py::class_<MetricBundleOptions>(m, "MetricBundleOptions")
      .def(py::init<>())
      .def_readwrite("shared_intrinsics", &MetricBundleOptions::shared_intrinsics)
      .def_readwrite("intrinsics_groups", &MetricBundleOptions::intrinsics_groups)
      .def_readwrite("refine_focal", &MetricBundleOptions::refine_focal)
      .def_readwrite("refine_aspect", &MetricBundleOptions::refine_aspect)
      .def_readwrite("square_pixels", &MetricBundleOptions::square_pixels)
      .def_readwrite("refine_principal_point", &MetricBundleOptions::refine_principal_point)
      .def_readwrite("refine_skew", &MetricBundleOptions::refine_skew)
      .def_readwrite("zero_skew", &MetricBundleOptions::zero_skew)
      .def_readwrite("huber_delta", &MetricBundleOptions::huber_delta)
      .def_readwrite("num_threads", &MetricBundleOptions::num_threads)
      .def_readwrite("dense_schur_max_cameras", &MetricBundleOptions::dense_schur_max_cameras)
      .def_readwrite("max_iterations", &MetricBundleOptions::max_iterations)
      .def_readwrite("radial_coefficients", &MetricBundleOptions::radial_coefficients)
      .def_readwrite("tangential", &MetricBundleOptions::tangential)
      .def_readwrite("initial_distortion", &MetricBundleOptions::initial_distortion)
      .def_readwrite("focal_prior", &MetricBundleOptions::focal_prior)
      .def_readwrite("focal_prior_sigma", &MetricBundleOptions::focal_prior_sigma)
      .def_readwrite("prior_noise", &MetricBundleOptions::prior_noise)
      .def_readwrite("constant_views", &MetricBundleOptions::constant_views)
      .def_readwrite("initial_trust_region_radius",
                     &MetricBundleOptions::initial_trust_region_radius)
      .def_readwrite("function_tolerance", &MetricBundleOptions::function_tolerance);
  m.def(
      "bundle_adjust_metric_with",
      [](const py::object& Ps, const Array& X, const Array& camera_idx, const Array& point_idx,
         const Array& xy, const MetricBundleOptions& o) {
        Vector3dList pts;
        for (const auto& Xh : ToPoints3D(X, "X", 3)) pts.push_back(Xh.head<3>());
        return BundleAdjustMetric(ToCameras(Ps, "Ps"), pts,
                                  ToObservations(camera_idx, point_idx, xy), o);
      },
      "Ps"_a, "X"_a, "camera_idx"_a, "point_idx"_a, "xy"_a, "options"_a,
      "Metric bundle adjustment with every MetricBundleOptions field (intrinsics groups, lens "
      "distortion, focal prior, …).");
  m.def(
      "metric_focal_uncertainty",
      [](const MetricBundleResult& fit, const Array& camera_idx, const Array& point_idx,
         const Array& xy, const MetricBundleOptions& o) {
        return MetricFocalUncertainty(fit, ToObservations(camera_idx, point_idx, xy), o);
      },
      "fit"_a, "camera_idx"_a, "point_idx"_a, "xy"_a,
      py::arg_v("options", MetricBundleOptions(), "MetricBundleOptions()"),
      "Relative 1σ of view 0's focal length at a metric adjustment's optimum (Gauss–Newton, "
      "points eliminated, scale gauge removed); −1 if f is not refined or not determined.");
  py::class_<SelfCalibrationOptions>(m, "SelfCalibrationOptions",
                                     "Options of the ladder; see the C++ header for every field.")
      .def(py::init<>())
      .def_readwrite("intrinsics", &SelfCalibrationOptions::intrinsics)
      .def_readwrite("plane_at_infinity", &SelfCalibrationOptions::plane_at_infinity)
      .def_readwrite("plane_at_infinity_self_calibrated",
                     &SelfCalibrationOptions::plane_at_infinity_self_calibrated,
                     "the given plane was self-calibrated from these views: a critical motion "
                     "still makes the result critical")
      .def_readwrite("calibration", &SelfCalibrationOptions::calibration)
      .def_readwrite("modulus", &SelfCalibrationOptions::modulus)
      .def_readwrite("principal_points", &SelfCalibrationOptions::principal_points)
      .def_readwrite("projective_refine", &SelfCalibrationOptions::projective_refine)
      .def_readwrite("metric_refine", &SelfCalibrationOptions::metric_refine)
      .def_readwrite("bundle", &SelfCalibrationOptions::bundle)
      .def_readwrite("pure_translation_tol", &SelfCalibrationOptions::pure_translation_tol)
      .def_readwrite("coincident_centres_tol", &SelfCalibrationOptions::coincident_centres_tol)
      .def_readwrite("near_critical_deg", &SelfCalibrationOptions::near_critical_deg)
      .def_readwrite("max_metric_rms_ratio", &SelfCalibrationOptions::max_metric_rms_ratio)
      .def_readwrite("metric_outlier_threshold", &SelfCalibrationOptions::metric_outlier_threshold)
      .def_readwrite("change_tol", &SelfCalibrationOptions::change_tol)
      .def_readwrite("max_focal_uncertainty", &SelfCalibrationOptions::max_focal_uncertainty)
      .def_readwrite("forward_motion_deg", &SelfCalibrationOptions::forward_motion_deg)
      .def_readwrite("small_rotation_deg", &SelfCalibrationOptions::small_rotation_deg)
      .def_readwrite("max_hypotheses", &SelfCalibrationOptions::max_hypotheses)
      .def_readwrite("hypotheses_refined", &SelfCalibrationOptions::hypotheses_refined)
      .def_readwrite("verified_modulus_starts", &SelfCalibrationOptions::verified_modulus_starts)
      .def_readwrite("modulus_give_up_starts", &SelfCalibrationOptions::modulus_give_up_starts)
      .def_readwrite("screen_iterations", &SelfCalibrationOptions::screen_iterations)
      .def_readwrite("screen_points_per_view", &SelfCalibrationOptions::screen_points_per_view)
      .def_readwrite("camera_model", &SelfCalibrationOptions::camera_model)
      .def_readwrite("focal_sweep", &SelfCalibrationOptions::focal_sweep)
      .def_readwrite("focal_sweep_candidates", &SelfCalibrationOptions::focal_sweep_candidates)
      .def_readwrite("model_ladder", &SelfCalibrationOptions::model_ladder)
      .def_readwrite("predict_rungs", &SelfCalibrationOptions::predict_rungs)
      .def_readwrite("distortion_rung", &SelfCalibrationOptions::distortion_rung)
      .def_readwrite("trust_region_radius", &SelfCalibrationOptions::trust_region_radius)
      .def_readwrite("focal_prior", &SelfCalibrationOptions::focal_prior)
      .def_readwrite("focal_prior_sigma", &SelfCalibrationOptions::focal_prior_sigma)
      .def_readwrite("detect_intrinsics_changes",
                     &SelfCalibrationOptions::detect_intrinsics_changes)
      .def_readwrite("change_rms_ratio", &SelfCalibrationOptions::change_rms_ratio)
      .def_readwrite("calibration_points_per_view",
                     &SelfCalibrationOptions::calibration_points_per_view);

  // ---- the ladder
  py::class_<StageReport>(m, "StageReport")
      .def_readonly("name", &StageReport::name)
      .def_readonly("method", &StageReport::method)
      .def_readonly("status", &StageReport::status)
      .def_readonly("detail", &StageReport::detail)
      .def_readonly("seconds", &StageReport::seconds,
                    "wall time of the stage (from the end of the previous one)")
      .def_property_readonly("values",
                             [](const StageReport& s) {
                               py::dict d;
                               for (const auto& [k, v] : s.values) d[py::str(k)] = v;
                               return d;
                             })
      .def("__repr__",
           [](const StageReport& s) { return "<StageReport " + s.name + ": " + s.status + ">"; });
  py::enum_<SelfCalibrationStatus>(m, "SelfCalibrationStatus",
                                   "Outcome of the self-calibration ladder (C API: SV_STATUS_*).")
      .value("ok", SelfCalibrationStatus::kOk, "the general camera model fitted")
      .value("near_critical", SelfCalibrationStatus::kNearCritical,
             "only a constrained model fitted, or the motion is nearly critical (cameras returned)")
      .value("critical", SelfCalibrationStatus::kCritical,
             "a critical motion: intrinsics undetermined")
      .value("failed", SelfCalibrationStatus::kFailed, "no camera model fits");
  py::class_<SelfCalibrationResult>(
      m, "SelfCalibrationResult",
      "Metric cameras, A per view, H, points, status and the stage report.")
      .def_property_readonly(
          "status", &SelfCalibrationResult::StatusName,
          "'ok', 'near-critical', 'critical' or 'failed' (status_code: the enum)")
      .def_readonly("status_code", &SelfCalibrationResult::status)
      .def_readonly("reason", &SelfCalibrationResult::reason)
      .def_readonly("critical_motion", &SelfCalibrationResult::critical_motion)
      .def_readonly("unobservable", &SelfCalibrationResult::unobservable)
      .def_readonly("intrinsics", &SelfCalibrationResult::intrinsics)
      .def_readonly("cameras", &SelfCalibrationResult::cameras)
      .def_readonly("A", &SelfCalibrationResult::A)
      .def_readonly("H", &SelfCalibrationResult::H)
      .def_readonly("plane_at_infinity", &SelfCalibrationResult::plane_at_infinity)
      .def_property_readonly("points",
                             [](const SelfCalibrationResult& r) { return ToRows(r.points); })
      .def_readonly("calibration", &SelfCalibrationResult::calibration)
      .def_readonly("intrinsics_changes", &SelfCalibrationResult::intrinsics_changes)
      .def_readonly("projective_rms", &SelfCalibrationResult::projective_rms)
      .def_readonly("metric_rms", &SelfCalibrationResult::metric_rms)
      .def_readonly("focal_uncertainty", &SelfCalibrationResult::focal_uncertainty)
      .def_readonly("principal_point_uncertainty",
                    &SelfCalibrationResult::principal_point_uncertainty)
      .def_readonly("camera_model", &SelfCalibrationResult::camera_model)
      .def_readonly("distortion", &SelfCalibrationResult::distortion)
      .def_readonly("model_chosen", &SelfCalibrationResult::model_chosen)
      .def_readonly("fixed", &SelfCalibrationResult::fixed)
      .def_readonly("intrinsics_groups", &SelfCalibrationResult::intrinsics_groups)
      .def_readonly("inlier", &SelfCalibrationResult::inlier)
      .def_readonly("stages", &SelfCalibrationResult::stages)
      .def("report", &SelfCalibrationResult::Report, "The stage report as a Markdown table.")
      .def("__repr__", [](const SelfCalibrationResult& r) {
        return "<SelfCalibrationResult " + r.StatusName() +
               (r.critical_motion.empty() ? "" : " (" + r.critical_motion + ")") + ">";
      });
  m.def(
      "self_calibrate",
      [](const py::object& Ps, const py::object& X, const py::object& camera_idx,
         const py::object& point_idx, const py::object& xy, const SelfCalibrationOptions& o) {
        Vector4dList pts;
        if (!X.is_none()) pts = ToPoints3D(Array::ensure(X), "points");
        std::vector<Observation> obs;
        if (!xy.is_none()) {
          STRATVIEW_CHECK(!camera_idx.is_none() && !point_idx.is_none(),
                          "observations need camera_idx, point_idx and xy");
          obs = ToObservations(Array::ensure(camera_idx), Array::ensure(point_idx),
                               Array::ensure(xy));
        }
        return SelfCalibrate(ToCameras(Ps, "Ps"), pts, obs, o);
      },
      "Ps"_a, "points"_a = py::none(), "camera_idx"_a = py::none(), "point_idx"_a = py::none(),
      "xy"_a = py::none(),
      py::arg_v("options", SelfCalibrationOptions(), "SelfCalibrationOptions()"),
      "The whole ladder: projective (+ points, observations) → affine → metric → refined, with "
      "a report of every stage and critical motions named.");
  py::class_<IncrementalMetricOptions>(
      m, "IncrementalMetricOptions",
      "reconstruct_projective(metric=…): leave the projective stratum once upgrade_after_views "
      "views self-calibrate (status ok, one K) — calibrated resection and metric adjustments "
      "from then on, so that a long sequence cannot drift.")
      .def(py::init<>())
      .def_readwrite("upgrade_after_views", &IncrementalMetricOptions::upgrade_after_views)
      .def_readwrite("upgrade_points_per_view", &IncrementalMetricOptions::upgrade_points_per_view)
      .def_readwrite("self_calibration", &IncrementalMetricOptions::self_calibration,
                     "the ladder run on the registered set (constant intrinsics, pinhole)")
      .def_readwrite("principal_points", &IncrementalMetricOptions::principal_points,
                     "principal-point priors: one, or one per view")
      .def_readwrite("pose", &IncrementalMetricOptions::pose,
                     "calibrated resection (max_error used without an outlier threshold)")
      .def("check", &IncrementalMetricOptions::Check, "ValueError for invalid options.");
  m.def(
      "reconstruct_projective",
      [](int num_views, const Array& camera_idx, const Array& point_idx, const Array& xy,
         const std::optional<IncrementalOptions>& options,
         const std::optional<IncrementalMetricOptions>& metric, const py::kwargs& kwargs) {
        // kwargs set fields of (a copy of) options by name, e.g. outlier_threshold=3.0.
        py::object o = py::cast(options ? *options : IncrementalOptions());
        for (const auto& [key, value] : kwargs) {
          const std::string k = py::str(key);
          if (k.rfind("_", 0) == 0 || !py::hasattr(o, k.c_str()))
            throw std::invalid_argument("unknown reconstruct_projective option '" + k + "'");
          o.attr(k.c_str()) = value;
        }
        IncrementalOptions io = o.cast<IncrementalOptions>();
        if (metric) io.stratum = MetricStratumHooks(*metric);
        return ReconstructProjective(num_views, ToObservations(camera_idx, point_idx, xy), io);
      },
      "num_views"_a, "camera_idx"_a, "point_idx"_a, "xy"_a, "options"_a = py::none(),
      "metric"_a = py::none(),
      "Projective reconstruction from point tracks: 8-point F of the initial pair (adaptive "
      "RANSAC), realization P1 = [I | 0], triangulation, DLT resection of each further view, "
      "local projective bundle adjustment windows and periodic global ones. With metric "
      "(IncrementalMetricOptions) the frame becomes metric once that many views self-calibrate "
      "(result.metric_from_views). Keyword arguments set IncrementalOptions fields (e.g. "
      "outlier_threshold=3.0, local_ba_views=8).");
}

}  // namespace stratview::python
