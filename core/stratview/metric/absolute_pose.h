// Calibrated absolute pose: the rotation and translation of a camera of known intrinsics A and
// lens distortion d (camera/distortion.h) from 3D points and their images,
//   x ∼ A · distort(π(R X + t)),  R world → camera, π(Y) = (Y1/Y3, Y2/Y3), depth Y3 > 0.
// P3P (Grunert 1841, in the notation of Haralick et al. 1994): three bearings and three points give
// at most four poses; RANSAC over P3P samples (base/ransac.h, adaptive, fixed seed) then Ceres
// least squares on the inliers. Used by the metric stage to register views once K is known
// (metric/model_ladder.h); the Euclidean counterpart of the projective DLT resection
// (projective/multi_view.h, seed 001 §6), and it works on planar scenes, where the DLT does not.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "stratview/base/types.h"

namespace stratview {

struct AbsolutePose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // world → camera
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
};

// The poses with bearings[i] ∼ R X[i] + t (positive depth) for three non-collinear points and
// three bearing vectors (any length, not zero). 0–4 poses; none for a degenerate configuration
// (legal data, e.g. a RANSAC sample). Throws for sizes other than 3 or non-finite input.
std::vector<AbsolutePose> P3P(const Vector3dList& bearings, const Vector3dList& X);

struct AbsolutePoseOptions {
  double max_error = 2.0;  // pixels: the inlier threshold
  double confidence = 0.9999;
  int min_iterations = 50;
  int max_iterations = 1000;
  bool refine = true;  // least squares on the inliers (Ceres), inliers re-classified
  void Check() const;
};

struct AbsolutePoseResult {
  AbsolutePose pose;
  std::vector<bool> inlier;  // per correspondence, at max_error
  int num_inliers = 0;
  double rms = 0.0;    // pixels, over the inliers
  int iterations = 0;  // RANSAC samples drawn
};

// The pose of a camera with intrinsics A (upper triangular, A(2,2) = 1) and distortion d from
// ≥ 4 correspondences X[i] ↔ x[i] (pixels). std::nullopt when no sample gives a pose with at
// least four inliers. With `initial`, no RANSAC: the inliers of that pose are refined (e.g. a
// pose known roughly). Throws std::invalid_argument for bad input (sizes, fewer than 4,
// non-finite, A singular).
std::optional<AbsolutePoseResult> EstimateAbsolutePose(
    const Eigen::Matrix3d& A, const Eigen::Vector4d& d, const Vector3dList& X,
    const Vector2dList& x, const AbsolutePoseOptions& options = {},
    const std::optional<AbsolutePose>& initial = std::nullopt);

}  // namespace stratview
