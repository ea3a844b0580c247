// The metric layer's StratumHooks (projective/incremental.h): the incremental mapper leaves the
// projective stratum once enough views are registered, so that a long sequence cannot drift.
//   upgrade: the self-calibration ladder (metric/self_calibration.h; constant intrinsics, pinhole)
//            on the registered set — accepted only with status ok and one K, else retried later;
//            the cameras become K [R_i | t_i] (x ∼ K [R | t] X), the points Euclidean.
//   resect:  calibrated absolute pose with that K (P3P + RANSAC + least squares,
//            metric/absolute_pose.h) in place of the projective 6-point DLT (seed 001 §6).
//   adjust:  metric bundle adjustment (metric/bundle_adjustment.h) with one K: held in local
//            windows, its focal length and principal point refined in global adjustments.
// The mapper's result is then metric with one pinhole K (plane at infinity (0, 0, 0, 1)); the
// ladder run on it afterwards chooses the camera model (distortion included) and states it.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "stratview/metric/absolute_pose.h"
#include "stratview/metric/self_calibration.h"
#include "stratview/projective/incremental.h"

namespace stratview {

struct IncrementalMetricOptions {
  // Registered views at which the upgrade is first tried (StratumHooks::upgrade_after_views).
  int upgrade_after_views = 100;
  // The ladder run on the registered set (its intrinsics, camera model and projective refinement
  // are overridden: constant, pinhole, none — the mapper has just adjusted).
  SelfCalibrationOptions self_calibration;
  // The ladder works on at most this many tracks per view (the longest, spread over each view:
  // SelfCalibrationOptions::calibration_points_per_view's subset); the mapper then
  // re-triangulates every other track from the metric cameras and adjusts all of them. 0: every
  // track.
  int upgrade_points_per_view = 200;
  // Per mapper view (or one for all; empty: the ladder's own guess): the principal-point priors
  // handed to the ladder for the registered views.
  std::vector<Eigen::Vector2d> principal_points;
  AbsolutePoseOptions pose;  // max_error: used when the mapper has no outlier threshold
  // > 0: no self-calibration — the upgrade is a calibrated start at K0 = (calibrated_focal,
  // square pixels, zero skew, the principal-point prior of the registered set's first view):
  // the essential matrix of the pair sharing most tracks (ladder_internal::EssentialHypothesis),
  // COLMAP's way; then resection and adjustments as above, K refined in the global adjustments.
  // upgrade_after_views may then be 2 (right after the initial pair, before any projective
  // resection). The ladder afterwards states that the frame rests on this guess.
  double calibrated_focal = 0.0;
  void Check() const;
};

// Hooks sharing one state (the current K). Throws std::invalid_argument for bad options.
StratumHooks MetricStratumHooks(const IncrementalMetricOptions& options);

}  // namespace stratview
