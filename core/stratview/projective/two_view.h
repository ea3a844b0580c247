// Two views at the projective level (seed 000 §3.1, §3.4, §4; seed 001 §4).
//
// Conventions (used everywhere in stratview):
//   x2ᵀ F x1 = 0 for corresponding points x1 (image 1) ↔ x2 (image 2);
//   e1 = epipole in image 1 (F e1 = 0), e2 = epipole in image 2 (Fᵀ e2 = 0);
//   the "second" camera is P̃2 = [P2 | p2]; the canonical first camera is [I | 0].
// Scale-consistent quantities (seed 000 §4.2): from cameras, e2 = p2 − P2 P1⁻¹ p1 (eq. 12) and
// F = [e2]ₓ P2 P1⁻¹ (eq. 13) keep the scale of the camera matrices.
// Epipolar projection (eq. 11, 24): S = −[e2]ₓ F / ‖e2‖², so that F = [e2]ₓ S and Sᵀ e2 = 0.
//   (The seed's "main results" paragraph of §3.1 prints S = [e′]ₓF/‖e′‖² and eq. (14) prints
//   S = [e′]ₓ²H∞/‖e′‖²; both lose a minus sign — eq. (11) and (16) have it. Verified numerically.)
#pragma once

#include <Eigen/Core>

#include "stratview/base/types.h"

namespace stratview {

// Tolerances sized for measured data. Matrices estimated from images, or typed in as papers
// print them (4 significant digits: relative errors up to 5e-5 per entry, so an F's σ3/σ1 and a
// plane homography's compatibility residual ≈ 1e-4), are consistent only to that precision; the
// functions that take them use them in least squares (the epipoles are the singular vectors of
// the smallest singular value, π∞ and r_Π are least-squares solutions) and report the residual.
// Exact data sit near 1e-15; a matrix beyond these is not of the kind asked for (a random 3×3 has
// σ3/σ1 ≈ 0.1–0.3).
inline constexpr double kMeasuredTolerance = 1e-3;
// σ3/σ1 (of the equilibrated F) up to which F counts as rank 2.
inline constexpr double kFundamentalRankTolerance = kMeasuredTolerance;
// σ2/σ1 at or below which F has rank 1 (a degenerate matrix, not a noisy one).
inline constexpr double kFundamentalRankOneTolerance = 1e-7;

// Throws unless F is finite, and of rank 2 (σ3/σ1 ≤ rank_tol and σ2/σ1 >
// kFundamentalRankOneTolerance), the singular values being those of F after an exact diagonal
// equilibration (so that pixel-coordinate F's, whose entries span many orders of magnitude, are
// judged by their shape, not their units).
void CheckFundamental(const Eigen::Matrix3d& F, double rank_tol = kFundamentalRankTolerance);

// Closest rank-2 matrix in Frobenius norm (zeroes σ3). Throws for rank < 2.
Eigen::Matrix3d EnforceRank2(const Eigen::Matrix3d& F);

// eq. (12): e2 = p2 − P2 P1⁻¹ p1, the image of C1 in view 2 with the scale of the cameras.
// Requires P1 finite. Throws if the centres coincide (e2 ≈ 0).
Eigen::Vector3d SecondEpipole(const Matrix3x4d& P1, const Matrix3x4d& P2);

// F with x2ᵀ F x1 = 0. If P1 is finite this has exactly the scale of eq. (13),
// F = [e2]ₓ P2 P1⁻¹; it is computed from the determinant (bilinear) form, which needs no inverse
// and so stays accurate for ill-conditioned cameras. If P1 has its centre at infinity the
// determinant form itself is returned. Throws if the centres coincide.
Eigen::Matrix3d FundamentalFromProjections(const Matrix3x4d& P1, const Matrix3x4d& P2);

struct EpipolePair {
  Eigen::Vector3d e1;  // F e1 = 0, unit norm
  Eigen::Vector3d e2;  // Fᵀ e2 = 0, unit norm
};
// Unit epipoles; sign fixed so that the largest-magnitude entry is positive. Throws unless F has
// rank 2.
EpipolePair Epipoles(const Eigen::Matrix3d& F, double rank_tol = kFundamentalRankTolerance);

// eq. (11) with the unit e2 of Epipoles(F): S = −[e2]ₓ F, so that F = [e2]ₓ S and Sᵀe2 = 0.
// Note that eq. (11), S = −[e′]ₓF/‖e′‖², scales like 1/‖e′‖: S is tied to the scale chosen for e′.
Eigen::Matrix3d EpipolarProjection(const Eigen::Matrix3d& F);

// eq. (14)/(16) with the sign of (16): S = −[e2]ₓ² P2 P1⁻¹ / ‖e2‖² for the scale-consistent
// e2 = SecondEpipole(P1, P2); then FundamentalFromProjections(P1, P2) = [e2]ₓ S, and
// S = EpipolarProjection(F)/‖e2‖. This is the S of the canonical pair [S | e2_N] (Table 2).
Eigen::Matrix3d EpipolarProjectionFromProjections(const Matrix3x4d& P1, const Matrix3x4d& P2);

// §3.4: S′ = [e1]ₓ Sᵀ [e2]ₓ with unit epipoles — the epipolar projection of the swapped pair
// (∼ EpipolarProjection(Fᵀ)).
Eigen::Matrix3d SwappedEpipolarProjection(const Eigen::Matrix3d& F);

// eq. (26): G = [e2]ₓ F [e1]ₓ with unit epipoles; maps lines to points, F = [e2]ₓ G [e1]ₓ.
Eigen::Matrix3d DualFundamental(const Eigen::Matrix3d& F);

// Parameter counts of one level of a canonical decomposition (seed 000 Tables 2–4).
struct ParameterCount {
  int invariant = 0;  // parameters of the invariant description 𝓘, 𝓘′
  int transform = 0;  // parameters of the non-measurable transformation 𝒯
  int total() const { return invariant + transform; }
};

// Table 2, projective level: P̃1 = [I | 0] 𝒯, P̃2 = [S | e2_N] 𝒯 with
//   e2_N = e2/‖e2‖ (eq. 28), S = −[e2_N]ₓ² H∞ (H∞ = P2 P1⁻¹), and
//   𝒯 = [P1 p1; L_Nᵀ ν_N], L_N = P2ᵀ e2_N, ν_N = p2ᵀ e2_N (eq. 29).
// Both products reproduce the inputs exactly (to rounding), scale included. Requires P1 finite.
struct CanonicalProjectivePair {
  Matrix3x4d first;     // [I | 0]
  Matrix3x4d second;    // [S | e2_N]
  Eigen::Matrix4d T;    // 𝒯 ∈ GL4
  Eigen::Matrix3d S;    // epipolar projection
  Eigen::Vector3d e_N;  // normalised second epipole e2/‖e2‖
  static ParameterCount Parameters() { return {7, 15}; }
};
CanonicalProjectivePair CanonicalProjective(const Matrix3x4d& P1, const Matrix3x4d& P2);
// Its 𝒯 from the normalised second epipole e_N, unchecked (for loops over one pair transformed
// by known maps, e.g. A⁻¹ P_i, whose epipole follows from the first camera's centre).
Eigen::Matrix4d CanonicalFrame(const Matrix3x4d& P1, const Matrix3x4d& P2,
                               const Eigen::Vector3d& e_N);

// seed 001 Prop. 4.6 and the SVD factorisation: F = [t]ₓ M with
//   F = U diag(r, s, 0) Vᵀ, [t]ₓ = U Z Uᵀ, M = U E diag(r, s, α) Vᵀ.
struct FundamentalFactorization {
  Eigen::Matrix3d M;
  Eigen::Vector3d t;  // ∼ e2
};
FundamentalFactorization FactorizeFundamental(const Eigen::Matrix3d& F, double alpha = 1.0);

// A realization of F (seed 001 Prop. 4.6 + Theorem 4.8): P1 = [I | 0], P2 = [M + t aᵀ | λ t]
// with (M, t) from FactorizeFundamental(F, 1). Every realization with P1 = [I | 0] has this form
// for some (a, λ ≠ 0) (Theorem 4.8: they differ by H⁻¹ = [I 0; aᵀ λ]); a = 0, λ = 1 by default.
struct CameraPair {
  Matrix3x4d P1;
  Matrix3x4d P2;
};
CameraPair CamerasFromFundamental(const Eigen::Matrix3d& F,
                                  const Eigen::Vector3d& a = Eigen::Vector3d::Zero(),
                                  double lambda = 1.0);

// The 4×4 G that relates two realizations: Q1 ∼ P1 G and Q2 ∼ P2 G (seed 001 Theorem 4.8),
// found by linear least squares with Q1 = P1 G exactly and Q2 = μ P2 G. `residual` is the
// relative residual of that system: ≈ 0 iff the two pairs are projectively equivalent.
struct PairTransform {
  Eigen::Matrix4d G;
  double residual = 0.0;
};
PairTransform TransformBetweenCameraPairs(const Matrix3x4d& P1, const Matrix3x4d& P2,
                                          const Matrix3x4d& Q1, const Matrix3x4d& Q2);

}  // namespace stratview
