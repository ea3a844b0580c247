// Affine calibration: locating H∞ (seed 000 §7.2, §7.3, §8.2).
//
// Convention: H∞ maps vanishing points of image 1 to image 2 (v2 ∼ H∞ v1), x2ᵀ F x1 = 0.
//   Vanishing points are images of points of the plane at infinity, so H∞ is the F-compatible
//   homography through them: H∞ = S + e2 r∞ᵀ with r∞ from v2_i × (S v1_i + e2 r∞ᵀ v1_i) = 0
//   (three pairs determine it, more in least squares; the epipole pair is implied by the
//   compatibility with F).
//   Pure translation of an unchanged camera: H∞ = I (exact).
//   Far points: the F-compatible homography through the images of distant points — an
//   approximation of H∞ whose error decreases with the depth of the points.
//   Average homography: the homography of all correspondences — an approximation when the
//   translation is negligible (exact for pure rotation).
//   Modulus test (§7.3): for equal intrinsics H∞ ∼ A R A⁻¹, so after normalising det H∞ = 1 its
//   three eigenvalues all have modulus 1.
#pragma once

#include <Eigen/Core>

#include "stratview/base/types.h"

namespace stratview {

// H∞ from ≥ 3 pairs of corresponding vanishing points (homogeneous) and F.
// Throws for fewer than three pairs or a degenerate configuration (collinear vanishing points).
Eigen::Matrix3d InfinityHomographyFromVanishingPoints(const Eigen::Matrix3d& F,
                                                      const Vector3dList& v1,
                                                      const Vector3dList& v2);

// Pure translation: H∞ = I. Returns the compatibility residual of I with F (≈ 0 iff F is
// antisymmetric, i.e. the motion is a pure translation with unchanged intrinsics).
double PureTranslationResidual(const Eigen::Matrix3d& F);

// Far-point approximation of H∞ (the F-compatible homography through ≥ 3 far points).
Eigen::Matrix3d InfinityHomographyFromFarPoints(const Eigen::Matrix3d& F, const Vector3dList& x1,
                                                const Vector3dList& x2);

// "Average homography" approximation of H∞ (seed 000 §7.2, after eq. 64): the homography fitted
// to all correspondences, ignoring parallax. Exact for a pure rotation; an approximation whose
// error grows with the translation relative to the depths. Not constrained by F.
Eigen::Matrix3d InfinityHomographyAverage(const Vector3dList& x1, const Vector3dList& x2);

// Moduli of the eigenvalues of H/∛det H, sorted decreasingly. Throws for singular H.
Eigen::Vector3d InfinityHomographyModuli(const Eigen::Matrix3d& H);

// The spread of the eigenvalue moduli of H, largest over smallest (1 for a homography conjugate
// to a scaled rotation, as an infinity homography of equal intrinsics is; +∞ for a singular H or
// a failed decomposition). Scale invariant; never throws for finite H.
double InfinityHomographyModuliSpread(const Eigen::Matrix3d& H);

// True if all moduli are within tol of 1 (equal intrinsics are then possible; a necessary
// condition, seed 000 §7.3 and §8.2).
bool ModuliSuggestEqualIntrinsics(const Eigen::Matrix3d& H, double tol = 1e-6);

}  // namespace stratview
