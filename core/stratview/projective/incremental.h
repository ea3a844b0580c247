// Projective reconstruction from point tracks (seed 001 §4–§6, the multi-view issue's methods):
// the initial pair is, among the pairs sharing at least half as many tracks as the best-connected
// pair, the one with the most parallax (homography vs 8-point residual); its F comes from the
// normalised 8-point algorithm (adaptive RANSAC), its cameras from the realization of F
// (P1 = [I | 0], Prop. 4.6); shared tracks are triangulated (§4.3), every further view is resected
// by the normalised DLT from ≥ 6 triangulated tracks (adaptive RANSAC), new tracks are triangulated
// as soon as two registered views see them. Refinement (Ceres projective bundle adjustment), as in
// incremental SfM mappers: after each added view a local adjustment of that view and its
// local_ba_views − 1 most covisible registered views (the points they see free, every other camera
// seeing those points held fixed — the fixed cameras hold the projective gauge); a global
// adjustment whenever the registered set has grown by global_ba_ratio since the last one, and at
// the end. Each step costs what its window costs, so the whole run grows about linearly with the
// number of views instead of quadratically. Convention: x ∼ P X, pixel observations.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "stratview/base/progress.h"
#include "stratview/base/types.h"
#include "stratview/projective/bundle_adjustment.h"

namespace stratview {

// Leaving the projective stratum while the reconstruction grows. A projective reconstruction
// grown view by view along a long sequence drifts: a projective transformation varying slowly
// along the path costs almost no reprojection error with tracks of ~10 views, and only a
// constant calibration pins it (benchmarks/scale.py's 1000-view loop: one homography fitted to
// the true cameras on views 0–49 gives f ≈ 998 px at views 0 and 999 but 155 px at view 500, and
// the metric adjustment of the finished loop stops in a bent minimum). With these hooks — the
// metric layer provides them (metric/incremental_metric.h), this layer only calls them — the
// mapper asks `upgrade` for a metric frame of what it has once upgrade_after_views views are
// registered (again each time the registered set has grown by global_ba_ratio, until it
// succeeds); from then on it registers views with `resect` (calibrated) and adjusts with `adjust`
// (the calibration held in local windows, refined in global adjustments), so the drift cannot
// start. The cameras stay 3 × 4 matrices throughout (x ∼ P X); after the upgrade P = K [R | t].
struct StratumHooks {
  int upgrade_after_views = 0;  // 0: never (projective throughout)
  // The registered cameras (views[i] is the view of cameras[i]), the triangulated points and
  // their observations (indices into these lists): true when it replaced cameras and points by
  // metric ones (points with w = 1, or zero for a point it could not place).
  std::function<bool(const std::vector<int>& views, Matrix34dList* cameras, Vector4dList* points,
                     const std::vector<Observation>& observations)>
      upgrade;
  // The camera of a view from triangulated points and their pixels at this inlier threshold
  // (pixels; 0: no rejection), with its inlier mask; std::nullopt when none is found.
  std::function<std::optional<Matrix3x4d>(const Vector4dList& X, const Vector2dList& x,
                                          double threshold, std::vector<bool>* inlier)>
      resect;
  // A bundle adjustment like BundleAdjustProjective's (same options: constant cameras, Huber
  // loss, iterations); `global` when every registered view is free.
  std::function<BundleAdjustmentResult(const Matrix34dList& cameras, const Vector4dList& points,
                                       const std::vector<Observation>& observations,
                                       const BundleAdjustmentOptions& options, bool global)>
      adjust;
  bool Active() const { return upgrade_after_views > 0; }
};

struct IncrementalOptions {
  int min_resection_points = 6;  // ≥ 6 (DLT)
  // A view is registered only when its pose has at least min_registration_inliers inliers and
  // they are at least min_inlier_ratio of its correspondences with triangulated tracks: a facade
  // of repeated windows offers poses that explain a few correspondences (castle-P30, every third
  // photo: a view registered by P3P with 10 inliers of 28, 76° of rotation error). COLMAP's
  // mapper asks for 30 inliers and a ratio of 0.25; 15 here: small scenes register early views
  // at 19–28 inliers of 52 (60 points, 10 % outliers, before any adjustment). Checked where a
  // pose is estimated robustly (outlier_threshold > 0, and the calibrated resection). Ratio in
  // [0, 1).
  int min_registration_inliers = 15;
  double min_inlier_ratio = 0.25;
  int min_initial_matches = 8;          // ≥ 8 (8-point)
  bool bundle_adjust_each_view = true;  // local adjustment after each view (else only global)
  // Per global bundle adjustment. The projective gauge left free (only the first camera is
  // fixed) lets Levenberg–Marquardt creep on after the cost has settled: with 50, the final
  // global adjustments of benchmarks/scale.py's 100-view database took 22.6 s, with 15 9.0 s,
  // the whole reconstruct 57 → 33 s, focal error 0.026–0.032 % → 0.018 %; castle-P30 148 →
  // 126 s, focal error 0.147 → 0.151 %, median rotation error 0.082° both; entry-P10 (two
  // databases) 0.050 / 0.051 % → 0.053 / 0.052 %, 29 / 22 → 25 / 14 s.
  int max_iterations = 15;
  // Local adjustment window: free cameras (0: a global adjustment after every view) and its
  // iterations; a global adjustment when the registered views have grown by global_ba_ratio.
  // 6 views and 10 iterations (COLMAP's mapper frees 6): on castle-P30 the whole reconstruct took
  // 139 s instead of 292 s with 8 and 25, and the metric result was as good (focal 0.106 % vs
  // 0.110 %, median rotation error 0.085° vs 0.091°) — the global adjustments do the rest.
  int local_ba_views = 6;
  int local_ba_iterations = 10;
  double global_ba_ratio = 1.25;
  // Relative cost change at which an adjustment stops (Ceres function_tolerance): the loosest
  // while views are added (local windows, the periodic global adjustments, the one after the
  // metric upgrade), function_tolerance for the global adjustments at the end, the tight one for
  // the last projective round. The free gauge (projective, or the metric scale) and the weakly
  // determined calibration make Levenberg–Marquardt creep along a valley — entry-P10's metric
  // global adjustments at 8 and 10 views lowered the cost by 2–3·10⁻⁴ per iteration for 13 of
  // their 15 — and the adjustments that follow refine what a looser stop leaves. 10⁻⁴ instead
  // of 10⁻⁶ while growing (medians of alternated runs): benchmarks/scale.py 10 / 30 views 1.66 →
  // 1.37 s and 6.04 → 4.66 s (focal error 0.148 → 0.152 % and 0.041 → 0.038 %), entry-P10 focal
  // error 0.032 % both, castle-P30 BA work −27 % (iterations × observations), 70.6 → 63.1 s
  // (one run each), focal error 0.079 → 0.090 %. 10⁻³ instead of 10⁻⁴: entry-P10's metric global
  // adjustment at 10 views still spent 10 of its 14 iterations on the last 10⁻³ of the cost (the
  // Huber loss's creep); alternated runs 4.5–4.9 → 3.3–3.4 s (focal error 0.033 → 0.035 %, pp
  // 2.71 → 2.64 px, rotation median 0.068° both), castle-P30 26.3 → 23.9 s (0.088 → 0.086 %),
  // benchmarks/scale.py 10 / 30 / 100 views (medians of 3) 0.7 / 2.3 / 9.2 → 0.5 / 2.0 / 8.2 s
  // (focal error 0.098 / 0.026 / 0.020 → 0.102 / 0.025 / 0.024 %). This is the tolerance for up to
  // 30 views; beyond, it falls as the square of the number of views (not below
  // function_tolerance): a long loop's drift needs the tight adjustments (1000 views: camera
  // centres 0.59 % off at 10⁻³, 0.070 % at 10⁻⁶, in about the same time).
  double growth_function_tolerance = 1e-3;
  double function_tolerance = 1e-6;
  double final_function_tolerance = 1e-9;
  // RANSAC (8-point F of the initial pair, 6-point DLT resection): iterations from the inlier
  // ratio found so far, for this confidence, between ransac_min_iterations and
  // ransac_max_iterations; deterministic (seeded).
  double ransac_confidence = 0.9999;
  int ransac_min_iterations = 50;
  int ransac_max_iterations = 2000;
  // LO-RANSAC (base/ransac.h): each new best model of the initial pair's F and of a resection
  // refitted on its inliers up to this many times while that gains inliers (0: plain RANSAC).
  int ransac_local_optimization = 3;
  // Initial pair: at most this many of the best-connected pairs are scored for parallax.
  int max_initial_pair_candidates = 100;
  // Called with ("projective", views registered, views) after each registration and each global
  // adjustment (base/progress.h).
  ProgressCallback progress;
  // > 0: after each bundle adjustment, observations reprojecting farther than this (pixels)
  // are dropped as outliers (mismatches merged into tracks) and the adjustment is repeated;
  // the bundle adjustments then use a Huber loss of half this scale. 0: no rejection.
  double outlier_threshold = 0.0;
  // The global adjustments after the last registration (their observations passed the outlier
  // test already) with the Huber loss too; false (default): plain least squares, as COLMAP's
  // mapper. With the Huber loss the observations between its scale and the threshold make
  // Levenberg–Marquardt creep: entry-P10's two end-of-run adjustments took 15 (the cap) and 13
  // iterations for the last 0.14 % of the cost, without it 6 and 5 (1.3 + 1.1 s → 0.5 + 0.4 s);
  // focal error 0.032 → 0.028 %, castle-P30 0.090 → 0.084 %, benchmarks/scale.py's 10 / 30
  // views 0.152 % both / 0.038 → 0.039 %.
  bool final_huber_loss = false;
  StratumHooks stratum;  // inactive by default (projective throughout)
  void Check() const;
};

struct ProjectiveReconstruction {
  Matrix34dList cameras;           // one per view; zero for unregistered views
  std::vector<bool> registered;    // per view
  Vector4dList points;             // one per track; zero for tracks seen by < 2 registered views
  std::vector<bool> triangulated;  // per track
  std::vector<int> order;          // registration order (the first two are the initial pair)
  double rms = 0.0;                // final RMS reprojection error (pixels), over the inliers
  std::vector<bool> inlier;        // per input observation: used in the final adjustment
  std::string status;              // "ok", or which views could not be registered and why
  // With StratumHooks: the number of views registered when the frame became metric (the cameras
  // are then K [R | t] with one K: the plane at infinity is (0, 0, 0, 1)); 0: projective.
  int metric_from_views = 0;
  // Observations whose camera is registered, whose point is triangulated and which are inliers.
  std::vector<Observation> UsableObservations(const std::vector<Observation>& obs) const;
};

// Throws for < 2 views, bad indices, non-finite observations, or no pair with enough matches.
ProjectiveReconstruction ReconstructProjective(int num_views,
                                               const std::vector<Observation>& observations,
                                               const IncrementalOptions& options = {});

}  // namespace stratview
