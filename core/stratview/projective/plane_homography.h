// Plane homographies between two views (seed 000 §3.3, §6.2; eq. 18–25).
//
// Convention: x2 ∼ H x1 for the images of a point of the plane Π; x2ᵀ F x1 = 0; e2 is the unit
// second epipole returned by Epipoles(F) (its sign is fixed there).
// A matrix H is compatible with F iff Hᵀ F + Fᵀ H = 0 (eq. 19) ⇔ F ∼ [e2]ₓ H (eq. 20).
// Relative representation of Π (eq. 25): λ H = S + e2 r_Πᵀ, with S = EpipolarProjection(F) and
// the scale λ fixed by [e2]ₓ (λ H) = F. Since e2 is unit, r_Π = (λH)ᵀ e2.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "stratview/base/types.h"
#include "stratview/projective/two_view.h"

namespace stratview {

// ‖HᵀF + FᵀH‖ / (‖H‖ ‖F‖) — zero for a compatible pair (eq. 19).
double CompatibilityResidual(const Eigen::Matrix3d& H, const Eigen::Matrix3d& F);

// CompatibilityResidual(H, F) ≤ tol. Throws for invalid F (rank ≠ 2) or non-finite H.
bool IsCompatibleHomography(const Eigen::Matrix3d& H, const Eigen::Matrix3d& F,
                            double tol = kMeasuredTolerance);

// eq. (25): r_Π for a compatible H (any scale). Throws if H is not compatible with F
// (residual > tol) or if H ∼ S (H e1 = 0, plane through C2 — still returns r = 0 then).
Eigen::Vector3d PlaneVector(const Eigen::Matrix3d& H, const Eigen::Matrix3d& F,
                            double tol = kMeasuredTolerance);

// H_Π = S + e2 rᵀ (eq. 25).
Eigen::Matrix3d HomographyFromPlaneVector(const Eigen::Matrix3d& F, const Eigen::Vector3d& r);

// The homography induced by the plane through three (or more, in least squares) scene points
// given by their images x1_i ↔ x2_i, plus F (seed 000 §3.3: "each of them being defined by three
// corresponding points"). Solves x2_i × (S x1_i + e2 (r·x1_i)) = 0 for r. Inputs are homogeneous
// 3-vectors. Throws for fewer than three points, or for a degenerate configuration (collinear
// points, points on the epipolar line through e1… — the system has rank < 3).
Eigen::Matrix3d HomographyFromFundamentalAndPoints(const Eigen::Matrix3d& F, const Vector3dList& x1,
                                                   const Vector3dList& x2);

// Relative affine frame of a reference plane Π (seed 000 §7.1), from image data only:
// P1 = [I | 0], P2 = [H | e2] with H ∼ H_Π scaled so that [e2]ₓ H = F (unit e2 of Epipoles(F)).
// Π is the plane at infinity of this frame (its points have X4 = 0). Two such frames built for
// the pairs 1–2 and 1–3 with the same Π give reconstructions that differ by an affine map
// (diag(1, 1, 1, λ)), not a general homography. Throws if H is not compatible with F.
// Homography x2 ∼ H x1 from ≥ 4 correspondences (homogeneous, w ≠ 0) by the normalised DLT
// (Hartley: each image's points to centroid 0 and mean distance √2), least squares for > 4.
// Throws for < 4 points or a degenerate configuration (three of four collinear).
Eigen::Matrix3d EstimateHomography(const Vector3dList& x1, const Vector3dList& x2);
// The same, but std::nullopt for a degenerate configuration (coincident or collinear points —
// legal data, e.g. a RANSAC sample); still throws for bad input (sizes, non-finite, w = 0).
std::optional<Eigen::Matrix3d> TryEstimateHomography(const Vector3dList& x1,
                                                     const Vector3dList& x2);

// RMS transfer error ‖x2 − H x1‖ (pixels, image 2) of H over the correspondences.
double HomographyTransferRms(const Eigen::Matrix3d& H, const Vector3dList& x1,
                             const Vector3dList& x2);

CameraPair RelativeAffineCameras(const Eigen::Matrix3d& F, const Eigen::Matrix3d& H_plane);

}  // namespace stratview
