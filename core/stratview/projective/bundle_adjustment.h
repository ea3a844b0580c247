// Projective bundle adjustment (Ceres): minimises Σ ‖π(P_c X_p) − x_cp‖² over all cameras
// (3×4, on the unit sphere of ℝ¹²) and points (homogeneous, on the unit sphere of ℝ⁴). The first
// camera (and any listed in constant_cameras) is held fixed; with the first camera the only fixed
// one, the most-observed other camera is kept off the remaining 4-dimensional gauge (its tangent
// space is the complement of the gauge directions). Solved in normalised image coordinates and a
// whitened space frame (conditioning), returned in the input frames. Convention: x ∼ P X, pixel
// residuals (the minimiser is that of the pixel cost).
// Linear solver: dense Schur up to dense_schur_max_cameras cameras, sparse Schur (SuiteSparse)
// above, iterative Schur (Schur–Jacobi) when no sparse library is available.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "stratview/base/types.h"

namespace stratview {

struct Observation {
  int camera = 0;
  int point = 0;
  Eigen::Vector2d x;  // pixels
};

struct BundleAdjustmentOptions {
  int max_iterations = 100;
  double function_tolerance = 1e-12;
  // Levenberg–Marquardt's first trust region (Ceres' initial_trust_region_radius and default).
  // Large (1e8), the first steps are nearly Gauss–Newton steps: from near the optimum (a polish,
  // a refit under one more constraint) 2–3 iterations instead of 6–8; from far (180 px RMS) 17
  // instead of 11. SelfCalibrationOptions::trust_region_radius sets it for the upgrade's fits.
  double initial_trust_region_radius = 1e4;
  bool fix_first_camera = true;
  double huber_delta = 0.0;           // > 0: Huber loss with this scale (pixels)
  std::vector<int> constant_cameras;  // indices of further cameras held fixed (local adjustment)
  int num_threads = 0;                // Ceres threads; 0: automatic (all cores from
                                      // 50 000 observations, else one)
  int dense_schur_max_cameras = 60;   // larger problems use a sparse Schur solver
  void Check() const;
};

struct BundleAdjustmentResult {
  Matrix34dList cameras;
  Vector4dList points;
  double initial_rms = 0.0;  // pixels
  double final_rms = 0.0;    // pixels
  int iterations = 0;
};

// Throws for indices out of range, non-finite input, or a camera/point without observations.
BundleAdjustmentResult BundleAdjustProjective(const Matrix34dList& cameras,
                                              const Vector4dList& points,
                                              const std::vector<Observation>& observations,
                                              const BundleAdjustmentOptions& options = {});

}  // namespace stratview
