#include "stratview/metric/self_calibration.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "stratview/affine/affine_calibration.h"
#include "stratview/affine/chirality.h"
#include "stratview/affine/propagation.h"
#include "stratview/base/check.h"
#include "stratview/base/decompositions.h"
#include "stratview/camera/camera.h"
#include "stratview/metric/dual_quadric.h"
#include "stratview/metric/focal_sweep.h"
#include "stratview/metric/model_ladder.h"
#include "stratview/metric/motion_geometry.h"
#include "stratview/projective/multi_view.h"
#include "stratview/projective/reconstruction.h"
#include "stratview/projective/two_view.h"

namespace stratview {

using namespace ladder_internal;

namespace {

using Hypothesis = HypothesisStart;

}  // namespace

namespace {

SelfCalibrationResult SelfCalibrateImpl(const Matrix34dList& Ps_in, const Vector4dList& points_in,
                                        const std::vector<Observation>& observations,
                                        const SelfCalibrationOptions& options);
}  // namespace

SelfCalibrationResult SelfCalibrate(const Matrix34dList& Ps_in, const Vector4dList& points_in,
                                    const std::vector<Observation>& observations,
                                    const SelfCalibrationOptions& options) {
  SelfCalibrationResult r = SelfCalibrateImpl(Ps_in, points_in, observations, options);
  if (!r.orbital_projective) return r;
  const std::string name = "orbital (turntable) motion";
  if (r.status == SelfCalibrationStatus::kFailed ||
      r.status == SelfCalibrationStatus::kNearCritical ||
      (r.status == SelfCalibrationStatus::kOk &&
       (!options.plane_at_infinity || options.plane_at_infinity_self_calibrated))) {
    r.reason = name +
               ": the modulus constraint is degenerate (a family of planes satisfies it) and "
               "one combination of the intrinsics is unobservable; give the plane at infinity "
               "(e.g. from vanishing points) and zero-skew / square-pixel constraints (" +
               r.reason + ")";
    r.status = SelfCalibrationStatus::kCritical;
    r.critical_motion = name;
    r.unobservable = {
        "the plane at infinity (modulus constraint degenerate for a single-axis orbit)",
        "one combination of the intrinsics: K = λAAᵀ + μ(Au)(Au)ᵀ"};
  } else if (r.critical_motion.empty()) {
    r.critical_motion = name;
  }
  return r;
}

namespace {

SelfCalibrationResult SelfCalibrateImpl(const Matrix34dList& Ps_in, const Vector4dList& points_in,
                                        const std::vector<Observation>& observations,
                                        const SelfCalibrationOptions& options) {
  options.Check();
  const int n = static_cast<int>(Ps_in.size());
  STRATVIEW_CHECK(n >= 2, "at least two cameras are needed, got " << n);
  for (const auto& P : Ps_in) CheckFiniteCamera(P, "camera");
  for (const auto& X : points_in) {
    CheckFinite(X, "point");
    STRATVIEW_CHECK(X.norm() > 0.0, "a point is the zero vector");
  }
  for (const auto& o : observations) {
    STRATVIEW_CHECK(o.camera >= 0 && o.camera < n,
                    "observation camera index " << o.camera << " out of range");
    STRATVIEW_CHECK(o.point >= 0 && o.point < static_cast<int>(points_in.size()),
                    "observation point index " << o.point << " out of range");
    CheckFinite(o.x, "observation");
  }
  STRATVIEW_CHECK(options.principal_points.empty() || options.principal_points.size() == 1 ||
                      static_cast<int>(options.principal_points.size()) == n,
                  "principal_points: give one or one per view");
  if (options.intrinsics == "auto") {
    // Constant intrinsics if they explain the data, else varying focal lengths.
    SelfCalibrationOptions oc = options;
    oc.intrinsics = "constant";
    SelfCalibrationResult rc = SelfCalibrate(Ps_in, points_in, observations, oc);
    const bool constant_ok =
        rc.HasMetricModel() ||
        (rc.status == SelfCalibrationStatus::kCritical && rc.critical_motion != "too few views");
    StageReport a{"intrinsics model", "auto: constant if it fits, else per_image", "", "", {}};
    if (constant_ok) {
      a.status = "constant";
      a.detail = "constant intrinsics accepted (" + rc.StatusName() + ")";
      rc.stages.insert(rc.stages.begin() + 1, a);
      return rc;
    }
    oc.intrinsics = "per_image";
    SelfCalibrationResult rv = SelfCalibrate(Ps_in, points_in, observations, oc);
    a.status = "per_image";
    a.detail = "constant intrinsics rejected: " + rc.reason;
    rv.stages.insert(rv.stages.begin() + 1, a);
    return rv;
  }
  SelfCalibrationResult res;
  // Each stage's wall time: from the end of the previous one (the input checks for the first).
  auto stage_clock = std::chrono::steady_clock::now();
  auto push = [&res, &stage_clock](StageReport stage) {
    const auto now = std::chrono::steady_clock::now();
    stage.seconds = std::chrono::duration<double>(now - stage_clock).count();
    stage_clock = now;
    res.stages.push_back(std::move(stage));
  };
  res.intrinsics = options.intrinsics;
  res.camera_model = options.camera_model;  // the model fitted, or tried when none fits
  const bool have_obs = !observations.empty() && !points_in.empty();
  {
    StageReport s{"input", "", "ok", "", {}};
    s.values = {{"views", double(n)},
                {"points", double(points_in.size())},
                {"observations", double(observations.size())}};
    push(s);
  }
  auto fail = [&](SelfCalibrationStatus status, const std::string& motion, const std::string& why) {
    res.status = status;
    res.critical_motion = motion;
    res.reason = why;
    return res;
  };

  // The working set of the projective refinement, the hypotheses, the ladder and the focal 1σ
  // (all tracks unless calibration_points_per_view asks for a subset).
  const std::vector<int> subset =
      have_obs ? CalibrationSubset(n, static_cast<int>(points_in.size()), observations,
                                   CalibrationPointsPerView(options, n))
               : std::vector<int>{};
  const bool subsampled = have_obs && subset.size() < points_in.size();

  // 1. Projective refinement.
  Matrix34dList Ps = Ps_in;
  Vector4dList X = points_in;
  if (have_obs)
    push(ProjectiveRefinement(options, subset, observations, &Ps, &X, &res.projective_rms));

  // 2. Critical motions visible in the projective reconstruction.
  {
    StageReport s{"critical motions (projective)", "centres rank; F + Fᵀ", "ok", "", {}};
    Eigen::MatrixXd Cm(4, n);
    for (int i = 0; i < n; ++i) Cm.col(i) = CameraKernel(Ps[i]).normalized();
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(Cm);
    const double coincide = svd.singularValues()(1) / svd.singularValues()(0);
    s.values = {{"centres σ2/σ1", coincide}};
    if (coincide <= options.coincident_centres_tol) {
      s.status = "critical";
      s.detail = "all optical centres coincide";
      push(s);
      res.unobservable = {"the scene structure (no projective reconstruction exists)"};
      return fail(SelfCalibrationStatus::kCritical, "pure rotation",
                  "all optical centres coincide: the views are related by homographies and no "
                  "projective reconstruction of the scene is possible (calibrate from the "
                  "homographies instead)");
    }
    double translation = 0.0;
    for (int j = 1; j < n; ++j) {
      try {
        translation = std::max(translation,
                               PureTranslationResidual(FundamentalFromProjections(Ps[0], Ps[j])));
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string("views 0 and ") + std::to_string(j) + ": " +
                                    e.what());
      }
    }
    s.values.push_back({"max pure-translation residual", translation});
    if (translation <= options.pure_translation_tol) {
      s.status = "critical";
      s.detail = "every F is skew-symmetric: H∞ = I";
      push(s);
      // The affine stratum is available: H∞ = I between the first pair fixes π∞.
      const PlaneAtInfinity pr = PlaneAtInfinityFromHomography(
          Ps[0], Ps[1], Eigen::Matrix3d::Identity(), std::numeric_limits<double>::max());
      if (pr.residual <= 1e-3) res.plane_at_infinity = pr.plane.normalized();
      res.unobservable = {"all five intrinsic parameters (H∞ = I gives no constraint on K)",
                          "hence the metric stratum (affine reconstruction only)"};
      return fail(SelfCalibrationStatus::kCritical, "pure translation",
                  "the camera only translates: the plane at infinity is found (H∞ = I) but the "
                  "intrinsics are unobservable");
    }
    // Orbital (turntable) motion is visible projectively: coplanar centres on a conic. The
    // modulus constraint is then degenerate (a family of planes satisfies it).
    if (n >= 6) {
      const ProjectiveOrbit orbit = TestProjectiveOrbit(Cm);
      s.values.insert(s.values.end(), orbit.values.begin(), orbit.values.end());
      if (orbit.orbital) {
        s.status = "critical";
        s.detail = "coplanar optical centres on a conic: orbital (turntable) motion";
        res.orbital_projective = true;
      }
    }
    push(s);
  }

  std::string model = options.intrinsics;
  const CanonicalNView can = CanonicalProjectiveNView(Ps);
  std::vector<Hypothesis> hyps;
  // A principal-point guess for the dual-quadric start: the user's, else the centre of the
  // observations' bounding box (≈ the image centre), else none.
  std::vector<Eigen::Vector2d> pp_guess = options.principal_points;
  if (pp_guess.empty() && have_obs) {
    Eigen::Vector2d lo = observations[0].x, hi = observations[0].x;
    for (const auto& o : observations) lo = lo.cwiseMin(o.x), hi = hi.cwiseMax(o.x);
    pp_guess = {0.5 * (lo + hi)};
  }
  std::optional<DualQuadricResult> daq;
  if (!pp_guess.empty() && !options.plane_at_infinity && n >= 3) {
    DualQuadricOptions dq;
    dq.principal_points = pp_guess;
    dq.clip_eigenvalues = have_obs;  // only a start: metric BA verifies it
    daq = SelfCalibrateDualQuadric(Ps, dq);
    if (daq->outcome != DualQuadricOutcome::kOk && daq->outcome != DualQuadricOutcome::kApproximate)
      daq.reset();
  }

  // 3a. Constant intrinsics: plane at infinity (given or modulus) and K from eq. 63.
  auto constant_path = [&]() -> bool {
    std::vector<std::pair<Eigen::Vector3d, std::string>> planes;  // v in the canonical frame
    // Focal-sweep candidates (zero skew, square pixels, principal-point guess): seeds of the
    // modulus search and hypotheses of their own (on real noise the modulus minima can miss the
    // true plane; these come with their own A).
    std::vector<FocalCandidate> sweep;
    if (options.focal_sweep && !options.plane_at_infinity && n >= 3 && !pp_guess.empty() &&
        pp_guess[0].maxCoeff() > 0.0) {
      FocalSweepOptions fo;
      fo.principal_point = pp_guess[0];
      fo.scale = 2.0 * pp_guess[0].maxCoeff();
      fo.max_candidates = options.focal_sweep_candidates;
      sweep = FocalSweep(Ps, fo);
    }
    StageReport s{"plane at infinity", "", "", "", {}};
    if (options.plane_at_infinity) {
      s.method = "given";
      const Eigen::Vector4d pc = can.T.inverse().transpose() * *options.plane_at_infinity;
      STRATVIEW_CHECK(std::abs(pc(3)) > 1e-12 * pc.norm(),
                      "the given plane passes through the first optical centre");
      planes.push_back({pc.head<3>() / pc(3), "given plane"});
      s.status = "ok";
    } else {
      s.method = "modulus constraint over all pairs (§7.3), Ceres LM, multi-start";
      if (n < 3) {
        s.status = "failed";
        s.detail = "the modulus constraint needs ≥ 3 views";
        push(s);
        res.critical_motion = "too few views";
        res.unobservable = {
            "the plane at infinity (3 parameters): two views of constant "
            "intrinsics give one modulus equation"};
        res.reason =
            "two views: the plane at infinity cannot be located without scene "
            "knowledge (give plane_at_infinity, e.g. from vanishing points)";
        return false;
      }
      PlaneAtInfinityOptions mo = options.modulus;
      if (daq) mo.initial_planes.push_back(daq->plane_at_infinity);
      for (const FocalCandidate& fc : sweep) mo.initial_planes.push_back(fc.plane.plane);
      if (have_obs)
        mo.min_starts_noisy = std::min(mo.min_starts_noisy, options.verified_modulus_starts);
      if (have_obs && daq && options.modulus_give_up_starts > 0 && mo.max_starts_without_plane == 0)
        mo.max_starts_without_plane = options.modulus_give_up_starts;
      if (n == 3) {
        // Three views give three modulus equations in three unknowns: several exact solutions
        // (up to 64) exist even with noise, so collect them all; consistency of K (and the
        // metric fit, when there are observations) chooses.
        mo.stop_after_solutions = std::max(mo.stop_after_solutions, mo.num_starts + 1);
        mo.min_starts_noisy = mo.num_starts;
        mo.trust_initial_planes = false;
        mo.max_candidates = std::max(mo.max_candidates, 64);
        mo.max_starts_without_plane = 0;
      }
      const ModulusSolution m = LocatePlaneAtInfinityModulus(Ps, mo);
      s.values = {{"residual", m.residual},
                  {"starts_tried", double(m.starts_tried)},
                  {"starts_converged", double(m.starts_converged)},
                  {"starts_unequal_moduli", double(m.starts_unequal_moduli)},
                  {"candidates", double(m.candidates.size())}};
      s.detail = m.status;
      if (m.candidates.empty()) {
        s.status = "failed";
        push(s);
        res.reason = "plane at infinity not found: " + m.status;
        if (!daq) return false;
        s.status = "";  // the dual quadric start below may still succeed
      }
      if (!m.candidates.empty()) s.status = m.status == "ok" ? "ok" : "approximate";
      for (size_t k = 0; k < m.candidates.size(); ++k) {
        const Eigen::Vector4d pc = can.T.inverse().transpose() * m.candidates[k].plane;
        // Exact solutions only when the best is exact; otherwise every local minimum found.
        if (m.status == "ok" && !(m.candidates[k].residual < options.modulus.accept_residual))
          break;
        planes.push_back({pc.head<3>() / pc(3), "plane " + std::to_string(k) +
                                                    " (modulus residual " +
                                                    Num(m.candidates[k].residual) + ")"});
      }
      if (planes.size() > 1) s.detail += "; " + std::to_string(planes.size()) + " candidate planes";
    }
    if (!s.status.empty()) push(s);
    StageReport c{"calibration", "K = H∞ K H∞ᵀ over all H∞1i (eq. 63)", "", "", {}};
    std::vector<double> hyp_residual;
    CalibrationOptions copt = options.calibration;
    if (have_obs) copt.max_residual = 1e6;  // every PD root is a hypothesis: metric BA decides
    // Parallel rotation axes are visible before calibration: the real eigenvectors of the
    // H∞1i (the images of the axes) coincide. Compared as rays after scaling by the image size,
    // so that angles are roughly metric. Noisy data then still get the family treatment.
    const double axis_spread =
        planes.empty()
            ? -1.0
            : ImageRotationAxisSpread(InfinityHomographiesFromFirst(can, planes[0].first),
                                      pp_guess.empty() ? 1.0 : std::max(1.0, pp_guess[0].norm()),
                                      options.near_critical_deg);
    if (axis_spread >= 0.0 && axis_spread < options.near_critical_deg) copt.family_dimension = 2;
    for (size_t k = 0; k < planes.size(); ++k) {
      std::optional<CalibrationResult> tried = TryCalibrateFromPlane(can, planes[k].first, copt);
      CalibrationResult cal;
      if (tried)
        cal = *std::move(tried);
      else
        cal.status = "singular infinity homography: the plane passes through an optical centre";
      if (k == 0 ||
          (cal.best >= 0 && (res.calibration.best < 0 ||
                             cal.candidates[cal.best].residual <
                                 res.calibration.candidates[res.calibration.best].residual)))
        res.calibration = cal;
      for (size_t r = 0; r < cal.candidates.size(); ++r) {
        if (cal.candidates[r].degenerate) continue;
        Hypothesis h = BuildHypothesis(Ps, can, planes[k].first, cal.candidates[r].A,
                                       planes[k].second + ", root " + std::to_string(r) +
                                           " (residual " + Num(cal.candidates[r].residual) + ")");
        if (!UsableHypothesis(h, X, observations))
          continue;  // a centre on the plane: not the plane at infinity
        hyp_residual.push_back(cal.candidates[r].residual);
        hyps.push_back(h);
      }
    }
    // With a principal-point guess the linear dual quadric gives one more start (often the
    // only usable one for near-critical motions, where the modulus constraint is flat).
    if (daq && have_obs) {
      Hypothesis h;
      h.H = daq->H;
      h.cameras = daq->cameras;
      h.label = options.principal_points.empty()
                    ? "dual quadric (principal point: centre of the observations)"
                    : "dual quadric (principal points given)";
      if (UsableHypothesis(h, X, observations)) {
        hyps.push_back(h);
        hyp_residual.push_back(std::numeric_limits<double>::infinity());  // last without data
      }
    }
    // Most consistent calibration first (the choice when there are no observations).
    {
      std::vector<size_t> order(hyps.size());
      for (size_t k = 0; k < order.size(); ++k) order[k] = k;
      std::stable_sort(order.begin(), order.end(),
                       [&](size_t a, size_t b) { return hyp_residual[a] < hyp_residual[b]; });
      std::vector<Hypothesis> sorted;
      for (size_t k : order) {
        // The most consistent ones, and the dual-quadric start (last: infinite residual).
        if (static_cast<int>(sorted.size()) < options.max_hypotheses ||
            !std::isfinite(hyp_residual[k]))
          sorted.push_back(hyps[k]);
      }
      if (sorted.size() < hyps.size())
        c.detail += "; the " + std::to_string(options.max_hypotheses) + " most consistent of " +
                    std::to_string(hyps.size()) + " hypotheses kept";
      hyps = sorted;
    }
    // The focal-sweep candidates as hypotheses with their own A.
    int swept = 0;
    for (const FocalCandidate& fc : sweep) {
      const Eigen::Vector4d pc = can.T.inverse().transpose() * fc.plane.plane;
      if (!(std::abs(pc(3)) > 1e-12 * pc.norm())) continue;
      Eigen::Matrix3d A;
      A << fc.focal, 0.0, pp_guess[0](0), 0.0, fc.focal, pp_guess[0](1), 0.0, 0.0, 1.0;
      Hypothesis h = BuildHypothesis(
          Ps, can, pc.head<3>() / pc(3), A,
          "focal sweep f = " + Num(fc.focal) + " (residual " + Num(fc.plane.residual) + ")");
      if (!UsableHypothesis(h, X, observations)) continue;
      hyps.push_back(h);
      ++swept;
    }
    const CalibrationResult& cal = res.calibration;
    c.detail = cal.status;
    if (swept > 0) c.detail += "; " + std::to_string(swept) + " focal-sweep hypotheses";
    if (hyps.size() > 1)
      c.detail += "; " + std::to_string(hyps.size()) + " hypotheses (plane × root)";
    int degenerate = 0;
    for (const auto& cd : cal.candidates) degenerate += cd.degenerate ? 1 : 0;
    c.values = {{"candidates", double(cal.candidates.size())},
                {"degenerate", double(degenerate)},
                {"family_dimension", double(cal.family.size())}};
    if (axis_spread >= 0.0) c.values.push_back({"image rotation-axis spread (deg)", axis_spread});
    if (cal.best >= 0) c.values.push_back({"residual", cal.candidates[cal.best].residual});
    for (const auto& cd : cal.candidates)
      if (cd.degenerate) c.detail += "; flagged root: " + cd.reason;
    const bool family = cal.outcome == CalibrationOutcome::kOneParameterFamily;
    if (family) {
      res.critical_motion = "parallel rotation axes";
      res.unobservable = {
          "one combination of the intrinsics: K = λ AAᵀ + μ (Au)(Au)ᵀ (u the "
          "common rotation axis)"};
    }
    if (hyps.empty()) {
      c.status = family ? "critical" : "failed";
      push(c);
      res.reason = "calibration failed: " + cal.status;
      return false;
    }
    c.status = family ? "resolved by constraints" : "ok";
    push(c);
    return true;
  };

  // 3b. Varying intrinsics: the absolute dual quadric.
  auto varying_path = [&]() -> bool {
    StageReport s{"plane at infinity + calibration",
                  "linear absolute dual quadric (zero skew, square "
                  "pixels, known principal points), rank-3 PSD projection",
                  "",
                  "",
                  {}};
    if (pp_guess.empty()) {
      s.status = "failed";
      s.detail = "varying intrinsics need principal_points (or observations)";
      push(s);
      res.reason =
          "varying intrinsics need principal_points (e.g. the image centres) or "
          "observations (their bounding-box centre is then used)";
      return false;
    }
    if (options.principal_points.empty())
      s.detail = "principal point: centre of the observations; ";
    DualQuadricOptions dq;
    dq.principal_points = pp_guess;
    const DualQuadricResult d = SelfCalibrateDualQuadric(Ps, dq);
    s.values = {{"residual", d.residual},
                {"condition", d.condition},
                {"eigenvalue ratio λ4/λ3",
                 std::abs(d.eigenvalues(3)) / std::max(1e-300, std::abs(d.eigenvalues(2)))}};
    s.detail += d.status;
    const bool dq_ok = d.outcome == DualQuadricOutcome::kOk;
    if (dq_ok && !observations.empty()) {  // Hartley's chirality test of the quadric's plane
      const QuasiAffineCheck qa = CheckQuasiAffine(Ps, X, observations, d.plane_at_infinity);
      s.values.push_back(
          {"points beyond the plane (quasi-affine test)", double(qa.point_violations)});
      s.values.push_back({"centres beyond the plane", double(qa.camera_violations)});
      if (!qa.quasi_affine())
        s.detail += "; not quasi-affine: the plane cuts the point cloud (" +
                    Num(100.0 * qa.point_violation_share()) + " % of the points, " +
                    std::to_string(qa.camera_violations) +
                    " centres beyond it) — a metric adjustment from it ends with them behind the "
                    "cameras";
    }
    s.status = dq_ok ? "ok" : "failed";
    push(s);
    if (!dq_ok) {
      if (d.outcome == DualQuadricOutcome::kTooFewViews) res.critical_motion = "too few views";
      res.reason = "dual quadric: " + d.status;
      return false;
    }
    Hypothesis h;
    h.H = d.H;
    h.cameras = d.cameras;
    h.label = "dual quadric";
    if (!UsableHypothesis(h, X, observations)) {
      res.reason = "dual quadric: an optical centre lies on the recovered plane at infinity";
      return false;
    }
    hyps.push_back(h);
    // Calibration updating along the sequence (eq. 63) with change detection.
    StageReport u{
        "calibration updating", "K_i ∼ H∞1i K_1 H∞1iᵀ (eq. 63) along the sequence", "ok", "", {}};
    const Eigen::Vector4d pc = can.T.inverse().transpose() * d.plane_at_infinity;
    if (std::abs(pc(3)) > 1e-12 * pc.norm()) {
      const CalibrationSequence seq = PropagateCalibration(
          d.A[0], InfinityHomographiesFromFirst(can, pc.head<3>() / pc(3)), options.change_tol);
      res.intrinsics_changes.assign(seq.segments.begin() + 1, seq.segments.end());
      std::ostringstream os;
      os << "intrinsics change at views:";
      for (int v : res.intrinsics_changes) os << " " << v;
      if (res.intrinsics_changes.empty()) os << " none";
      u.detail = os.str();
      double dev = 0.0;
      for (int i = 0; i < n; ++i) dev = std::max(dev, (seq.A[i] - d.A[i]).norm() / d.A[i].norm());
      u.values = {{"max ‖A_propagated − A_quadric‖/‖A‖", dev}};
    } else {
      u.status = "skipped";
      u.detail = "the plane at infinity passes through the first centre";
    }
    push(u);
    return true;
  };

  bool ok = false;
  if (model == "constant") {
    ok = constant_path();
  } else if (model == "per_image") {
    ok = varying_path();
  }
  res.intrinsics = model;
  // Too few views or another critical motion: critical; nothing named: failed.
  if (!ok)
    return fail(res.critical_motion.empty() ? SelfCalibrationStatus::kFailed
                                            : SelfCalibrationStatus::kCritical,
                res.critical_motion, res.reason);

  // 4. Metric refinement: every hypothesis through metric BA under the general model, the lowest
  // RMS kept; then the model ladder (constant intrinsics) and the acceptance gate.
  int chosen = 0;
  MetricBundleResult best_ba;
  bool constrained_only = false;
  if (have_obs && options.metric_refine) {
    const MetricBundleOptions general = GeneralBundleOptions(options, model);
    Vector4dList Xs;
    std::vector<Observation> obs_s;
    std::vector<int> source_s;  // obs_s → observations
    Subproblem(subset, X, observations, &Xs, &obs_s, &source_s);
    double projective_rms_s = subsampled ? ReprojectionRms(Ps, Xs, obs_s) : res.projective_rms;
    const double tau = options.MetricOutlierGate(projective_rms_s);
    StageReport s{"metric refinement",
                  "metric bundle adjustment (Ceres), " +
                      std::string(model == "constant" ? "shared" : "per-view") + " intrinsics, " +
                      CameraModelName(options.camera_model),
                  "",
                  "",
                  {}};
    double best = std::numeric_limits<double>::infinity();
    std::ostringstream tried;
    const std::vector<HypothesisStart>& starts = hyps;
    std::vector<std::string> notes;
    std::vector<MetricFit> fits =
        FitHypotheses(options, general, starts, Ps, Xs, obs_s, n, tau, &notes);
    for (size_t h = 0; h < hyps.size(); ++h) {
      tried << (h ? "; " : "") << hyps[h].label << ": " << notes[h];
      if (fits[h].valid && TruncatedRms(fits[h]) < best)
        best = TruncatedRms(fits[h]), chosen = static_cast<int>(h);
    }
    if (!std::isfinite(best)) {
      s.status = "failed";
      s.detail = tried.str();
      push(s);
      return fail(SelfCalibrationStatus::kFailed, res.critical_motion,
                  "metric bundle adjustment failed: " + tried.str());
    }
    // The gate over the observations the best fit kept (the projective fit's RMS on them).
    const int outliers = fits[chosen].problem.outliers;
    std::vector<Observation> kept_s = KeptObservations(fits[chosen].problem, obs_s);
    if (outliers > 0) projective_rms_s = ReprojectionRms(Ps, Xs, kept_s);
    best = fits[chosen].ba.final_rms;
    const double limit = options.max_metric_rms_ratio * projective_rms_s + 1e-3;
    const double general_rms = best;
    s.values = {{"rms", best},
                {"projective_rms", projective_rms_s},
                {"hypotheses", double(hyps.size())},
                {"metric outliers (observations)", double(outliers)}};
    if (subsampled) s.values.push_back({"calibration subset (tracks)", double(Xs.size())});
    s.detail = "best: " + hyps[chosen].label + " (lowest RMS); tried: " + tried.str();
    s.status = best <= limit ? "ok" : "inconsistent";
    push(s);
    MetricFit fit = fits[chosen];
    // The ladder (its stage appended, or replacing the last one when run again).
    const auto fixed0 = res.fixed;
    const auto changes0 = res.intrinsics_changes;
    const auto reason0 = res.reason;
    auto run_ladder = [&](bool refit_follows, bool replace) {
      StageReport l;
      l.name = "camera model";
      l.method = std::string(model == "constant"
                                 ? "ladder: general → square pixels → principal point at prior "
                                   "→ focal prior; RMS gate, then BIC"
                                 : "ladder (per-view intrinsics): general → principal points "
                                   "at their priors → focal prior; RMS gate, then BIC") +
                 (options.distortion_rung && HasDistortion(options.camera_model)
                      ? "; the chosen model also without lens distortion"
                      : "");
      const LadderChoice lc = FitModelLadder(options, fits, pp_guess, projective_rms_s,
                                             ProjectiveViewRms(Ps, Xs, kept_s), limit,
                                             static_cast<int>(Xs.size()), n, &l, refit_follows);
      if (replace) {
        l.seconds = res.stages.back().seconds;
        res.stages.back() = std::move(l);
      } else {
        push(l);
      }
      res.fixed = fixed0, res.intrinsics_changes = changes0, res.reason = reason0;
      if (lc.index >= 0) {
        fit = lc.fit;
        chosen = lc.hypothesis;
        constrained_only = !lc.general_accepted;
        res.fixed = lc.fixed;
        res.intrinsics_groups = fit.options.intrinsics_groups;
        for (size_t i = 0; i < res.intrinsics_groups.size(); ++i)
          if (res.intrinsics_groups[i] != 0) res.intrinsics_changes.push_back(static_cast<int>(i));
        if (constrained_only)
          res.reason = "the general model failed the metric gate (RMS " + Num(general_rms) +
                       " px > " + Num(limit) + " px); accepted: " + fit.rung;
      }
    };
    if (options.model_ladder) run_ladder(subsampled, false);
    res.model_chosen = fit.rung;
    // 1σ of the focal length (view 0's; shared, or the first of the per-view ones), on the
    // working set: with a subset the 1σ is conservative (fewer observations than the final fit).
    auto focal_1sigma = [&] {
      res.focal_uncertainty = -1.0;
      res.principal_point_uncertainty.setConstant(-1.0);
      if (fit.ba.final_rms <= limit && fit.options.focal_prior <= 0.0) {
        const double sigma =
            FocalUncertainty(fit, &res.stages.back(), &res.principal_point_uncertainty);
        if (sigma > 0.0) res.focal_uncertainty = sigma;
      }
    };
    focal_1sigma();
    double final_limit = limit;
    bool on_all = !subsampled;
    if (subsampled && fit.valid) {
      // The chosen model on every track, the gate again on all tracks.
      MetricFit all = RefitOn(fit, Ps, X, observations, tau);
      auto gate_on_all = [&](const MetricFit& f) {
        return options.max_metric_rms_ratio *
                   ReprojectionRms(Ps, X, KeptObservations(f.problem, observations)) +
               1e-3;
      };
      if (fit.predicted && (!all.valid || all.ba.final_rms > gate_on_all(all))) {
        // A rung chosen by its prediction failed its first adjustment: the ladder again, every
        // rung adjusted.
        const std::string note =
            "; the predicted choice " + fit.rung + " failed on every track (" +
            (all.valid ? "rms " + Num(all.ba.final_rms) + " px" : all.failure) +
            "): every rung adjusted";
        fit = fits[chosen];
        run_ladder(false, true);
        res.stages.back().detail += note;
        focal_1sigma();
        all = RefitOn(fit, Ps, X, observations, tau);
      }
      if (all.valid) {
        fit = std::move(all);
        on_all = true;
        final_limit = gate_on_all(fit);
        res.stages.back().values.push_back({"rms (all tracks)", fit.ba.final_rms});
      } else if (!all.failure.empty()) {
        res.stages.back().detail += "; final adjustment on all tracks failed: " + all.failure;
      }
      // Its own stage (and wall time): on large problems it is the longest one.
      StageReport fa{"final adjustment",
                     "metric bundle adjustment of the chosen model on every track",
                     on_all ? "ok" : "failed",
                     on_all ? "" : all.failure,
                     {}};
      if (on_all)
        fa.values = {{"rms", fit.ba.final_rms},
                     {"observations", static_cast<double>(fit.problem.obs.size())}};
      push(fa);
    }
    if (fit.problem.map.size() != X.size()) {
      // Still the subset's fit: its points in input indexing, the others left out.
      std::vector<int> map(X.size(), -1);
      for (size_t k = 0; k < subset.size(); ++k) map[subset[k]] = fit.problem.map[k];
      fit.problem.map = std::move(map);
    }
    best = fit.ba.final_rms;
    best_ba = fit.ba;
    res.inlier.assign(observations.size(), false);
    for (int k : fit.problem.source) res.inlier[on_all && subsampled ? k : source_s[k]] = true;
    // Points back in input indexing.
    Vector3dList full(X.size(), Eigen::Vector3d::Zero());
    for (size_t p = 0; p < X.size(); ++p)
      if (fit.problem.map[p] >= 0) full[p] = best_ba.points[fit.problem.map[p]];
    best_ba.points = full;
    res.metric_rms = best;
    res.cameras = best_ba.Cameras();
    res.A = best_ba.A;
    res.distortion = best_ba.distortion;
    res.H = hyps[chosen].H;
    res.points.assign(X.size(), Eigen::Vector4d::Zero());
    for (size_t p = 0; p < X.size(); ++p)
      if (best_ba.points[p] != Eigen::Vector3d::Zero())
        res.points[p] = best_ba.points[p].homogeneous();
    if (best > final_limit) {
      res.status = SelfCalibrationStatus::kFailed;
      res.reason = "the metric fit costs too much: RMS " + Num(best) + " px vs projective " +
                   Num(res.projective_rms) +
                   " px under every camera model tried (the intrinsics are not " +
                   (model == "constant" ? "constant" : "of the assumed model") +
                   ", or the plane at infinity is wrong)";
      return res;
    }
  } else {
    // Without observations the noise-free gates decide: exact modulus plane, consistent K.
    chosen = 0;
    res.cameras = hyps[0].cameras;
    res.H = hyps[0].H;
    for (const auto& P : res.cameras) res.A.push_back(DecomposeCamera(P).A);
    int at_inf = 0;
    res.points = MetricPoints(res.H, X, &at_inf);
    bool approximate = false;
    for (const auto& st : res.stages)
      approximate |= st.name == "plane at infinity" && st.status == "approximate";
    if (approximate) {
      res.status = SelfCalibrationStatus::kFailed;
      res.reason =
          "the modulus constraint has no exact solution and no observations were given "
          "to verify the best approximate plane by metric bundle adjustment";
      return res;
    }
  }
  // π∞ in the input frame: X_metric = ℋ⁻¹X, so π = ℋ⁻ᵀ e4.
  res.plane_at_infinity = (res.H.inverse().transpose() * Eigen::Vector4d::UnitW()).normalized();

  // 5. Critical motions visible in the metric reconstruction.
  StageReport s{"critical motions (metric)",
                "relative rotations and centres of the metric cameras",
                "ok",
                "",
                {}};
  const MotionGeometry g = AnalyseMotion(res.cameras, options.near_critical_deg);
  s.values = {{"max rotation (deg)", g.max_rotation_deg},
              {"axis spread (deg)", g.axis_spread_deg},
              {"baseline–axis angle (deg, median)", g.forward_deg}};
  std::string near;
  std::vector<std::string> weak;
  if (g.max_rotation_deg < options.near_critical_deg) {
    near = "near pure translation";
    weak.push_back("the intrinsics: rotations of at most " + Num(g.max_rotation_deg) +
                   "° (H∞ ≈ I)");
  } else if (g.axis_spread_deg < options.near_critical_deg) {
    const bool planar = g.coplanar_centres && g.axis_normal_to_plane;
    const std::string name =
        planar ? (g.centres_on_conic ? "orbital (turntable) motion" : "planar motion")
               : "parallel rotation axes";
    if (res.critical_motion.empty() || res.critical_motion == "parallel rotation axes") {
      near = name;
      if (res.unobservable.empty())
        weak.push_back("one combination of the intrinsics (rotation axes within " +
                       Num(g.axis_spread_deg) + "°)");
    }
  }
  if (near.empty() && g.forward_deg < options.forward_motion_deg &&
      g.max_rotation_deg < options.small_rotation_deg) {
    near = "mostly forward motion with small rotations";
    weak.push_back("the focal length and principal point: forward translation (baselines within " +
                   Num(g.forward_deg) + "° of the optical axis) with rotations of at most " +
                   Num(g.max_rotation_deg) +
                   "° confounds them with each other and with lens "
                   "distortion; the statistical 1σ understates the error");
  }
  if (res.focal_uncertainty > options.max_focal_uncertainty) {
    if (near.empty()) near = "intrinsics poorly determined by the motion";
    weak.push_back("the focal length: 1σ ≈ " + Num(100.0 * res.focal_uncertainty) +
                   " % (Gauss–Newton, metric fit)");
  }
  // Stratification diagnostic: the metric cameras as one projective transformation ℋ of the
  // projective ones (fitted over all views) — the relative deviation of the focal length of P_i ℋ
  // from A_i's. Reported, not gated: a projective reconstruction of a long sequence with short
  // tracks drifts along it (300-view loop of benchmarks/scale.py: median 15 %, the metric fit
  // right — centres 0.1–0.2 % off; 1000 views: 24 %, the metric fit bent — centres 22 % off;
  // a 100-view loop and entry-P10: 2–3 %), so the deviation does not tell a bent fit from a good
  // one.
  if (have_obs && options.metric_refine && static_cast<int>(res.cameras.size()) == n &&
      static_cast<int>(res.A.size()) == n) {
    const Eigen::Matrix4d Hs = HomographyToCameras(Ps, res.cameras);
    std::vector<double> dev;
    for (int i = 0; i < n; ++i) {
      const double fm = res.A[i](0, 0), fp = DecomposeCamera(Ps[i] * Hs).A(0, 0);
      dev.push_back(std::isfinite(fp) ? std::abs(fp - fm) / fm : 1.0);
    }
    std::sort(dev.begin(), dev.end());
    const double median = dev[dev.size() / 2];
    s.values.push_back({"focal deviation of P·ℋ (median)", median});
    s.values.push_back({"focal deviation of P·ℋ (max)", dev.back()});
  }
  if (!weak.empty() && res.critical_motion.empty()) res.unobservable = weak;
  // The orbit test of the projective frame (coplanar centres on a conic, by singular-value
  // ratios) depends on that frame's conditioning: in a poorly conditioned frame non-coplanar
  // centres can pass it. Coplanarity is invariant, so the metric centres — a well-conditioned
  // frame — must show it too (measured: 2 of 50 exact 10-view trials of random motion flagged
  // in the projective frame at σ4/σ1 ≈ 6e-4, with metric axes 90° apart).
  if (res.orbital_projective && !g.coplanar_centres) {
    res.orbital_projective = false;
    s.detail =
        "the projective frame's orbit test (coplanar centres on a conic) is not confirmed: the "
        "metric centres are not coplanar";
  }
  if (!near.empty()) {
    s.status = res.critical_motion.empty() ? "near-critical" : "critical";
    s.detail = near;
  }
  push(s);
  if (!near.empty()) {
    const bool exact = !res.critical_motion.empty();  // the calibration saw an exact family
    res.critical_motion = near;
    const bool determined = !(res.focal_uncertainty > options.max_focal_uncertainty);
    const std::string constrained = constrained_only ? "; " + res.reason : "";
    res.status = exact && determined && !constrained_only ? SelfCalibrationStatus::kOk
                                                          : SelfCalibrationStatus::kNearCritical;
    res.reason =
        exact && determined
            ? "critical motion resolved by the user's constraints (" + hyps[chosen].label + ")"
            : near + ": the result is returned but its intrinsics are poorly determined";
    res.reason += constrained;
    if (exact && hyps.size() > 1) {
      res.reason += "; other roots of the constraints gave " + std::to_string(hyps.size() - 1) +
                    " further hypotheses";
    }
    return res;
  }
  if (constrained_only) {
    // Only a constrained (or a changing-intrinsics) camera model fits: returned, with what was
    // fixed or freed and why.
    res.status = SelfCalibrationStatus::kNearCritical;
    if (res.critical_motion.empty() && res.intrinsics_changes.empty())
      res.critical_motion = "intrinsics not determined by the data";
    if (!res.intrinsics_changes.empty()) {
      std::ostringstream os;
      for (int v : res.intrinsics_changes) os << " " << v;
      res.reason +=
          "; intrinsics of their own at views" + os.str() +
          " (constant intrinsics do not fit them; also the sign of a distorted projective "
          "reconstruction of those views)";
    }
    res.unobservable = res.fixed;
    return res;
  }
  res.status = SelfCalibrationStatus::kOk;
  res.reason.clear();
  if (!res.critical_motion.empty())
    res.reason = "critical motion resolved by the user's constraints (" + hyps[chosen].label + ")";
  return res;
}

}  // namespace

}  // namespace stratview
