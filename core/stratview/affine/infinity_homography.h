// Two views at the affine level (seed 000 §3.2, §4.2, §6.2; eq. 15–17, 28–30, 55).
//
// Conventions: P̃1 = [P1 | p1], P̃2 = [P2 | p2], both finite (det ≠ 0).
//   H∞ = P2 P1⁻¹ maps vanishing points of image 1 to image 2 (eq. 15): v2 ∼ H∞ v1.
//   e2 = p2 − H∞ p1 (eq. 12), e1 = p1 − P1 P2⁻¹ p2; with these scales H∞ e1 = −e2 (eq. 30).
//   F = [e2]ₓ H∞ (eq. 16) has the scale of FundamentalFromProjections.
//   r∞ = H∞ᵀ e2 / ‖e2‖² (eq. 17) so that H∞ = S + e2 r∞ᵀ.
//   Normalised (eq. 28–29): e2_N = e2/‖e2‖ (the seed prints "e/‖e′‖"), r∞N = H∞ᵀ e2_N,
//   L_N = P2ᵀ e2_N, ν_N = p2ᵀ e2_N; then H∞ = S + e2_N r∞Nᵀ.
//   Swapped fundamental (eq. 30): with F′ = [e1]ₓ H∞⁻¹ (the pair taken in the other order) the
//   scale-consistent relation is F′ = Fᵀ / det(H∞); the seed prints F′ = det(H∞) Fᵀ, which does
//   not hold for det H∞ ≠ ±1 (checked numerically; follows from [Mx]ₓ = det(M) M⁻ᵀ[x]ₓM⁻¹).
// Plane Π with world equation πᵀX = 0, π = [n; π4]: its homography is H_Π = H∞ + e2 ν_Πᵀ
//   (eq. 55) with ν_Π = P1⁻ᵀ n / (nᵀ P1⁻¹ p1 − π4), and r_Π = r∞ + ν_Π (§6.2 table).
#pragma once

#include <Eigen/Core>

#include "stratview/base/types.h"
#include "stratview/projective/two_view.h"

namespace stratview {

// eq. (15). Throws unless both cameras are finite.
Eigen::Matrix3d InfinityHomography(const Matrix3x4d& P1, const Matrix3x4d& P2);

// e1 = p1 − P1 P2⁻¹ p2, the scale-consistent first epipole (H∞ e1 = −e2).
Eigen::Vector3d FirstEpipole(const Matrix3x4d& P1, const Matrix3x4d& P2);

// eq. (17): r∞ = H∞ᵀ e2/‖e2‖².
Eigen::Vector3d PlaneAtInfinityVector(const Matrix3x4d& P1, const Matrix3x4d& P2);

// H∞ = S + e2 r∞ᵀ (inverse of eq. 17 given F): with S and the unit e2 of Epipoles(F),
// H∞ ∼ S + e2 rᵀ where r = r∞ computed relative to that unit e2.
Eigen::Matrix3d InfinityHomographyFromPlaneVector(const Eigen::Matrix3d& F,
                                                  const Eigen::Vector3d& r_inf);

// eq. (28–29).
struct NormalizedAffineQuantities {
  Eigen::Vector3d e_N;      // e2/‖e2‖
  Eigen::Vector3d r_inf_N;  // H∞ᵀ e_N
  Eigen::Vector3d L_N;      // P2ᵀ e_N
  double nu_N = 0.0;        // p2ᵀ e_N
  double e_norm = 0.0;      // ‖e2‖ (μ of Table 2)
};
NormalizedAffineQuantities NormalizedAffine(const Matrix3x4d& P1, const Matrix3x4d& P2);

// F′ = [e1]ₓ H∞⁻¹ with the scale-consistent e1 (the fundamental matrix of the swapped pair,
// equal to FundamentalFromProjections(P2, P1)).
Eigen::Matrix3d SwappedFundamental(const Matrix3x4d& P1, const Matrix3x4d& P2);

// Table 2, affine level: P̃1 = [I | 0] 𝒜, P̃2 = [H∞ | e2_N] 𝒜 with 𝒜 = [P1 p1; 0ᵀ ‖e2‖].
struct CanonicalAffinePair {
  Matrix3x4d first;       // [I | 0]
  Matrix3x4d second;      // [H∞ | e2_N]
  Eigen::Matrix4d T;      // 𝒜 (affine: last row [0 0 0 μ])
  Eigen::Matrix3d H_inf;  // P2 P1⁻¹
  Eigen::Vector3d e_N;    // e2/‖e2‖
  static ParameterCount Parameters() { return {10, 12}; }
};
CanonicalAffinePair CanonicalAffine(const Matrix3x4d& P1, const Matrix3x4d& P2);

// The unimodular (Q, s) representation (seed 000 §4.2): P̃1 = κ1 [I | 0] 𝒰,
// P̃2 = κ2 [Q | s] 𝒰 with 𝒰 = [M V; 0ᵀ 1], det M = 1.
//   kUnitDeterminant: κ_i = ∛det P_i, det Q = 1, Q = H∞/∛det H∞, s = e2/∛det P2
//     (= A′T/∛det A′ for P̃2 = λ′A′[R′|T′]; the seed prints 1/det A′ without the cube root).
//   kUnitTranslation: κ1 = ∛det P1, κ2 = ‖e2‖, so ‖s‖ = 1, s = e2_N and Q = κ1 H∞/‖e2‖
//     (the seed's Q = P′P⁻¹/‖e′‖ for det P1 = 1).
enum class UnimodularNormalization { kUnitDeterminant, kUnitTranslation };
struct UnimodularPair {
  Eigen::Matrix3d Q;
  Eigen::Vector3d s;
  Eigen::Matrix4d U;                                       // 𝒰, with det of its 3×3 block = 1
  double kappa1 = 1.0;                                     // P̃1 = kappa1 [I | 0] U
  double kappa2 = 1.0;                                     // P̃2 = kappa2 [Q | s] U
  static ParameterCount Parameters() { return {11, 11}; }  // Q, s: 11 once one scale is fixed
};
UnimodularPair Unimodular(
    const Matrix3x4d& P1, const Matrix3x4d& P2,
    UnimodularNormalization normalization = UnimodularNormalization::kUnitDeterminant);

// eq. (55): ν_Π for the world plane π (4-vector, πᵀX = 0), scale-consistent with H∞ and e2.
// Throws if the plane passes through the first centre (H_Π undefined).
Eigen::Vector3d AffinePlaneVector(const Matrix3x4d& P1, const Matrix3x4d& P2,
                                  const Eigen::Vector4d& plane);

// H_Π = H∞ + e2 ν_Πᵀ (eq. 55): x2 ∼ H_Π x1 for images of points of the plane.
Eigen::Matrix3d PlaneHomographyFromProjections(const Matrix3x4d& P1, const Matrix3x4d& P2,
                                               const Eigen::Vector4d& plane);

}  // namespace stratview
