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
  bool square_pixels = false;                      // implies zero skew for the test
  std::optional<Eigen::Vector2d> principal_point;  // known (u0, v0)
  double null_space_tol = 1e-8;                    // σ/σ_max below which a direction is null
  // A candidate whose max ‖H K Hᵀ − K‖/‖K‖ exceeds this is flagged degenerate ("inconsistent"):
  // the intrinsics are not constant, or the H∞'s (the plane at infinity) are wrong.
  double max_residual = 1e-3;
  // 0: the null-space dimension from null_space_tol; 2: treat the two smallest singular vectors
  // as the one-parameter family (rotation axes known to be parallel, noisy data).
  int family_dimension = 0;
  void Check() const;
};

struct CalibrationCandidate {
  Eigen::Matrix3d K = Eigen::Matrix3d::Zero();  // K(2,2) = 1
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();  // zero if degenerate
  double residual = 0.0;  // max over H of ‖H K Hᵀ − K‖/‖K‖, plus the constraint residual
  bool degenerate = false;  // K not positive definite or rank-deficient
  std::string reason;
};

// The outcome of K = H K Hᵀ, typed (CalibrationResult::status says it in words).
enum class CalibrationOutcome {
  kOk,                  // a unique solution (up to scale)
  kOneParameterFamily,  // one motion or parallel rotation axes (resolved by constraints, or not)
  kPureTranslation,     // H∞ = I: no constraint
  kUnderconstrained,    // a three-dimensional family
  kNoValidRoot          // candidates, all degenerate
};

struct CalibrationResult {
  CalibrationOutcome outcome = CalibrationOutcome::kOk;
  std::vector<CalibrationCandidate> candidates;  // sorted: non-degenerate first, by residual
  int best = -1;                                 // index into candidates, −1 if none
  std::vector<Eigen::Matrix3d> family;           // basis of the solutions of K = H K Hᵀ
  std::string status;  // "ok", "one-parameter family (parallel rotation axes or one motion)",
                       // "pure translation", "underconstrained", "no valid root"
};

// Whether H is finite and far enough from singular to be an infinity homography (|det H| >
// 1e-14 ‖H‖³): what the functions below require of each H∞ (they throw otherwise).
bool IsNonSingularHomography(const Eigen::Matrix3d& H);

// Constant intrinsics from one or more infinity homographies (any scale each).
CalibrationResult CalibrateFromInfinityHomographies(const std::vector<Eigen::Matrix3d>& H,
                                                    const CalibrationOptions& options = {});

// Calibration updating along a sequence (seed 000 §6.4, eq. 63, for a zooming camera): with
// infinity homographies H∞0i from the first view to view i (e.g. PropagateInfinityHomography or
// from a known plane at infinity), K_i ∼ H∞0i K_0 H∞0iᵀ — exact for any intrinsics, since the
// scale of K is fixed by K(2,2) = 1. A view is flagged `changed` when its A differs from the
// previous view's by more than change_tol (relative, largest entry); `moduli_equal` is the
// necessary test of §7.3 on H∞(i−1)i (moduli 1 after det normalisation, tolerance moduli_tol).
struct CalibrationSequence {
  std::vector<Eigen::Matrix3d> A;  // per view, A[0] = A0
  std::vector<bool> changed;       // changed[0] = false
  std::vector<bool> moduli_equal;  // moduli_equal[0] = true
  std::vector<int> segments;       // first view of each run of constant intrinsics
};
CalibrationSequence PropagateCalibration(const Eigen::Matrix3d& A0,
                                         const std::vector<Eigen::Matrix3d>& H_inf_from_first,
                                         double change_tol = 1e-6, double moduli_tol = 1e-6);

}  // namespace stratview
