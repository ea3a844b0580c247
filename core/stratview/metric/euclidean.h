// Two views at the Euclidean level (seed 000 §4, §6.1, §6.2; eq. 50–55, 61).
//
// Conventions: P̃ = λ_w A [R_w | T_w] (camera.h). The relative motion between the normalised
// camera frames is M2 = R M1 + T (eq. 51), R = R′_w R_wᵀ, T = T′_w − R T_w (Table 2), t = T/‖T‖.
//   E = [T]ₓ R (eq. 53), x̂2ᵀ E x̂1 = 0 for normalised points x̂ = A⁻¹ x.
//   F = A2⁻ᵀ E A1⁻¹ (eq. 52; the §6.2 table prints A′⁻¹ without the transpose).
//   H∞ = A2 R A1⁻¹ up to scale; e2 ∼ A2 T.
//   Plane nᵀM = d (camera-1 frame): H = A2 (R + T nᵀ/d) A1⁻¹ (eq. 54 — with T, not the unit t),
//   ν_Π = A1⁻ᵀ n/d (eq. 55) and n/d = A1ᵀ ν_Π (the text after eq. 55 prints r_Π = r∞ + A⁻¹n/d;
//   it is A⁻ᵀ).
// Stratification (eq. 50): the projective 𝒯 of CanonicalProjective factors exactly as
//   𝒯 = λ_w · 𝒯_P 𝒯_A D Λ,  𝒯_P = [I 0; r∞Nᵀ 1],  𝒯_A = [A1 0; 0ᵀ 1],
//   D = [R_w T_w/λ; 0ᵀ 1],  Λ = diag(1, 1, 1, λ),  λ = ‖e2‖/λ_w.
//   So the projective canonical pair moves to the affine frame by P ↦ P 𝒯_P (points X ↦ 𝒯_P⁻¹X)
//   and from there to the metric frame by P ↦ P 𝒯_A (X ↦ 𝒯_A⁻¹ X).
#pragma once

#include <Eigen/Core>
#include <array>

#include "stratview/base/types.h"
#include "stratview/projective/two_view.h"

namespace stratview {

// Throws unless R is a rotation (‖RᵀR − I‖ ≤ tol, det R > 0).
void CheckRotation(const Eigen::Matrix3d& R, double tol = 1e-9, const char* name = "R");

// eq. (53).
Eigen::Matrix3d EssentialFromMotion(const Eigen::Matrix3d& R, const Eigen::Vector3d& T);
// eq. (52).
Eigen::Matrix3d FundamentalFromEssential(const Eigen::Matrix3d& E, const Eigen::Matrix3d& A1,
                                         const Eigen::Matrix3d& A2);
// eq. (61).
Eigen::Matrix3d EssentialFromFundamental(const Eigen::Matrix3d& F, const Eigen::Matrix3d& A1,
                                         const Eigen::Matrix3d& A2);

// Throws unless E is an essential matrix: σ1 ≈ σ2 (relative tol) and σ3 ≈ 0.
void CheckEssential(const Eigen::Matrix3d& E, double tol = 1e-6);

struct RelativeMotion {
  Eigen::Matrix3d R;
  Eigen::Vector3d T;  // scale-consistent T = T′_w − R T_w (‖T‖ = baseline in world units)
};
// Table 2 (R = R′_w R_wᵀ, T = T′_w − R T_w) from two finite cameras.
RelativeMotion RelativeMotionFromProjections(const Matrix3x4d& P1, const Matrix3x4d& P2);

// The four (R, t) with [t]ₓR ∼ E, ‖t‖ = 1: (R_a, t), (R_a, −t), (R_b, t), (R_b, −t).
std::array<RelativeMotion, 4> EssentialCandidates(const Eigen::Matrix3d& E);

// E → (R, t) with the cheirality choice: the candidate that puts most of the correspondences
// (normalised homogeneous points, x̂2ᵀ E x̂1 = 0) in front of both cameras. Throws for bad E, no
// points, or if no candidate has a point in front of both cameras.
struct EssentialDecomposition {
  Eigen::Matrix3d R;
  Eigen::Vector3d t;     // unit
  int num_in_front = 0;  // correspondences in front of both cameras for the chosen candidate
  int num_points = 0;
};
EssentialDecomposition DecomposeEssential(const Eigen::Matrix3d& E, const Vector3dList& x1,
                                          const Vector3dList& x2);

// Table 2, Euclidean level: P̃1 = A1 [I | 0] 𝒮, P̃2 = ρ A2 [R | t] 𝒮 with
//   𝒮 = λ_w [R_w T_w; 0ᵀ ‖T‖] and ρ = λ′_w/λ_w (the ratio of the cameras' scales, kept so that
//   both products are exact).
struct CanonicalEuclideanPair {
  Matrix3x4d first;   // A1 [I | 0]
  Matrix3x4d second;  // ρ A2 [R | t]
  Eigen::Matrix4d T;  // 𝒮 (a similarity times a scalar)
  Eigen::Matrix3d A1, A2, R;
  Eigen::Vector3d t;
  double scale_ratio = 1.0;  // ρ
  double baseline = 0.0;     // ‖T‖ (λ of Table 2)
  static ParameterCount Parameters() { return {15, 7}; }
};
CanonicalEuclideanPair CanonicalEuclidean(const Matrix3x4d& P1, const Matrix3x4d& P2);

// eq. (50) for a pair of finite cameras.
struct StratifiedFactorization {
  Eigen::Matrix4d T_P;     // [I 0; r∞Nᵀ 1]
  Eigen::Matrix4d T_A;     // [A1 0; 0ᵀ 1]
  Eigen::Matrix4d D;       // [R_w T_w/λ; 0ᵀ 1]
  Eigen::Matrix4d Lambda;  // diag(1, 1, 1, λ)
  double scale = 1.0;      // λ_w
  Eigen::Matrix4d Product() const { return scale * T_P * T_A * D * Lambda; }
};
StratifiedFactorization FactorizeStratified(const Matrix3x4d& P1, const Matrix3x4d& P2);

// 𝒯_P for a given r∞N (projective → affine upgrade of the canonical frame).
Eigen::Matrix4d ProjectiveToAffine(const Eigen::Vector3d& r_inf_N);
// 𝒯_A for given intrinsics of the first camera (affine → metric).
Eigen::Matrix4d AffineToMetric(const Eigen::Matrix3d& A1);

// The §6.2 table for a world plane π (πᵀX = 0): projective r_Π, affine ν_Π, Euclidean n/d in the
// frame of camera 1 (scaled by λ_w so that it is the true n/d).
struct StratifiedPlane {
  Eigen::Vector3d r;         // r_Π = r∞ + ν_Π (relative to the scale-consistent e2)
  Eigen::Vector3d nu;        // ν_Π
  Eigen::Vector3d n_over_d;  // n/d with nᵀM = d in camera-1 coordinates
};
StratifiedPlane StratifyPlane(const Matrix3x4d& P1, const Matrix3x4d& P2,
                              const Eigen::Vector4d& plane);

}  // namespace stratview
