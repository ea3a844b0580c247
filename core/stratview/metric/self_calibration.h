// The whole stratified ladder as one call (seed 000 §6.4, §7.2–§7.3, §8.2; eq. 47, 50, 63):
//
//   projective cameras (+ points, observations)
//     → [projective bundle adjustment]                       (if observations)
//     → critical-motion checks: coincident centres (pure rotation), skew-symmetric F's (pure
//       translation), too few views
//     → plane at infinity: given, or the modulus constraint (constant intrinsics, ≥ 3 views), or
//       the absolute dual quadric (varying focal lengths, known principal points)
//     → K from the H∞'s (eq. 63; constant) or per view from Q* (varying), calibration updating
//       along the sequence with change detection
//     → ℋ (eq. 50 up to a similarity): metric cameras P_i ℋ, points ℋ⁻¹X
//     → [metric bundle adjustment] (if observations), every candidate plane × calibration root
//       tried, the lowest reprojection error kept, and accepted only if it costs little more
//       than the projective fit
//
// Every stage is reported (method, status, residuals, condition numbers, chosen root and why).
// A critical or near-critical motion is named, with the parameters it leaves unobservable; a
// degenerate root is never the answer.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "stratview/base/types.h"
#include "stratview/camera/distortion.h"
#include "stratview/metric/bundle_adjustment.h"
#include "stratview/metric/kruppa.h"
#include "stratview/metric/upgrade.h"
#include "stratview/projective/bundle_adjustment.h"

namespace stratview {

struct SelfCalibrationOptions {
  // "constant" (modulus constraint + eq. 63), "per_image" (dual quadric: zero skew, square pixels,
  // known principal points, free focal length per view) or "auto" (constant if the modulus
  // constraint finds a consistent plane, else varying when principal points are given).
  std::string intrinsics = "constant";
  std::optional<Eigen::Vector4d> plane_at_infinity;  // known (e.g. from vanishing points)
  // The given plane was itself self-calibrated from these views (the incremental stage's metric
  // frame): it is no independent evidence, so a critical motion found (a single-axis orbit)
  // still makes the result critical, as without a plane.
  bool plane_at_infinity_self_calibrated = false;
  CalibrationOptions calibration;  // constraints for a one-parameter family (constant)
  PlaneAtInfinityOptions modulus;
  // With observations (metric BA verifies every candidate plane): the modulus search starts from
  // the dual quadric's plane and the focal sweep's planes, then stops after this many random
  // starts (its min_starts_noisy, if smaller) once one gave a positive definite K — 0: none once
  // a seeded plane did (random starts only when none of them did); modulus.min_starts_noisy or
  // more: the exhaustive search. The seeded planes are the candidates metric BA picks, random
  // starts add none (benchmarks/results/defaults.md). Without observations the exact gates
  // decide and the search runs as `modulus` says.
  int verified_modulus_starts = 0;
  // With observations and the dual quadric's plane (a hypothesis metric BA verifies whatever the
  // modulus search finds): the search gives up after this many random starts when none reached an
  // admissible plane (its max_starts_without_plane; 0: modulus.num_starts). On real sequences
  // with nearly coplanar centres no start may ever qualify (1000 starts tried for nothing).
  int modulus_give_up_starts = 64;
  std::vector<Eigen::Vector2d> principal_points;  // one, or one per view (varying / auto)
  bool projective_refine = true;  // projective BA first (needs points + observations)
  bool metric_refine = true;      // metric BA last (needs points + observations)
  // shared_intrinsics is set by the intrinsics model; zero skew by default (set it false to keep
  // the calibrated skew, or refine it with refine_skew).
  MetricBundleOptions bundle = [] {
    MetricBundleOptions b;
    b.zero_skew = true;
    return b;
  }();
  double pure_translation_tol = 1e-6;    // max ‖F + Fᵀ‖-type residual over pairs
  double coincident_centres_tol = 1e-9;  // σ2/σ1 of the centres' 4×N matrix
  double near_critical_deg = 3.0;        // rotation angles / axis spreads below this are flagged
  double max_metric_rms_ratio = 1.5;     // metric RMS ≤ ratio · projective RMS + 1e-3 px
  // The metric fits are robust to mismatches the projective fit absorbs (a projective camera of
  // a nearly planar scene bends to fit them; RobustMetricFit in metric/model_ladder.cc): Huber
  // loss, then observations farther than this from the metric model (pixels) dropped — at most
  // 2 % of them, else none — and the gate compares metric and projective RMS over the rest
  // (result.inlier says which). 0: 5 × the projective RMS, at least 1 px; < 0: plain least
  // squares throughout.
  double metric_outlier_threshold = 0.0;
  double change_tol = 1e-3;  // relative change of A flagged as a zoom
  // After metric BA the 1σ focal uncertainty is estimated from the Gauss–Newton information at
  // the optimum (MetricFocalUncertainty: points eliminated, scale gauge removed; it agrees with
  // a profile of the cost at f̂(1 ± 2 %) to about 1 %). Above this relative value the motion is
  // reported near-critical (the intrinsics are poorly determined by the data).
  double max_focal_uncertainty = 0.05;
  // Forward motion (median angle between baselines and the optical axis below
  // forward_motion_deg) with small rotations (all below small_rotation_deg) is near-critical.
  double forward_motion_deg = 30.0;
  double small_rotation_deg = 15.0;
  // Plane × root hypotheses passed to metric BA: the most consistent ones (smallest
  // ‖H K Hᵀ − K‖), plus the dual-quadric start.
  int max_hypotheses = 8;
  // Metric BA of the hypotheses: with more than hypotheses_refined of them, each is first
  // adjusted for at most screen_iterations on at most screen_points_per_view tracks per view
  // (chosen as calibration_points_per_view's), and only the hypotheses_refined lowest RMS go on
  // to convergence on all tracks (0: every hypothesis to convergence on all tracks).
  int hypotheses_refined = 2;
  int screen_iterations = 10;
  int screen_points_per_view = 20;
  // The camera model of the metric stage (camera/distortion.h): PINHOLE keeps f_x and f_y
  // (unless bundle.square_pixels), the SIMPLE_* and RADIAL models one focal length, *RADIAL and
  // OPENCV estimate lens distortion in the metric bundle adjustment.
  CameraModel camera_model = CameraModel::kPinhole;
  // Plane-at-infinity candidates from a sweep of the focal length with zero skew, square pixels
  // and the principal-point guess (metric/focal_sweep.h), tried beside the modulus minima
  // (constant intrinsics).
  bool focal_sweep = true;
  int focal_sweep_candidates = 3;
  // The model ladder (with observations): after the general model, the constrained ones —
  // square pixels, principal point at its prior (principal_points or the observations' centre),
  // a soft focal prior — are fitted; a model is accepted by the RMS gate (max_metric_rms_ratio)
  // and the accepted one with the lowest BIC is kept (the focal-prior rung only when no other
  // was accepted). Per-view intrinsics ("per_image", square pixels already): every view's
  // principal point held at its prior (principal_points: one per view, or one for all), then a
  // focal prior on every view. The status is "ok"
  // only when the general model was accepted, "near-critical" when only a constrained one was.
  bool model_ladder = true;
  // Once the general model was accepted, the principal-point-at-prior rung is not fitted when
  // the Gauss–Newton prediction of its cost (from the fit it starts from; the stage report gives
  // it) is beyond twice what the RMS gate allows, or beyond twice what it could lose and still
  // win by BIC. Measured: the predicted excess cost within 0.82–1.09 of the fitted one on 90
  // benchmark trials; entry-P10, castle-P30 (benchmarks/results/defaults.md). With a calibration
  // subset (the chosen rung refitted on every track, under the gate again), a square-pixels or
  // principal-point rung predicted to pass and win by BIC even at twice its predicted excess is
  // not adjusted on the subset either (docs/colmap.md). false: fit every rung.
  bool predict_rungs = true;
  // The lens-distortion rung (camera models with distortion): the model the ladder chose is
  // fitted again without its distortion terms (from its fit, the same gate), and BIC decides —
  // the distortion is kept only when the data pay for it. On photographs that are already
  // undistorted a radial term otherwise absorbs systematic errors and moves f (the Strecha sets:
  // benchmarks/results/real_photos.md). The model written keeps the camera model, its
  // distortion 0; `fixed` says so. false: keep the camera model's distortion terms.
  bool distortion_rung = true;
  // The first trust region of the upgrade's adjustments — the projective refinement, the metric
  // hypotheses and the ladder's fits (it overrides bundle.initial_trust_region_radius): their
  // starts are near their optima, where nearly Gauss–Newton steps converge in a third of the
  // iterations of Ceres' default (1e4). Measured (benchmarks/results/defaults.md): a 300-view
  // upgrade 24.9 → 14.7 s, the 10-view benchmark trial 48.7 → 41.0 ms, the same optima.
  double trust_region_radius = 1e8;
  double focal_prior = 0.0;         // pixels; ≤ 0: 1.2 · max(w, h), the image size taken as
                                    // twice the largest principal-point coordinate
  double focal_prior_sigma = 0.25;  // relative standard deviation of the soft focal prior
  // Intrinsics changes (constant model): when the constant model fails the gate, views whose
  // metric RMS exceeds change_rms_ratio × their projective RMS get intrinsics of their own, worst
  // first, at most a fifth of the views (a rung of the ladder, kept if BIC prefers it); the result
  // lists them in intrinsics_changes / intrinsics_groups, and the status is then "near-critical".
  bool detect_intrinsics_changes = true;
  double change_rms_ratio = 1.25;
  // > 0: the projective refinement, the metric hypotheses, the model ladder and the focal 1σ work
  // on a subset of the tracks — per view at most this many, the longest tracks first, spread over
  // a 4 × 4 grid of the view's observations —; the other points are then placed in the refined
  // projective cameras, and the final metric bundle adjustment of the chosen model uses every
  // track; the gate is checked on the subset, then again on all tracks. 0: all tracks throughout.
  // −1 (default): kAutoCalibrationPointsPerView (200) from kAutoCalibrationSubsetViews (500)
  // views on, else all. Not on smaller problems: on the synthetic loops of benchmarks/scale.py
  // (30 and 100 views) it saved no time, and on 30 views the final adjustment from the subset's
  // fit ended in a worse local minimum (1.6 % focal error instead of 0.19 %). 1000 cameras ×
  // 10⁵ points (benchmarks/upgrade_scale.py): see benchmarks/results/defaults.md.
  int calibration_points_per_view = -1;
  void Check() const;
  // The metric fits' outlier threshold (pixels) for a projective RMS, by the rule of
  // metric_outlier_threshold: itself when positive, 5 × the RMS (at least 1 px) when 0, 0 (plain
  // least squares, no threshold) when negative.
  double MetricOutlierGate(double projective_rms) const;
};

struct StageReport {
  std::string name;  // "input", "projective refinement", "critical motions", …
  std::string method;
  std::string status;  // "ok", "skipped", "failed", "critical", "near-critical", …
  std::string detail;
  std::vector<std::pair<std::string, double>> values;  // residuals, condition numbers, …
  double seconds = 0.0;  // wall time of the stage (from the end of the previous one)
};

// The outcome of the ladder (the C API's SV_STATUS_* have the same values).
enum class SelfCalibrationStatus {
  kOk = 0,            // the general camera model fitted (or a critical motion resolved exactly
                      // by the user's constraints)
  kNearCritical = 1,  // only a constrained model fitted, or the motion is nearly critical:
                      // cameras returned, `reason` says what was assumed
  kCritical = 2,      // a critical motion leaves the intrinsics undetermined
  kFailed = 3,        // no camera model fits
};
// "ok", "near-critical", "critical", "failed".
const char* SelfCalibrationStatusName(SelfCalibrationStatus status);
inline std::ostream& operator<<(std::ostream& os, SelfCalibrationStatus s) {
  return os << SelfCalibrationStatusName(s);
}

struct SelfCalibrationResult {
  SelfCalibrationStatus status = SelfCalibrationStatus::kFailed;
  std::string reason;           // why, when not ok (also a note when ok but near-critical)
  std::string critical_motion;  // "", "pure rotation", "pure translation", "too few views",
                                // "parallel rotation axes", "planar motion",
                                // "orbital (turntable) motion", "near pure translation", …
  std::vector<std::string> unobservable;  // what the motion leaves undetermined
  std::string intrinsics;                 // "constant" or "per_image" (the model used)
  Matrix34dList cameras;  // metric, x ∼ A_i [R_i | t_i] X; the first two centres are
                          // one unit apart
  std::vector<Eigen::Matrix3d> A;
  Eigen::Matrix4d H = Eigen::Matrix4d::Identity();  // metric cameras ∼ P_i ℋ (before BA)
  Eigen::Vector4d plane_at_infinity = Eigen::Vector4d::Zero();  // in the input frame
  Vector4dList points;            // Euclidean (w = 1), one per input point (zero if at infinity)
  CalibrationResult calibration;  // constant model: the candidates of eq. 63
  std::vector<int> intrinsics_changes;  // views where A changes (varying model, or constant
                                        // with changes detected by the model ladder)
  double projective_rms = -1.0, metric_rms = -1.0;  // pixels; −1 without observations
  double focal_uncertainty = -1.0;  // relative 1σ of f (Gauss–Newton; −1: not computed)
  // View 0's principal point 1σ (x, y) in pixels, Gauss–Newton like focal_uncertainty; −1 per
  // axis when not computed, held by the chosen model or not determined. Statistical only: on
  // real photographs the error is dominated by what the camera model leaves out
  // (benchmarks/results/real_photos.md: 8–11σ on the Strecha sets).
  Eigen::Vector2d principal_point_uncertainty{-1.0, -1.0};
  CameraModel camera_model = CameraModel::kPinhole;  // the model fitted (or tried) last
  std::vector<Eigen::Vector4d> distortion;  // (k1, k2, p1, p2) per view (camera/distortion.h)
  std::string model_chosen;                 // rung of the model ladder: "general", "square pixels",
                                            // "principal point at prior", "focal prior"
  std::vector<std::string> fixed;           // parameters the chosen model fixes, and why
  std::vector<int> intrinsics_groups;  // constant model with changes: intrinsics block per view
                                       // (empty: one block, or one per view when varying)
  // Per input observation: used by the final metric fit (false: an outlier of the metric model,
  // or its point left out); empty without a metric fit.
  std::vector<bool> inlier;
  std::vector<StageReport> stages;
  std::string Report() const;  // the stage report as Markdown
  std::string StatusName() const { return SelfCalibrationStatusName(status); }
  // Metric cameras were returned (status ok or near-critical).
  bool HasMetricModel() const {
    return status == SelfCalibrationStatus::kOk || status == SelfCalibrationStatus::kNearCritical;
  }
  bool orbital_projective = false;  // the projective centres lie on a conic (turntable motion)
};

// points: homogeneous 4-vectors (may be empty); observations index cameras and points as in
// BundleAdjustProjective (may be empty). Throws for bad input (< 2 cameras, non-finite,
// infinite cameras, bad indices, bad options).
// The focal-length guess of the ladder's focal-prior rung and of the calibrated fallback: the
// focal prior when given, else 1.2 · max(w, h) with the image size taken as twice the
// principal-point guess (COLMAP's default prior).
inline double FocalGuess(const SelfCalibrationOptions& options, const Eigen::Vector2d& pp) {
  return options.focal_prior > 0.0 ? options.focal_prior : 1.2 * 2.0 * pp.maxCoeff();
}

SelfCalibrationResult SelfCalibrate(const Matrix34dList& Ps, const Vector4dList& points = {},
                                    const std::vector<Observation>& observations = {},
                                    const SelfCalibrationOptions& options = {});

}  // namespace stratview
