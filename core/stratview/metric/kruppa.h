// Self-calibration from infinity homographies (seed 000 §6.4 eq. 63, §7.3 eq. 65, §8.2).
//
// Convention: K = A Aᵀ (Kruppa matrix, eq. 7), K_j = H∞ij K_i H∞ijᵀ for H∞ij with det = 1
// (eq. 63, the scale that makes it exact for H∞ = A_j R A_i⁻¹ with det A_i = det A_j).
// Constant intrinsics: K = H K Hᵀ is linear in the 6 entries of K. For one H∞ (rotation about
// axis u) its null space is two-dimensional, K = λ AAᵀ + μ (Au)(Au)ᵀ; with ≥ 2 motions whose axes
// are not parallel it is one-dimensional (unique K). The one-parameter family is resolved by user
// constraints: zero skew or square pixels (a quadratic in the family parameter: every real root
// is returned, roots giving a K that is not positive definite are flagged degenerate, §8.2) or a
// known principal point (linear).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "stratview/base/types.h"

namespace stratview {

// eq. (63): A′ with K′ = H K Hᵀ (H normalised to det 1, K′ to K′(2,2) = 1).
Eigen::Matrix3d UpdateCalibration(const Eigen::Matrix3d& A, const Eigen::Matrix3d& H_inf);

struct CalibrationOptions {
  bool zero_skew = false;
  bool square_pixels = false;                         // implies zero skew for the test
  std::optional<Eigen::Vector2d> principal_point;     // known (u0, v0)
  double null_space_tol = 1e-8;                       // σ/σ_max below which a direction is null
  // A candidate whose max ‖H K Hᵀ − K‖/‖K‖ exceeds this is flagged degenerate ("inconsistent"):
  // the intrinsics are not constant, or the H∞'s (the plane at infinity) are wrong.
  double max_residual = 1e-3;
  void Check() const;
};

struct CalibrationCandidate {
  Eigen::Matrix3d K = Eigen::Matrix3d::Zero();  // K(2,2) = 1
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();  // zero if degenerate
  double residual = 0.0;    // max over H of ‖H K Hᵀ − K‖/‖K‖, plus the constraint residual
  bool degenerate = false;  // K not positive definite or rank-deficient
  std::string reason;
};

struct CalibrationResult {
  std::vector<CalibrationCandidate> candidates;  // sorted: non-degenerate first, by residual
  int best = -1;                                 // index into candidates, −1 if none
  std::vector<Eigen::Matrix3d> family;           // basis of the solutions of K = H K Hᵀ
  std::string status;  // "ok", "one-parameter family (parallel rotation axes or one motion)",
                       // "pure translation", "underconstrained", "no valid root"
};

// Constant intrinsics from one or more infinity homographies (any scale each).
CalibrationResult CalibrateFromInfinityHomographies(const std::vector<Eigen::Matrix3d>& H,
                                                    const CalibrationOptions& options = {});

}  // namespace stratview
