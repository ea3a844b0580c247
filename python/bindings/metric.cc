// Bindings for core/stratview/metric: essential matrix, Euclidean canonical pair, eq. (50).
#include "common.h"
#include "stratview/metric/absolute_pose.h"
#include "stratview/metric/bundle_adjustment.h"
#include "stratview/metric/composition.h"
#include "stratview/metric/euclidean.h"
#include "stratview/metric/kruppa.h"
#include "stratview/metric/upgrade.h"

namespace stratview::python {

void BindMetric(py::module_& m) {
  // Keyword defaults come from the options structs (the defaults live in C++).
  const MetricBundleOptions kMetricBundle;
  const CalibrationOptions kCalibration;
  using namespace pybind11::literals;
  m.def(
      "essential_from_motion",
      [](const Array& R, const Array& T) {
        return EssentialFromMotion(ToMat3(R, "R"), ToVec3(T, "T"));
      },
      "R"_a, "T"_a, "E = [T]ₓ R (seed 000 eq. 53), M2 = R M1 + T.");
  m.def(
      "fundamental_from_essential",
      [](const Array& E, const Array& A1, const Array& A2) {
        return FundamentalFromEssential(ToMat3(E, "E"), ToMat3(A1, "A1"), ToMat3(A2, "A2"));
      },
      "E"_a, "A1"_a, "A2"_a, "F = A2⁻ᵀ E A1⁻¹ (seed 000 eq. 52).");
  m.def(
      "essential_from_fundamental",
      [](const Array& F, const Array& A1, const Array& A2) {
        return EssentialFromFundamental(ToMat3(F, "F"), ToMat3(A1, "A1"), ToMat3(A2, "A2"));
      },
      "F"_a, "A1"_a, "A2"_a, "E = A2ᵀ F A1 (seed 000 eq. 61).");
  m.def(
      "relative_motion",
      [](const Array& P1, const Array& P2) {
        const RelativeMotion r =
            RelativeMotionFromProjections(ToCamera(P1, "P1"), ToCamera(P2, "P2"));
        return py::make_tuple(r.R, r.T);
      },
      "P1"_a, "P2"_a, "(R, T) with R = R′_w R_wᵀ, T = T′_w − R T_w (Table 2).");
  m.def(
      "essential_candidates",
      [](const Array& E) {
        py::list out;
        for (const RelativeMotion& c : EssentialCandidates(ToMat3(E, "E")))
          out.append(py::make_tuple(c.R, c.T));
        return out;
      },
      "E"_a, "The four (R, t), ‖t‖ = 1, with [t]ₓ R ∼ E.");

  py::class_<EssentialDecomposition>(m, "EssentialDecomposition", "E → (R, t) with cheirality.")
      .def_readonly("R", &EssentialDecomposition::R)
      .def_readonly("t", &EssentialDecomposition::t)
      .def_readonly("num_in_front", &EssentialDecomposition::num_in_front)
      .def_readonly("num_points", &EssentialDecomposition::num_points);
  m.def(
      "essential_decompose",
      [](const Array& E, const Array& x1, const Array& x2) {
        return DecomposeEssential(ToMat3(E, "E"), ToPoints2D(x1, "x1"), ToPoints2D(x2, "x2"));
      },
      "E"_a, "x1"_a, "x2"_a,
      "(R, t) from E choosing the candidate with most points in front of both cameras; x1, x2 "
      "are normalised coordinates A⁻¹x, (N, 2) or (N, 3).");

  py::class_<CanonicalEuclideanPair>(
      m, "CanonicalEuclideanPair",
      "Table 2, Euclidean level: P1 = first @ T, P2 = second @ T with first = A1 [I | 0], "
      "second = scale_ratio · A2 [R | t], T a (scaled) similarity.")
      .def_readonly("first", &CanonicalEuclideanPair::first)
      .def_readonly("second", &CanonicalEuclideanPair::second)
      .def_readonly("T", &CanonicalEuclideanPair::T)
      .def_readonly("A1", &CanonicalEuclideanPair::A1)
      .def_readonly("A2", &CanonicalEuclideanPair::A2)
      .def_readonly("R", &CanonicalEuclideanPair::R)
      .def_readonly("t", &CanonicalEuclideanPair::t)
      .def_readonly("scale_ratio", &CanonicalEuclideanPair::scale_ratio)
      .def_readonly("baseline", &CanonicalEuclideanPair::baseline)
      .def_property_readonly_static("parameters",
                                    [](py::object) { return CanonicalEuclideanPair::Parameters(); })
      .def_property_readonly("level", [](const CanonicalEuclideanPair&) { return "euclidean"; });
  m.def(
      "canonical_euclidean",
      [](const Array& P1, const Array& P2) {
        return CanonicalEuclidean(ToCamera(P1, "P1"), ToCamera(P2, "P2"));
      },
      "P1"_a, "P2"_a, "Euclidean canonical decomposition (Table 2).");

  py::class_<StratifiedFactorization>(
      m, "StratifiedFactorization",
      "seed 000 eq. (50): projective T = scale · T_P @ T_A @ D @ Lambda.")
      .def_readonly("T_P", &StratifiedFactorization::T_P)
      .def_readonly("T_A", &StratifiedFactorization::T_A)
      .def_readonly("D", &StratifiedFactorization::D)
      .def_readonly("Lambda", &StratifiedFactorization::Lambda)
      .def_readonly("scale", &StratifiedFactorization::scale)
      .def("product", &StratifiedFactorization::Product);
  m.def(
      "factorize_stratified",
      [](const Array& P1, const Array& P2) {
        return FactorizeStratified(ToCamera(P1, "P1"), ToCamera(P2, "P2"));
      },
      "P1"_a, "P2"_a, "The factorization of eq. (50) for two finite cameras.");
  m.def(
      "projective_to_affine",
      [](const Array& r) { return ProjectiveToAffine(ToVec3(r, "r_inf_N")); }, "r_inf_N"_a,
      "T_P = [I 0; r∞Nᵀ 1]: cameras P ↦ P T_P, points X ↦ T_P⁻¹ X.");
  m.def(
      "affine_to_metric", [](const Array& A) { return AffineToMetric(ToMat3(A, "A1")); }, "A1"_a,
      "T_A = [A1 0; 0 1]: cameras P ↦ P T_A, points X ↦ T_A⁻¹ X.");

  py::class_<StratifiedPlane>(m, "StratifiedPlane", "§6.2 table: r_Π, ν_Π, n/d.")
      .def_readonly("r", &StratifiedPlane::r)
      .def_readonly("nu", &StratifiedPlane::nu)
      .def_readonly("n_over_d", &StratifiedPlane::n_over_d);
  m.def(
      "stratify_plane",
      [](const Array& P1, const Array& P2, const Array& plane) {
        return StratifyPlane(ToCamera(P1, "P1"), ToCamera(P2, "P2"), ToVec4(plane, "plane"));
      },
      "P1"_a, "P2"_a, "plane"_a,
      "Projective r_Π, affine ν_Π and Euclidean n/d (camera-1 frame) of a world plane.");

  // ---- self-calibration from infinity homographies (§6.4 eq. 63)
  m.def(
      "update_calibration",
      [](const Array& A, const Array& H) {
        return UpdateCalibration(ToMat3(A, "A"), ToMat3(H, "H_inf"));
      },
      "A"_a, "H_inf"_a, "A′ with K′ = H∞ K H∞ᵀ (eq. 63, H∞ normalised to det 1).");
  py::class_<CalibrationCandidate>(m, "CalibrationCandidate")
      .def_readonly("K", &CalibrationCandidate::K)
      .def_readonly("A", &CalibrationCandidate::A)
      .def_readonly("residual", &CalibrationCandidate::residual)
      .def_readonly("degenerate", &CalibrationCandidate::degenerate)
      .def_readonly("reason", &CalibrationCandidate::reason);
  py::enum_<CalibrationOutcome>(
      m, "CalibrationOutcome", "Outcome of K = H K Hᵀ (CalibrationResult.status says it in words).")
      .value("ok", CalibrationOutcome::kOk)
      .value("one_parameter_family", CalibrationOutcome::kOneParameterFamily)
      .value("pure_translation", CalibrationOutcome::kPureTranslation)
      .value("underconstrained", CalibrationOutcome::kUnderconstrained)
      .value("no_valid_root", CalibrationOutcome::kNoValidRoot);
  py::class_<CalibrationResult>(
      m, "CalibrationResult",
      "candidates (non-degenerate first, by residual), best, family, status.")
      .def_readonly("candidates", &CalibrationResult::candidates)
      .def_property_readonly("best",
                             [](const CalibrationResult& r) -> py::object {
                               if (r.best < 0) return py::none();
                               return py::cast(r.candidates[r.best]);
                             })
      .def_readonly("family", &CalibrationResult::family)
      .def_readonly("outcome", &CalibrationResult::outcome)
      .def_readonly("status", &CalibrationResult::status);
  m.def(
      "is_non_singular_homography",
      [](const Array& H) { return IsNonSingularHomography(ToMat3(H, "H")); }, "H"_a,
      "Whether H is finite with |det H| > 1e-14 ‖H‖³: what "
      "calibrate_from_infinity_homographies requires of each H∞ (it raises otherwise).");
  m.def(
      "calibrate_from_infinity_homographies",
      [](const py::object& Hs, bool zero_skew, bool square_pixels, py::object principal_point) {
        std::vector<Eigen::Matrix3d> H;
        for (const py::handle h : Hs) H.push_back(ToMat3(Array::ensure(h), "H"));
        CalibrationOptions o;
        o.zero_skew = zero_skew;
        o.square_pixels = square_pixels;
        if (!principal_point.is_none()) {
          const Array pp = Array::ensure(principal_point);
          o.principal_point = ToFixed<2, 1>(pp, "principal_point");
        }
        return CalibrateFromInfinityHomographies(H, o);
      },
      "Hs"_a, "zero_skew"_a = kCalibration.zero_skew,
      "square_pixels"_a = kCalibration.square_pixels, "principal_point"_a = py::none(),
      "Constant intrinsics from infinity homographies: K = H K Hᵀ (eq. 63) solved linearly; a "
      "one-parameter family (one motion or parallel axes) is resolved by the constraints, every "
      "real root returned with degenerate ones flagged.");

  // ---- metric bundle adjustment
  py::class_<MetricBundleResult>(m, "MetricBundleResult")
      .def_readonly("A", &MetricBundleResult::A)
      .def_readonly("R", &MetricBundleResult::R)
      .def_readonly("t", &MetricBundleResult::t)
      .def_property_readonly("points", [](const MetricBundleResult& r) { return ToRows(r.points); })
      .def_property_readonly("cameras", &MetricBundleResult::Cameras)
      .def_readonly("initial_rms", &MetricBundleResult::initial_rms)
      .def_readonly("final_rms", &MetricBundleResult::final_rms)
      .def_readonly("iterations", &MetricBundleResult::iterations)
      .def_readonly("distortion", &MetricBundleResult::distortion)
      .def_readonly("cost", &MetricBundleResult::cost)
      .def(
          "project",
          [](const MetricBundleResult& r, int camera, const Eigen::Vector3d& X) {
            if (camera < 0 || camera >= static_cast<int>(r.R.size()))
              throw std::invalid_argument("camera index out of range");
            return r.Project(camera, X);
          },
          "camera"_a, "X"_a,
          "Pixel image of a Euclidean point in a camera of the fit (lens distortion included).");
  m.def(
      "bundle_adjust_metric",
      [](const py::object& Ps, const Array& X, const Array& camera_idx, const Array& point_idx,
         const Array& xy, bool shared_intrinsics, bool refine_focal, bool refine_aspect,
         bool square_pixels, bool refine_principal_point, bool refine_skew, bool zero_skew,
         double huber_delta, int max_iterations, double function_tolerance,
         double initial_trust_region_radius) {
        Vector3dList pts;
        for (const auto& Xh : ToPoints3D(X, "X", 3)) pts.push_back(Xh.head<3>());
        const std::vector<Observation> obs = ToObservations(camera_idx, point_idx, xy);
        MetricBundleOptions o;
        o.shared_intrinsics = shared_intrinsics;
        o.refine_focal = refine_focal;
        o.refine_aspect = refine_aspect;
        o.square_pixels = square_pixels;
        o.refine_principal_point = refine_principal_point;
        o.refine_skew = refine_skew;
        o.zero_skew = zero_skew;
        o.huber_delta = huber_delta;
        o.max_iterations = max_iterations;
        o.function_tolerance = function_tolerance;
        o.initial_trust_region_radius = initial_trust_region_radius;
        return BundleAdjustMetric(ToCameras(Ps, "Ps"), pts, obs, o);
      },
      "Ps"_a, "X"_a, "camera_idx"_a, "point_idx"_a, "xy"_a,
      "shared_intrinsics"_a = kMetricBundle.shared_intrinsics,
      "refine_focal"_a = kMetricBundle.refine_focal,
      "refine_aspect"_a = kMetricBundle.refine_aspect,
      "square_pixels"_a = kMetricBundle.square_pixels,
      "refine_principal_point"_a = kMetricBundle.refine_principal_point,
      "refine_skew"_a = kMetricBundle.refine_skew, "zero_skew"_a = kMetricBundle.zero_skew,
      "huber_delta"_a = kMetricBundle.huber_delta,
      "max_iterations"_a = kMetricBundle.max_iterations,
      "function_tolerance"_a = kMetricBundle.function_tolerance,
      "initial_trust_region_radius"_a = kMetricBundle.initial_trust_region_radius,
      "Metric bundle adjustment (Ceres): A shared or per view with a choice of free parameters "
      "(f; aspect (fx, fy) unless square_pixels; principal point; skew), angle-axis poses "
      "(first fixed), Huber loss if huber_delta > 0; pixel RMS before/after. Stops after "
      "max_iterations or when a step changes the cost by less than function_tolerance of it; "
      "initial_trust_region_radius is Levenberg–Marquardt's first trust region (large: nearly "
      "Gauss–Newton steps).");

  // ---- calibrated absolute pose
  py::class_<AbsolutePose>(m, "AbsolutePose", "X_cam = R X + t (R world → camera).")
      .def(py::init<>())
      .def(py::init([](const Array& R, const Array& t) {
             AbsolutePose p;
             p.R = ToMat3(R, "R"), p.t = ToVec3(t, "t");
             return p;
           }),
           "R"_a, "t"_a)
      .def_readwrite("R", &AbsolutePose::R)
      .def_readwrite("t", &AbsolutePose::t);
  m.def(
      "p3p",
      [](const Array& bearings, const Array& X) {
        const Vector3dList f = ToPoints2D(bearings, "bearings");
        Vector3dList Y;
        for (const auto& Xh : ToPoints3D(X, "X", 3)) Y.push_back(Xh.head<3>());
        return P3P(f, Y);
      },
      "bearings"_a, "X"_a,
      "P3P (Grunert): the 0–4 poses with bearings[i] ∼ R X[i] + t, positive depth; bearings "
      "(3, 3), X (3, 3). Empty for collinear points.");
  py::class_<AbsolutePoseOptions>(m, "AbsolutePoseOptions")
      .def(py::init<>())
      .def_readwrite("max_error", &AbsolutePoseOptions::max_error, "inlier threshold, pixels")
      .def_readwrite("confidence", &AbsolutePoseOptions::confidence)
      .def_readwrite("min_iterations", &AbsolutePoseOptions::min_iterations)
      .def_readwrite("max_iterations", &AbsolutePoseOptions::max_iterations)
      .def_readwrite("refine", &AbsolutePoseOptions::refine)
      .def("check", &AbsolutePoseOptions::Check, "ValueError for invalid options.");
  py::class_<AbsolutePoseResult>(m, "AbsolutePoseResult")
      .def_readonly("pose", &AbsolutePoseResult::pose)
      .def_property_readonly("R", [](const AbsolutePoseResult& r) { return r.pose.R; })
      .def_property_readonly("t", [](const AbsolutePoseResult& r) { return r.pose.t; })
      .def_readonly("inlier", &AbsolutePoseResult::inlier)
      .def_readonly("num_inliers", &AbsolutePoseResult::num_inliers)
      .def_readonly("rms", &AbsolutePoseResult::rms)
      .def_readonly("iterations", &AbsolutePoseResult::iterations);
  m.def(
      "estimate_absolute_pose",
      [](const Array& A, const Array& X, const Array& x, const py::object& distortion,
         const AbsolutePoseOptions& options,
         const std::optional<AbsolutePose>& initial) -> py::object {
        Vector3dList Y;
        for (const auto& Xh : ToPoints3D(X, "X", 3)) Y.push_back(Xh.head<3>());
        Vector2dList px;
        for (const auto& h : ToPoints2D(x, "x")) {
          STRATVIEW_CHECK(h(2) == 1.0, "x must be pixels, shape (N, 2)");
          px.push_back(h.head<2>());
        }
        const Eigen::Vector4d d = distortion.is_none()
                                      ? Eigen::Vector4d::Zero()
                                      : ToVec4(py::cast<Array>(distortion), "distortion");
        const auto r = EstimateAbsolutePose(ToMat3(A, "A"), d, Y, px, options, initial);
        if (!r) return py::none();
        return py::cast(*r);
      },
      "A"_a, "X"_a, "x"_a, "distortion"_a = py::none(),
      py::arg_v("options", AbsolutePoseOptions(), "AbsolutePoseOptions()"),
      "initial"_a = py::none(),
      "Pose of a camera with known intrinsics A and distortion (k1, k2, p1, p2) from ≥ 4 "
      "points X (N, 3) and pixels x (N, 2): RANSAC over P3P, then least squares on the inliers; "
      "None when no pose has four inliers. With `initial`, its inliers are refined (no RANSAC).");

  // ---- the ladder (constant intrinsics)
  m.def(
      "modulus_residual", [](const Array& H) { return ModulusResidual(ToMat3(H, "H")); }, "H"_a,
      "(c2³c0 − c1³)/‖H‖⁶ of the characteristic polynomial: 0 iff the eigenvalue moduli are "
      "equal.");
  py::class_<PlaneAtInfinityOptions>(m, "PlaneAtInfinityOptions")
      .def(py::init<>())
      .def_readwrite("num_starts", &PlaneAtInfinityOptions::num_starts)
      .def_readwrite("seed", &PlaneAtInfinityOptions::seed)
      .def_readwrite("accept_residual", &PlaneAtInfinityOptions::accept_residual)
      .def_readwrite("stop_after_solutions", &PlaneAtInfinityOptions::stop_after_solutions)
      .def_readwrite("min_starts_noisy", &PlaneAtInfinityOptions::min_starts_noisy)
      .def_readwrite("max_starts_without_plane", &PlaneAtInfinityOptions::max_starts_without_plane)
      .def_readwrite("max_search_views", &PlaneAtInfinityOptions::max_search_views)
      .def_readwrite("max_candidates", &PlaneAtInfinityOptions::max_candidates)
      .def_readwrite("trust_initial_planes", &PlaneAtInfinityOptions::trust_initial_planes)
      .def_readwrite("max_moduli_ratio", &PlaneAtInfinityOptions::max_moduli_ratio);
  py::class_<PlaneCandidate>(m, "PlaneCandidate")
      .def_readonly("plane", &PlaneCandidate::plane)
      .def_readonly("residual", &PlaneCandidate::residual)
      .def_readonly("hits", &PlaneCandidate::hits);
  py::class_<ModulusSolution>(m, "ModulusSolution")
      .def_readonly("plane", &ModulusSolution::plane)
      .def_readonly("residual", &ModulusSolution::residual)
      .def_readonly("starts_converged", &ModulusSolution::starts_converged)
      .def_readonly("starts_tried", &ModulusSolution::starts_tried)
      .def_readonly("starts_unequal_moduli", &ModulusSolution::starts_unequal_moduli)
      .def_readonly("candidates", &ModulusSolution::candidates)
      .def_readonly("status", &ModulusSolution::status);
  m.def(
      "locate_plane_at_infinity_modulus",
      [](const py::object& Ps, const PlaneAtInfinityOptions& o) {
        return LocatePlaneAtInfinityModulus(ToCameras(Ps, "Ps"), o);
      },
      "Ps"_a, py::arg_v("options", PlaneAtInfinityOptions(), "PlaneAtInfinityOptions()"),
      "π∞ of a projective reconstruction of ≥ 3 views with constant intrinsics, by the modulus "
      "constraint (§7.3) over all view pairs.");
  py::class_<MetricUpgrade>(m, "MetricUpgrade",
                            "cameras = Ps[i] @ H (metric up to similarity), A per view, status.")
      .def_readonly("H", &MetricUpgrade::H)
      .def_readonly("cameras", &MetricUpgrade::cameras)
      .def_readonly("A", &MetricUpgrade::A)
      .def_readonly("plane_at_infinity", &MetricUpgrade::plane_at_infinity)
      .def_readonly("calibration", &MetricUpgrade::calibration)
      .def_readonly("status", &MetricUpgrade::status);
  m.def(
      "upgrade_with_plane_at_infinity",
      [](const py::object& Ps, const Array& plane, bool zero_skew, bool square_pixels) {
        CalibrationOptions o;
        o.zero_skew = zero_skew;
        o.square_pixels = square_pixels;
        return UpgradeWithPlaneAtInfinity(ToCameras(Ps, "Ps"), ToVec4(plane, "plane"), o);
      },
      "Ps"_a, "plane"_a, "zero_skew"_a = kCalibration.zero_skew,
      "square_pixels"_a = kCalibration.square_pixels,
      "Affine → metric: K from the H∞'s of the plane, then the upgrade homography (eq. 50).");
  m.def(
      "upgrade_constant_intrinsics",
      [](const py::object& Ps, const PlaneAtInfinityOptions& o) {
        return UpgradeConstantIntrinsics(ToCameras(Ps, "Ps"), o);
      },
      "Ps"_a, py::arg_v("options", PlaneAtInfinityOptions(), "PlaneAtInfinityOptions()"),
      "Projective → affine (modulus constraint) → metric for constant intrinsics.");

  m.def(
      "compose_euclidean",
      [](const Array& R12, const Array& t12, const Array& R23, const Array& t23, double alpha2) {
        const EuclideanComposition c = ComposeEuclidean(
            ToMat3(R12, "R12"), ToVec3(t12, "t12"), ToMat3(R23, "R23"), ToVec3(t23, "t23"), alpha2);
        return py::make_tuple(c.R13, c.alpha1_t13);
      },
      "R12"_a, "t12"_a, "R23"_a, "t23"_a, "alpha2"_a,
      "(R13, α1 t13) = (R23 R12, R23 t12 + α2 t23) (seed 000 eq. 31–32).");
  m.def(
      "translation_ratios",
      [](const Array& R23, const Array& t12, const Array& t23, const Array& t13) {
        return TranslationRatios(ToMat3(R23, "R23"), ToVec3(t12, "t12"), ToVec3(t23, "t23"),
                                 ToVec3(t13, "t13"));
      },
      "R23"_a, "t12"_a, "t23"_a, "t13"_a, "(α1, α2) of eq. (47) by least squares.");
  py::class_<CanonicalEuclideanNView>(m, "CanonicalEuclideanNView",
                                      "Table 4 Euclidean: Ps[i] = cameras[i] @ T.")
      .def_readonly("cameras", &CanonicalEuclideanNView::cameras)
      .def_readonly("T", &CanonicalEuclideanNView::T)
      .def_readonly("A", &CanonicalEuclideanNView::A)
      .def_readonly("R", &CanonicalEuclideanNView::R)
      .def_readonly("t", &CanonicalEuclideanNView::t)
      .def_readonly("alpha", &CanonicalEuclideanNView::alpha)
      .def_readonly("parameters", &CanonicalEuclideanNView::parameters)
      .def_property_readonly("level", [](const CanonicalEuclideanNView&) { return "euclidean"; });
  py::class_<CanonicalDisplacementNView>(
      m, "CanonicalDisplacementNView",
      "Table 4 displacement: Ps[i] = cameras[i] @ T = ρ_i A_i [R_1i | T_1i] @ T.")
      .def_readonly("cameras", &CanonicalDisplacementNView::cameras)
      .def_readonly("T", &CanonicalDisplacementNView::T)
      .def_readonly("A", &CanonicalDisplacementNView::A)
      .def_readonly("R", &CanonicalDisplacementNView::R)
      .def_readonly("translation", &CanonicalDisplacementNView::translation)
      .def_readonly("scale", &CanonicalDisplacementNView::scale)
      .def_readonly("parameters", &CanonicalDisplacementNView::parameters)
      .def_property_readonly("level",
                             [](const CanonicalDisplacementNView&) { return "displacement"; });
  m.def(
      "canonical_displacement_n_view",
      [](const py::object& Ps) {
        return CanonicalDisplacementNViewFromProjections(ToCameras(Ps, "Ps"));
      },
      "Ps"_a, "Displacement canonical decomposition of N cameras (Table 4, 11N − 6 + 6).");
  m.def(
      "canonical_euclidean_n_view",
      [](const py::object& Ps) {
        return CanonicalEuclideanNViewFromProjections(ToCameras(Ps, "Ps"));
      },
      "Ps"_a, "Euclidean canonical decomposition of N cameras (Table 4, 11N − 7 + 7).");
}

}  // namespace stratview::python
