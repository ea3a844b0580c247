// Projective reconstruction from point tracks (seed 001 §4–§6, the multi-view issue's methods):
// the initial pair is the pair of views sharing the most tracks; its F comes from the normalised
// 8-point algorithm, its cameras from the realization of F (P1 = [I | 0], Prop. 4.6); shared
// tracks are triangulated (§4.3), every further view is resected by the normalised DLT from ≥ 6
// triangulated tracks, new tracks are triangulated as soon as two registered views see them,
// and projective bundle adjustment (Ceres) refines after each added view and at the end.
// Convention: x ∼ P X, pixel observations. No outlier rejection: the observations are assumed
// to be inliers (e.g. the verified matches of a COLMAP database).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "stratview/base/types.h"
#include "stratview/projective/bundle_adjustment.h"

namespace stratview {

struct IncrementalOptions {
  int min_resection_points = 6;    // ≥ 6 (DLT)
  int min_initial_matches = 8;     // ≥ 8 (8-point)
  bool bundle_adjust_each_view = true;
  int max_iterations = 50;         // per bundle adjustment
  // > 0: after each bundle adjustment, observations reprojecting farther than this (pixels)
  // are dropped as outliers (mismatches merged into tracks) and the adjustment is repeated;
  // the bundle adjustments then use a Huber loss of half this scale. 0: no rejection.
  double outlier_threshold = 0.0;
  void Check() const;
};

struct ProjectiveReconstruction {
  Matrix34dList cameras;          // one per view; zero for unregistered views
  std::vector<bool> registered;   // per view
  Vector4dList points;            // one per track; zero for tracks seen by < 2 registered views
  std::vector<bool> triangulated; // per track
  std::vector<int> order;         // registration order (the first two are the initial pair)
  double rms = 0.0;               // final RMS reprojection error (pixels), over the inliers
  std::vector<bool> inlier;       // per input observation: used in the final adjustment
  std::string status;             // "ok", or which views could not be registered and why
  // Observations whose camera is registered, whose point is triangulated and which are inliers.
  std::vector<Observation> UsableObservations(const std::vector<Observation>& obs) const;
};

// Throws for < 2 views, bad indices, non-finite observations, or no pair with enough matches.
ProjectiveReconstruction ReconstructProjective(int num_views,
                                               const std::vector<Observation>& observations,
                                               const IncrementalOptions& options = {});

}  // namespace stratview
