// Projective bundle adjustment (Ceres): minimises Σ ‖π(P_c X_p) − x_cp‖² over all cameras
// (3×4, on the unit sphere of ℝ¹²) and points (homogeneous, on the unit sphere of ℝ⁴). The first
// camera is held fixed; the remaining projective gauge is left to the damping of
// Levenberg–Marquardt. Convention: x ∼ P X, pixel residuals.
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
  bool fix_first_camera = true;
  double huber_delta = 0.0;  // > 0: Huber loss with this scale (pixels)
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
BundleAdjustmentResult BundleAdjustProjective(const Matrix34dList& cameras, const Vector4dList& points,
                                              const std::vector<Observation>& observations,
                                              const BundleAdjustmentOptions& options = {});

}  // namespace stratview
