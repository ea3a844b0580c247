// Metric bundle adjustment (Ceres) after the upgrade: x = A_c · distort_c(π([R_i | t_i] X)) with
// intrinsics (and lens distortion, camera/distortion.h) shared by all views or per view, a choice
// of free intrinsic parameters, rotations as angle-axis, optional robust (Huber) loss and a soft
// focal-length prior; pixel residuals. The pose of the first view with observations (view 0
// unless it has none) is held fixed (the similarity gauge's rotation and translation); the
// remaining scale gauge is left to the damping. A view without observations keeps its start.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "stratview/base/types.h"
#include "stratview/projective/bundle_adjustment.h"

namespace stratview {

struct MetricBundleOptions {
  bool shared_intrinsics = true;
  // Non-empty: the intrinsics block of each view (0, 1, …; views of one group share A and the
  // distortion), overriding shared_intrinsics — e.g. constant intrinsics except at views where
  // they changed.
  std::vector<int> intrinsics_groups;
  // Free intrinsic parameters (the others stay at their initial values).
  // Free intrinsic parameters: f = α_u, the aspect ratio α_v/α_u, (u0, v0), γ. To hold both
  // focal lengths set refine_focal = refine_aspect = false.
  bool refine_focal = true;            // f = α_u
  bool refine_aspect = true;           // α_v/α_u free (fx, fy); false: kept at its start
  bool square_pixels = false;          // α_v = α_u (aspect 1, not refined)
  bool refine_principal_point = true;  // u0, v0
  bool refine_skew = false;            // γ (held at its start unless refined)
  bool zero_skew = false;              // γ = 0 (set, not refined)
  double huber_delta = 0.0;            // > 0: Huber loss with this scale (pixels)
  // Views whose pose is held at its start (e.g. the cameras around a local adjustment window);
  // non-empty, they hold the gauge instead of the first view with observations.
  std::vector<int> constant_views;
  int num_threads = 0;               // Ceres threads; 0: automatic (all cores from
                                     // 50 000 observations, else one)
  int dense_schur_max_cameras = 60;  // larger problems use a sparse Schur solver
  // Levenberg–Marquardt's first trust region (Ceres' initial_trust_region_radius and default).
  // Large (1e8), the first steps are nearly Gauss–Newton steps: from near the optimum (a polish,
  // a refit under one more constraint) 2–3 iterations instead of 6–8; from far (180 px RMS) 17
  // instead of 11. SelfCalibrationOptions::trust_region_radius sets it for the upgrade's fits.
  double initial_trust_region_radius = 1e4;
  // Lens distortion (k1, k2, p1, p2 of camera/distortion.h), estimated from zero (or from
  // initial_distortion): 0, 1 (k1) or 2 (k1, k2) radial coefficients, tangential p1 p2 (OpenCV).
  int radial_coefficients = 0;
  bool tangential = false;
  std::vector<Eigen::Vector4d> initial_distortion;  // empty, one (shared) or one per view/block
  // focal_prior > 0: a soft prior on f = α_u, the residual prior_noise · (f − focal_prior) /
  // focal_prior_sigma added to the pixel residuals (one per intrinsics block): a Gaussian prior
  // of standard deviation focal_prior_sigma (pixels of f) against pixel noise prior_noise.
  double focal_prior = 0.0;
  double focal_prior_sigma = 0.0;
  double prior_noise = 1.0;
  int max_iterations = 100;
  // Ceres' function tolerance: stop when a successful step changes the cost by less than this
  // fraction of it.
  double function_tolerance = 1e-6;
  void Check() const;
};

struct MetricBundleResult {
  std::vector<Eigen::Matrix3d> A;           // one per view (identical if shared)
  std::vector<Eigen::Vector4d> distortion;  // (k1, k2, p1, p2) per view (zero: none)
  std::vector<Eigen::Matrix3d> R;           // world → camera
  Vector3dList t;
  Vector3dList points;  // Euclidean 3D points
  double initial_rms = 0.0, final_rms = 0.0;
  int iterations = 0;
  double cost = 0.0;              // ½ Σ residual² at the end (with the prior, without the loss)
  Matrix34dList Cameras() const;  // A_i [R_i | t_i] (the pinhole part)
  Eigen::Vector2d Project(int view, const Eigen::Vector3d& X) const;  // with distortion
};

// Starts from finite cameras (e.g. the metric cameras of an upgrade, any scale) and Euclidean
// points; observations as in BundleAdjustProjective. Throws for bad indices or input.
MetricBundleResult BundleAdjustMetric(const Matrix34dList& cameras, const Vector3dList& points,
                                      const std::vector<Observation>& observations,
                                      const MetricBundleOptions& options = {});

// The same from a start that may not be usable — legal data, e.g. a self-calibration hypothesis:
// instead of a result, the reason when a start camera is not a finite camera, a start point is
// not finite or the adjustment diverges (std::invalid_argument still for bad options, indices or
// observations).
struct MetricBundleAttempt {
  std::optional<MetricBundleResult> result;
  std::string failure;  // empty when there is a result
};
MetricBundleAttempt TryBundleAdjustMetric(const Matrix34dList& cameras, const Vector3dList& points,
                                          const std::vector<Observation>& observations,
                                          const MetricBundleOptions& options = {});

// The standard deviation of f = α_u of view 0's intrinsics block, relative to f, at a
// least-squares optimum `fit` of BundleAdjustMetric run with the same options: Gauss–Newton,
// σ̂² [(JᵀJ)⁺]_ff with σ̂² = Σ residual² / degrees of freedom, the points eliminated (Schur
// complement) and the scale gauge removed (f does not change along it). −1 when f is not refined
// or the data do not determine it (a point or a direction of the cameras that moves f is free).
// One evaluation of the Jacobian — no adjustment — in place of a profile of the cost in f.
double MetricFocalUncertainty(const MetricBundleResult& fit,
                              const std::vector<Observation>& observations,
                              const MetricBundleOptions& options = {});

}  // namespace stratview
