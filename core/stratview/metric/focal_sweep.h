// The plane at infinity from an assumed calibration, and a sweep of the focal length (constant
// intrinsics; zero skew, square pixels, a principal-point prior). Candidates for the ladder on
// real noise, where the modulus constraint's minima are flat or misplaced.
//
// Convention: in the projective canonical frame of the first pair (P1 = [I | 0], P_i = [M_i | t_i],
// Table 4) the plane at infinity is (vᵀ, 1)ᵀ and H∞1i = M_i − t_i vᵀ (seed 000 eq. 47). With the
// Kruppa matrix ω = A Aᵀ known, eq. 63 (ω ∼ H∞1i ω H∞1iᵀ) reads
//     M_i ω M_iᵀ − M_i a t_iᵀ − t_i aᵀ M_iᵀ + b t_i t_iᵀ = λ_i ω,   a = ω v,  b = vᵀ ω v,
// which is linear in (a, b, λ_2 … λ_n): 6 equations per view i ≥ 2, solved by least squares
// (b is then re-derived from a; the residual is that of v = ω⁻¹ a itself), then reweighted per
// view (Cauchy weights) so that a few badly reconstructed views do not move the plane. Cameras are
// normalised first (pixels → N x with N = [1/s 0 −u0/s; 0 1/s −v0/s; 0 0 1], each P_i to unit
// norm), so the residual is comparable across focal lengths: the RMS over views of
// ‖H ω Hᵀ/‖H ω Hᵀ‖ − ω/‖ω‖‖ over the best 70 % of the views (0 when A is exactly the calibration
// of a metric reconstruction).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "stratview/base/types.h"

namespace stratview {

struct CalibratedPlane {
  Eigen::Vector4d plane = Eigen::Vector4d::Zero();  // π∞ in the frame of the input cameras
  double residual = 0.0;                            // see the header comment
};

// A = the assumed calibration of every view (pixels). Needs ≥ 3 finite cameras (for two views the
// relaxed system, 6 equations in v, b, λ2, has rank 4); throws for fewer or bad input
// (non-finite, singular A). A rank-deficient system (degenerate motion) gives an infinite residual.
CalibratedPlane PlaneAtInfinityFromCalibration(const Matrix34dList& Ps, const Eigen::Matrix3d& A);

struct FocalSweepOptions {
  Eigen::Vector2d principal_point = Eigen::Vector2d::Zero();  // pixels (e.g. the image centre)
  double scale = 0.0;       // s > 0: the image size (max(w, h)); focal lengths are f/s
  double min_focal = 0.25;  // sweep range, in units of s (log-spaced)
  double max_focal = 6.0;
  int steps = 120;
  int max_candidates = 3;  // local minima of the residual kept, best first
  // More views than this: the sweep and the golden-section polish run on this many views spread
  // evenly over the sequence (the first two, which fix the canonical frame, included) and each
  // candidate's plane and residual are then computed from every view (1000 views: 0.34 s of
  // evaluations over every view). 0: every view throughout.
  int max_views = 100;
  void Check() const;
};

struct FocalCandidate {
  double focal = 0.0;  // pixels
  CalibratedPlane plane;
};

// Local minima of the residual over the sweep (each polished by golden-section search between its
// neighbours), best first. Needs ≥ 3 finite cameras; throws for bad input.
std::vector<FocalCandidate> FocalSweep(const Matrix34dList& Ps, const FocalSweepOptions& options);

}  // namespace stratview
