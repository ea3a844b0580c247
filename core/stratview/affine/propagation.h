// Three and N views at the affine level (seed 000 §5.1, §5.4, §6.3; eq. 33–34, 48, 56–59).
//
// Notation as in projective/multi_view.h: H∞ij maps view i to view j, e_ij is the epipole in
// view i (image of C_j); scale-consistent from cameras (eq. 12, 15).
//   Composition (eq. 33–34): H∞13 = H∞23 H∞12, e31 = H∞23 e21 + e32; unimodular (Q, s) with the
//   unit-determinant normalisation: Q13 = Q23 Q12, s31 = Q23 s21 + s32.
//   Normalised (eq. 48): β1 e_N31 = H∞23 e_N21 + β2 e_N32, solved for (β1, β2) in least squares
//   (the "vector division" of §5.4).
//   eq. (56): F13 = cof(H∞23) F12 + F23 H∞12 with cof(M) = det(M) M⁻ᵀ (the M* of eq. 57).
// Propagation (§6.3): the plane at infinity of a projective frame, as a 4-vector π∞ (π∞ᵀX = 0
// for points at infinity), is fixed by H∞ of one pair; from it, H∞ of every other pair follows.
#pragma once

#include <Eigen/Core>

#include "stratview/base/types.h"
#include "stratview/projective/multi_view.h"

namespace stratview {

struct AffineComposition {
  Eigen::Matrix3d H13;
  Eigen::Vector3d e31;
};
// eq. (33–34) with scale-consistent inputs.
AffineComposition ComposeAffine(const Eigen::Matrix3d& H12, const Eigen::Vector3d& e21,
                                const Eigen::Matrix3d& H23, const Eigen::Vector3d& e32);

// (β1, β2) of eq. (48) in least squares from H∞23 (scale-consistent) and the unit epipoles.
// Throws if e_N31 ∥ e_N32 (collinear centres: the ratios are not determined).
Eigen::Vector2d AffineEpipoleRatios(const Eigen::Matrix3d& H23, const Eigen::Vector3d& e_N21,
                                    const Eigen::Vector3d& e_N31, const Eigen::Vector3d& e_N32);

// cof(M) = det(M) M⁻ᵀ, with M*[x]ₓy = [Mx]ₓ My (eq. 57).
Eigen::Matrix3d Cofactor(const Eigen::Matrix3d& M);

// The plane at infinity π∞ (unit 4-vector) of the frame of P1, P2, given H∞ of the pair (any
// scale): solves λ H∞ = P2 N (P1 N)⁻¹ linearly in the canonical frame of the pair. `residual`
// is the relative residual: ≈ 0 iff H is compatible with the pair's F. Throws for P1 at
// infinity or an H incompatible beyond `tol`.
struct PlaneAtInfinity {
  Eigen::Vector4d plane;
  double residual = 0.0;
};
PlaneAtInfinity PlaneAtInfinityFromHomography(const Matrix3x4d& P1, const Matrix3x4d& P2,
                                              const Eigen::Matrix3d& H_inf_12,
                                              double tol = kMeasuredTolerance);

// The homography from view i to view j induced by the plane π (x_j ∼ H x_i for its points).
// Throws if π contains the centre of camera i.
Eigen::Matrix3d HomographyFromPlane(const Matrix3x4d& Pi, const Matrix3x4d& Pj,
                                    const Eigen::Vector4d& plane);

// §6.3 from fundamental matrices only: H∞12 (any scale) plus F12, F13, F23 → H∞23 and H∞13,
// each normalised to H(2,2) = 1 (or unit Frobenius norm if H(2,2) ≈ 0).
struct PropagatedInfinityHomographies {
  Eigen::Matrix3d H23, H13;
  Eigen::Vector4d plane_at_infinity;  // in the frame of the ThreeViewFromFundamentals cameras
  ThreeViewReconstruction cameras;
};
PropagatedInfinityHomographies PropagateInfinityHomography(const Eigen::Matrix3d& F12,
                                                           const Eigen::Matrix3d& F23,
                                                           const Eigen::Matrix3d& F13,
                                                           const Eigen::Matrix3d& H_inf_12);

// Table 4, affine level: 𝓘_i = P̃_i 𝒜⁻¹ with 𝒜 the affine 𝒯 of the pair (1, 2), i.e.
// 𝓘_i = [H∞1i | β_i e_N i1] with β_i = ‖e_i1‖/‖e21‖ (β_1 = 0 for 𝓘_1 = [I | 0], β_2 = 1).
// Counts: 11N − 12 + 12.
struct CanonicalAffineNView {
  Matrix34dList cameras;
  Eigen::Matrix4d T;
  std::vector<Eigen::Matrix3d> H_inf;  // H∞1i
  Vector3dList e_N;                    // e_N i1 (zero for i = 1)
  std::vector<double> beta;            // β_i
  ParameterCount parameters;
};
CanonicalAffineNView CanonicalAffineNViewFromProjections(const Matrix34dList& Ps);

// Table 4, affine unimodular level: 𝓘_i = P̃_i 𝒰⁻¹ = κ_i [Q_1i | s_i1] with 𝒰 the unimodular
// transformation of the pair (1, 2) (unit-determinant normalisation, κ_i = ∛det P_i).
// Counts: 11(N − 1) + 11.
struct CanonicalUnimodularNView {
  Matrix34dList cameras;
  Eigen::Matrix4d T;
  std::vector<Eigen::Matrix3d> Q;  // Q_1i (identity for i = 1)
  Vector3dList s;                  // s_i1 (zero for i = 1)
  std::vector<double> kappa;       // κ_i
  ParameterCount parameters;
};
CanonicalUnimodularNView CanonicalUnimodularNViewFromProjections(const Matrix34dList& Ps);

// Canonical decomposition relative to a plane Π (seed 000 §7.1): P̃1 = [I | 0] 𝒯_Π 𝒜,
// P̃2 = [H_Π12 | e_N21] 𝒯_Π 𝒜 with 𝒜 the affine 𝒯 of the pair, 𝒯_Π = [I 0; −‖e21‖ν_Πᵀ 1] and
// H_Π12 = H∞ + e21 ν_Πᵀ (eq. 55). (The seed writes ν_Π = r∞ − r_Π here and ν_Π = r_Π − r∞ in
// §6.2; with the §6.2 sign the last row of 𝒯_Π carries the minus.)
struct CanonicalRelativeAffinePair {
  Matrix3x4d first, second;
  Eigen::Matrix4d T;        // 𝒯_Π 𝒜
  Eigen::Matrix4d T_plane;  // 𝒯_Π
  Eigen::Matrix3d H_plane;  // H_Π12 (scale-consistent)
  Eigen::Vector3d e_N;
};
CanonicalRelativeAffinePair CanonicalRelativeAffine(const Matrix3x4d& P1, const Matrix3x4d& P2,
                                                    const Eigen::Vector4d& plane);

}  // namespace stratview
