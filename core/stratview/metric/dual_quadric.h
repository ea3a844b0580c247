// Metric directly from projective: the linear absolute dual quadric (Triggs 1997; Pollefeys et
// al. 1999/2002), for comparison with the stratified ladder and as an initialisation for
// varying intrinsics. Convention: the dual image of the absolute conic of view i is
// K_i = A_i A_iᵀ ∼ P_i Q* P_iᵀ (the Kruppa matrix of seed 000 eq. 7), Q* a 4×4 symmetric matrix
// of rank 3 whose null vector is the plane at infinity; Q* = ℋ diag(1, 1, 1, 0) ℋᵀ gives the
// upgrade ℋ (metric cameras P_i ℋ, points ℋ⁻¹ X).
//
// Model: zero skew and a known principal point per view (or one for all), square pixels
// optional, focal lengths free per view. After normalising each camera by
// N_i = [1/s 0 −u_i/s; 0 1/s −v_i/s; 0 0 1] (s a focal-size scale) the constraints on
// ω_i = N_i P_i Q* P_iᵀ N_iᵀ are linear in the 10 entries of Q*: ω01 = ω02 = ω12 = 0 and, with
// square pixels, ω00 = ω11. They are solved by SVD with one reweighting by 1/ω22 (Pollefeys),
// then Q* is projected to the nearest rank-3 positive semi-definite matrix.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "stratview/base/types.h"

namespace stratview {

struct DualQuadricOptions {
  // One principal point for all views, or one per view (pixels). Required.
  std::vector<Eigen::Vector2d> principal_points;
  bool square_pixels = true;
  double scale = 0.0;  // s; ≤ 0: |u| + |v| of the first principal point (≈ image size)
  double focal_prior_weight = 0.0;  // > 0: soft ω00 = ω22 (focal ≈ s), biased; off by default
  int reweight_iterations = 2;
  // Noisy data: clip negative eigenvalues among the three largest to 1e-6·λ_max instead of
  // failing; the status then starts with "approximate" (use as an initialisation only).
  bool clip_eigenvalues = false;
  void Check(int num_views) const;
};

// The outcome of the linear dual quadric, typed (DualQuadricResult::status says why in words).
enum class DualQuadricOutcome { kOk, kApproximate, kTooFewViews, kDegenerate };

struct DualQuadricResult {
  DualQuadricOutcome outcome = DualQuadricOutcome::kDegenerate;
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();  // rank 3, PSD, ‖Q‖ = 1
  Eigen::Matrix4d H = Eigen::Matrix4d::Identity();
  Eigen::Vector4d plane_at_infinity = Eigen::Vector4d::Zero();
  Matrix34dList cameras;                                  // P_i ℋ
  std::vector<Eigen::Matrix3d> A;                         // per view (A(2,2) = 1)
  Eigen::Vector4d eigenvalues = Eigen::Vector4d::Zero();  // of the unconstrained Q*, by |λ| desc.
  double residual = 0.0;   // RMS of the normalised linear constraints
  double condition = 0.0;  // σ_1 / σ_(9) of the linear system (σ_10 is the solution)
  std::string status;      // "ok", "approximate: …" (clipped), or why not
                           // ("degenerate: …", "too few views")
};

// Needs ≥ 3 finite cameras (≥ 9 independent constraints: 4 per view with square pixels, 3
// without — then ≥ 4 views). Throws for bad input.
DualQuadricResult SelfCalibrateDualQuadric(const Matrix34dList& Ps,
                                           const DualQuadricOptions& options);

}  // namespace stratview
