// Transfer of points into a third view (seed 001 §6). Convention: x_bᵀ F_ab x_a = 0 (F_ab maps
// view a to epipolar lines in view b); points homogeneous 3-vectors.
//
//  · Epipolar transfer: x3 = (F13 x1) × (F23 x2). Fails for points near the trifocal plane (the
//    plane of the three centres): there the two epipolar lines are (nearly) parallel —
//    `sine_angle` (sine of the angle between the two lines in view 3) measures it.
//  · Trifocal tensor T_i^{jk} (i: view 1, j: view 2, k: view 3) from cameras:
//    T_i^{qr} = (−1)^{i+1} det[ã^i; b^q; c^r] with ã^i = P1 without row i, b^q row q of P2, c^r row
//    r of P3. Incidence: l2ᵀ (Σ_i x1^i T_i) l3 = 0 for any lines l2 ∋ x2, l3 ∋ x3; point transfer
//    x3 ∼ (Σ_i x1^i T_i)ᵀ l2 for any line l2 through x2 other than the epipolar line — we take the
//    dominant left singular vector of (Σ_i x1^i T_i)ᵀ [x2]ₓ (all lines through x2 at once). Its
//    critical set is one-dimensional: x1 on the baseline of views 1–2 (the matrix vanishes).
//  · Linear estimation from ≥ 7 triplets: [x2]ₓ (Σ_i x1^i T_i) [x3]ₓ = 0 (4 independent equations
//    per triplet), Hartley-normalised in each image, ‖T‖ = 1 by SVD, then denormalised.
//  · Transfer by projective reconstruction: triangulate from views 1–2 (P1, P2 — e.g. from F),
//    resect P3 by DLT from ≥ 6 reference points, project. Critical set: points on the baseline
//    of views 1–2 (their rays coincide), flagged by σ3/σ1 of the unit vectors X, C1, C2.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "stratview/base/types.h"

namespace stratview {

using TrifocalTensor = std::array<Eigen::Matrix3d, 3>;  // T[i](j, k)

struct TransferPoint {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();  // homogeneous, view 3
  bool degenerate = false;                      // in (or near) the method's critical set
  double conditioning = 0;                      // method-specific, see below; small = critical
  std::string reason;
};

// conditioning = |sin| of the angle between the two epipolar lines in view 3; degenerate if
// below `min_sine` (default 0.01 ≈ 0.6°). Throws for bad F's.
TransferPoint EpipolarTransfer(const Eigen::Matrix3d& F13, const Eigen::Matrix3d& F23,
                               const Eigen::Vector3d& x1, const Eigen::Vector3d& x2,
                               double min_sine = 0.01);

TrifocalTensor TrifocalTensorFromCameras(const Matrix3x4d& P1, const Matrix3x4d& P2,
                                         const Matrix3x4d& P3);
TrifocalTensor EstimateTrifocalTensor(const Vector3dList& x1, const Vector3dList& x2,
                                      const Vector3dList& x3);

// conditioning = σ1 of (Σ x1^i T_i)ᵀ[x2]ₓ relative to ‖T‖ (unit x1, x2); degenerate if below
// `min_conditioning` or if σ2/σ1 > 0.5 (x2 inconsistent with x1: no dominant direction).
TransferPoint TrifocalTransfer(const TrifocalTensor& T, const Eigen::Vector3d& x1,
                               const Eigen::Vector3d& x2, double min_conditioning = 1e-6);

// Residual of the point–point–point incidence [x2]ₓ(Σ x1^i T_i)[x3]ₓ, relative (0 for an exact
// triplet).
double TrifocalResidual(const TrifocalTensor& T, const Eigen::Vector3d& x1,
                        const Eigen::Vector3d& x2, const Eigen::Vector3d& x3);

struct ReconstructionTransfer {
  Matrix3x4d P3 = Matrix3x4d::Zero();
  std::vector<TransferPoint> points;  // conditioning = σ3/σ1 of [X C1 C2] (0 on the baseline)
};
// Reference triplets (≥ 6) resect P3; each query (x1, x2) is triangulated and projected.
// Points with σ3/σ1([X C1 C2]) < `min_conditioning` are flagged (near the baseline: the critical
// set).
ReconstructionTransfer TransferByReconstruction(const Matrix3x4d& P1, const Matrix3x4d& P2,
                                                const Vector3dList& ref1, const Vector3dList& ref2,
                                                const Vector3dList& ref3,
                                                const Vector3dList& query1,
                                                const Vector3dList& query2,
                                                double min_conditioning = 1e-3);

}  // namespace stratview
