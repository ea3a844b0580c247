// Chirality (cheirality) of a projective reconstruction and the quasi-affine test of a candidate
// plane at infinity (Hartley, "Chirality", IJCV 26(1), 1998; the seeds' projective stratum leaves
// the sign of every camera and point free: P ∼ −P, X ∼ −X).
//
// Conventions: observation k of point j in camera i has depth sign sign((P_i X_j)₃). Signs
// σ_i, τ_j ∈ {±1} make the reconstruction chirality-consistent when σ_i τ_j (P_i X_j)₃ > 0 for
// every observation (the signed cameras σ_i P_i and points τ_j X_j then have every observed
// point in front, up to the frame's orientation). The cofactor centre of P = [M | p] is
// C_k = (−1)^k det(P without column k), k = 0…3: P C = 0 and C₃ = −det M, so for a metric camera
// K R [I | −c] (det M > 0) C = −det M (c, 1).
// A plane π is quasi-affine for the signed reconstruction — it can be the plane at infinity of a
// frame where every observed point lies in front of its cameras — iff for one sign s and one
// orientation δ (the frame's, unknown projectively: det H < 0 flips it)
//   s πᵀ(τ_j X_j) > 0 for every point and s δ πᵀ(σ_i C_i) < 0 for every camera
// (in a metric frame with s = δ = 1: points have X₃ = 1 > 0, centres C₃ = −det M < 0). A plane
// that violates it cuts the point cloud (or separates a camera from the points): a metric
// bundle adjustment started from it cannot move the points across, and ends with them behind.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "stratview/base/types.h"
#include "stratview/projective/bundle_adjustment.h"

namespace stratview {

// The cofactor centre of P (see above); throws unless P is finite-valued and of rank 3.
Eigen::Vector4d CofactorCentre(const Matrix3x4d& P);

struct ChiralitySigns {
  std::vector<int> camera;  // σ_i ∈ {±1}
  std::vector<int> point;   // τ_j ∈ {±1}; 0 for a point without observations
  double consistent = 0.0;  // share of the observations with σ_i τ_j (P_i X_j)₃ > 0
};

// Signs by a breadth-first search over the camera–point graph, then alternating majority votes
// (points, then cameras, until no sign changes; at most 20 passes), camera 0 at +1: exact for a
// consistent reconstruction, the most consistent found otherwise (mismatched observations stay
// inconsistent). Throws for bad input (an observation out of range, a camera not finite-valued or
// of rank < 3, a zero or non-finite point).
ChiralitySigns SolveChiralitySigns(const Matrix34dList& Ps, const Vector4dList& X,
                                   const std::vector<Observation>& observations);

struct QuasiAffineCheck {
  int points = 0;             // points with an observation
  int point_violations = 0;   // of them on the wrong side of the plane (the least over s, δ)
  int camera_violations = 0;  // cameras on the wrong side, for the same s and δ
  int orientation = 1;        // δ of the least violations
  double consistent = 0.0;    // ChiralitySigns::consistent
  bool quasi_affine() const { return point_violations == 0 && camera_violations == 0; }
  double point_violation_share() const {
    return points > 0 ? static_cast<double>(point_violations) / points : 0.0;
  }
};

// The quasi-affine test of `plane` (4-vector, ‖π‖ > 0) for the reconstruction, with the signs
// of SolveChiralitySigns. Points with an inconsistent observation are left out of the count
// (they are mismatches, not evidence about the plane). Throws for bad input.
QuasiAffineCheck CheckQuasiAffine(const Matrix34dList& Ps, const Vector4dList& X,
                                  const std::vector<Observation>& observations,
                                  const Eigen::Vector4d& plane);

}  // namespace stratview
