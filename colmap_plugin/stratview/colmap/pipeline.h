// COLMAP ↔ stratified geometry: a sparse model as a projective reconstruction, a metric result
// as a sparse model, and uncalibrated SfM from a COLMAP database alone (keypoints, verified
// inlier matches; never COLMAP's intrinsics — only the image sizes, for the principal-point
// guess of the dual-quadric start).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "stratview/base/types.h"
#include "stratview/colmap/database.h"
#include "stratview/colmap/model.h"
#include "stratview/metric/self_calibration.h"
#include "stratview/projective/incremental.h"
#include "stratview/projective/tracks.h"
#include "stratview/recognition/index.h"

namespace stratview::colmap {

// A model as a projective reconstruction: P_i = A_i [R_i | t_i] H⁻¹ with A_i the pinhole core of
// the image's camera, points H X, observations undistorted to ideal pinhole pixels.
struct ProjectiveImport {
  Matrix34dList cameras;                       // one per image, model order
  Vector4dList points;                         // one per point3D, model order
  std::vector<Observation> observations;       // camera = image index, point = point index
  std::vector<std::pair<int, int>> keypoints;  // (image index, point2D_idx) per observation
  std::vector<Eigen::Matrix3d> intrinsics;     // A_i
  Eigen::Matrix4d H = Eigen::Matrix4d::Identity();
};
ProjectiveImport ImportProjective(const Model& model,
                                  const Eigen::Matrix4d& H = Eigen::Matrix4d::Identity());

// A model as a query of a space invariant index (recognition/index.h): its points, the cameras
// A_i [R_i | t_i] of its images and, per image, the undistorted observation of each point (NaN
// where the image does not see it). A metric model serves an index of any level.
SpaceQuery SpaceQueryFromModel(const Model& model);

// A well-conditioned random 4×4 (for discarding the metric frame), seeded.
Eigen::Matrix4d RandomSpaceHomography(std::uint64_t seed);

// A metric COLMAP model from a successful ladder result on `imported` (from `source`): cameras of
// the result's camera model with its distortion (one shared camera for constant intrinsics, else
// one per image), poses from the
// metric cameras, points from the result, names/ids/tracks of `source`, undistorted keypoints.
Model MetricModel(const Model& source, const ProjectiveImport& imported,
                  const SelfCalibrationResult& result);

struct ReconstructOptions {
  std::string intrinsics = "constant";  // "constant", "per_image" or "auto"
  int min_inliers = 15;                 // verified pairs with fewer inlier matches are ignored
  // Pixels: the outlier gate of the projective reconstruction. Tighter than COLMAP's 4 px: a
  // projective camera (11 parameters) of a nearly planar scene bends to fit mismatches within a
  // loose gate (entry-P10 at 4 px: projective RMS 0.46 px, drifted, no metric model; at 2 px:
  // 0.31 px and the focal length within 0.03 %). The metric stage then drops the few mismatches
  // the projective fit still absorbed (SelfCalibrationOptions::metric_outlier_threshold).
  double outlier_threshold = 2.0;
  // When no camera model fits, the projective stage is run again under each of these gates in
  // turn, the first that gives a metric model kept (ReconstructResult::outlier_threshold says
  // which; the reason lists the earlier attempts). The tight gate also drops true matches of
  // weakly connected views: on Sacre Coeur (one camera per photo) the 2 px reconstruction gives
  // a dual quadric 7× less consistent (residual 0.096 vs 0.013) and no model, the 4 px one fits.
  std::vector<double> retry_outlier_thresholds{4.0};
  bool square_pixels = true;
  // The camera model of the metric stage and of the model written (COLMAP's names; lens
  // distortion estimated in the metric bundle adjustment). COLMAP's default.
  CameraModel camera_model = CameraModel::kSimpleRadial;
  int min_track_length = 2;
  // The ladder (plane at infinity, camera model, metric adjustment) fits the tracks seen in at
  // least this many views when they hold ≥ 30 % of the observations and ≥ 30 of every view's;
  // the others are then triangulated with its metric cameras and kept within its outlier gate
  // (the stage report's "tracks after the ladder"). A two-view track has one redundant
  // coordinate, and mismatches along the epipolar lines — the repeated windows of a façade —
  // bend the intrinsics: on three 8-photo stretches of castle-P30 the fit of all tracks put the
  // principal point 15–21 px from the truth, that of the tracks in ≥ 3 views within 1 px
  // (2026-12-25). 2: every track.
  int ladder_min_track_views = 3;
  SelfCalibrationOptions ladder;  // intrinsics/principal_points are set from the above
  // The projective stage (incremental registration, local and global adjustments, RANSAC);
  // its outlier_threshold and progress are set from the fields above.
  IncrementalOptions projective;
  // Constant intrinsics on sequences of at least 2 × N images: the incremental stage leaves the
  // projective stratum once N views are registered and self-calibrate (status ok), and registers
  // and adjusts the rest with that K (metric/incremental_metric.h; the projective reconstruction
  // of a long sequence drifts — benchmarks/results/scale.md — and the metric stages are cheaper).
  // N = metric_after_views; −1 (default): a third of the images, at least 5, at most 100
  // (MetricAfterViews); 0: projective throughout.
  int metric_after_views = -1;
  // Constant intrinsics: when self-calibration gives no model under any gate, one more attempt
  // with a calibrated start — the essential matrix of the best pair at the focal guess
  // (ladder.focal_prior, else 1.2 · max(w, h)) and the image centre, views registered by P3P, K
  // refined by bundle adjustment (IncrementalMetricOptions::calibrated_focal) — as COLMAP's
  // mapper does; its result is "near-critical", the guess stated in `fixed` and the reason.
  bool calibrated_fallback = true;
  // N for this many images (0: not used).
  int MetricAfterViews(int num_images) const;
  // Stages ("tracks", "projective" with views registered / total, "self-calibration",
  // "metric model") as they start or progress; empty: silent (base/progress.h).
  ProgressCallback progress;
  void Check() const;
};

struct ReconstructResult {
  Model model;  // metric (empty cameras if the ladder failed)
  SelfCalibrationResult ladder;
  ProjectiveReconstruction projective;
  std::vector<std::uint32_t> image_ids;  // per view index
  // The ladder's input: the registered views' projective cameras, the triangulated tracks and
  // their inlier observations (indices into these two lists; pixels). With a metric model, every
  // track (those ReconstructOptions::ladder_min_track_views left to after the ladder too), so
  // that ladder.points and ladder.inlier index them.
  Matrix34dList ladder_cameras;
  Vector4dList ladder_points;
  std::vector<Observation> ladder_observations;
  int num_tracks = 0, num_observations = 0, num_pairs = 0;
  TrackStatistics track_statistics;  // how the tracks were built (projective/tracks.h)
  double outlier_threshold = 0.0;    // pixels: the projective gate of the result
  std::string status;                // the ladder's status, or why reconstruction failed
};

// Throws std::invalid_argument for a database without usable images or pairs.
ReconstructResult ReconstructFromDatabase(const Database& db,
                                          const ReconstructOptions& options = {});

// The upgrade of a COLMAP model (`stratview upgrade`, sv_colmap_upgrade): its metric frame is
// discarded by a random space homography (seeded), the ladder runs with square pixels and the
// image centres as principal-point guesses, and the metric model is written with `camera_model`
// (distortion estimated in the metric bundle adjustment).
struct UpgradeOptions {
  std::string intrinsics = "constant";  // "constant", "per_image" or "auto"
  CameraModel camera_model = CameraModel::kSimpleRadial;
  std::uint64_t seed = 0;         // of the homography that discards the metric frame
  SelfCalibrationOptions ladder;  // intrinsics, camera model, principal points set from the above
  void Check() const;             // std::invalid_argument for an option out of its range
};
struct UpgradeResult {
  Model model;  // metric; empty unless ladder.HasMetricModel()
  SelfCalibrationResult ladder;
};
UpgradeResult UpgradeModel(const Model& model, const UpgradeOptions& options = {});

}  // namespace stratview::colmap
