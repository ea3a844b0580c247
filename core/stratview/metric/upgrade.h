// The projective → affine → metric ladder for N views with constant intrinsics
// (seed 000 §6.4, §7.3, eq. 50 and 63).
//
// 1. Plane at infinity from the modulus constraint (§7.3): for constant intrinsics every
//    H∞ij ∼ A R_ij A⁻¹ has eigenvalues of equal modulus, i.e. with the characteristic polynomial
//    λ³ − c2 λ² + c1 λ − c0, c2³ c0 = c1³. In the canonical frame of the first pair
//    (P1 = [I | 0], P_i = [M_i | t_i]) the plane at infinity is (vᵀ, 1)ᵀ and H∞1i = M_i − t_i vᵀ;
//    the constraints of all pairs (1, i) and (i, j) are solved for v by Levenberg–Marquardt
//    (Ceres) from many log-uniformly scaled random starts (the basin of the true plane is small:
//    ~1 start in 20–100 reaches it on random 5-view scenes), after a common Osborne balancing of
//    the H∞'s (a similarity, so eigenvalue moduli are unchanged). Only planes giving a positive
//    definite K are accepted; the one with the smallest residual is kept. If none is found the
//    status says so — a wrong plane is never returned silently.
// 2. K from all H∞1i (eq. 63, CalibrateFromInfinityHomographies).
// 3. Upgrade homography ℋ (eq. 50 up to the similarity): ℋ = 𝒯⁻¹ 𝒯_P 𝒯_A with 𝒯 the projective
//    canonical 𝒯 of the first pair, 𝒯_P = [I 0; −vᵀ 1], 𝒯_A = [A 0; 0ᵀ 1]; metric cameras are
//    P_i ℋ (= λ_i A [R_i | t_i]) and metric points ℋ⁻¹ X.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "stratview/base/types.h"
#include "stratview/metric/kruppa.h"
#include "stratview/projective/multi_view.h"

namespace stratview {

struct PlaneAtInfinityOptions {
  int num_starts = 1000;
  std::uint64_t seed = 1;
  double accept_residual = 1e-6;  // modulus residual below which a start counts as a solution
  // Stop once the best plane has been reached by this many starts with a residual below
  // accept_residual, or, when no plane found reaches accept_residual (noisy data), once
  // min_starts_noisy random starts (after the initial planes) have been tried and at least one
  // gave a positive definite K — the local minima found are kept; otherwise go on to num_starts.
  // 0: no random start once an initial plane gave a positive definite K.
  int stop_after_solutions = 2;
  int min_starts_noisy = 1000;
  // Random starts after which the search gives up when none has reached an admissible plane (a
  // positive definite K, equal moduli) — for callers with other candidates to fall back on (0:
  // num_starts).
  int max_starts_without_plane = 0;
  int max_candidates = 3;  // distinct planes kept (best first)
  // Planes (in the frame of the input cameras) tried as the first starts, e.g. the null vector
  // of a dual quadric; the random starts follow.
  std::vector<Eigen::Vector4d> initial_planes;
  // An initial plane that converges to an exact solution (residual < accept_residual) stops the
  // search at once. Off when several exact solutions are expected (three views).
  bool trust_initial_planes = true;
  // More views than this: the multi-start uses the pairs of this many views spread evenly over
  // the sequence (view 0 included), and every local minimum found is then refined on the pairs
  // (0, j) and (j−1, j) of every view j — O(views) pairs; all pairs (O(views²)) took 1.7 s at
  // 1000 views (0: all pairs throughout; a start costs O(views²)).
  int max_search_views = 12;
  // A minimum whose infinity homographies H∞0j (any view j) have eigenvalue moduli spread by more
  // than this ratio, largest over smallest, is a spurious root of the modulus polynomial, not a
  // plane at infinity (whose H∞ are conjugate to rotations: ratio 1, 1.04 at most on entry-P10 with
  // real noise). The quartic also vanishes where H∞ nears rank one (c0, c1 → 0): on real sequences
  // with coplanar centres (Strecha's entry-P10, castle-P30) every minimum the multi-start reached
  // was such a root, ratios 5–10⁴, some with residual 10⁻⁹ (below that of the true plane). 0: no
  // check.
  double max_moduli_ratio = 2.0;
  void Check() const;
};

struct PlaneCandidate {
  Eigen::Vector4d plane = Eigen::Vector4d::Zero();
  double residual = 0.0;
  int hits = 0;  // starts that converged to it
};

struct ModulusSolution {
  Eigen::Vector4d plane = Eigen::Vector4d::Zero();  // π∞ in the frame of the input cameras
  double residual = 0.0;                            // RMS normalised modulus residual
  int starts_converged = 0;                         // starts that reached a plane with PD K
  int starts_tried = 0;
  int starts_unequal_moduli = 0;           // starts whose minimum failed max_moduli_ratio
  std::vector<PlaneCandidate> candidates;  // distinct local minima with PD K, best first
  // "ok" (residual < accept_residual), "approximate: …" (noisy data: the best local minimum, to
  // be verified by metric bundle adjustment), or why no plane was found.
  std::string status;
};

// Needs ≥ 3 finite cameras; throws for fewer.
ModulusSolution LocatePlaneAtInfinityModulus(const Matrix34dList& Ps,
                                             const PlaneAtInfinityOptions& options = {});

// In the projective canonical frame of the first pair (P1 = [I | 0], P_i = [M_i | t_i], Table 4)
// with the plane at infinity (vᵀ, 1)ᵀ: the infinity homographies H∞1i = M_i − t_i vᵀ (i ≥ 1),
// and the upgrade ℋ = 𝒯⁻¹ 𝒯_P 𝒯_A with 𝒯_P = [I 0; −vᵀ 1], 𝒯_A = [A 0; 0ᵀ 1] (eq. 50 up to
// the similarity): metric cameras P_i ℋ.
std::vector<Eigen::Matrix3d> InfinityHomographiesFromFirst(const CanonicalNView& canonical,
                                                           const Eigen::Vector3d& v);
// CalibrateFromInfinityHomographies of those H∞1i; none when one is singular (the plane passes
// through an optical centre — legal for a candidate plane, not the plane at infinity).
std::optional<CalibrationResult> TryCalibrateFromPlane(const CanonicalNView& canonical,
                                                       const Eigen::Vector3d& v,
                                                       const CalibrationOptions& options);
Eigen::Matrix4d UpgradeHomography(const CanonicalNView& canonical, const Eigen::Vector3d& v,
                                  const Eigen::Matrix3d& A);

// The normalised modulus residual (c2³c0 − c1³)/(|c0| ‖H‖³) of one homography, with c_k the
// coefficients of its characteristic polynomial (c0 = det H): 0 for equal moduli, invariant to
// the scale of H. Divided by |det H| rather than ‖H‖⁶, the polynomial's spurious roots near
// rank one (c0, c1 → 0, where (c2³c0 − c1³)/‖H‖⁶ also vanishes) are not zeros: with ‖H‖⁶ the
// multi-start reached only such roots on real sequences (entry-P10, castle-P30). +∞ for a
// singular H.
double ModulusResidual(const Eigen::Matrix3d& H);

struct MetricUpgrade {
  Eigen::Matrix4d H = Eigen::Matrix4d::Identity();  // metric cameras P_i H
  Matrix34dList cameras;                            // P_i H
  std::vector<Eigen::Matrix3d> A;                   // per view, from the metric cameras
  Eigen::Vector4d plane_at_infinity = Eigen::Vector4d::Zero();
  CalibrationResult calibration;
  std::string status;  // "ok" or the reason
};

// Ladder with a given plane at infinity (e.g. from LocatePlaneAtInfinityModulus or from
// affine calibration): K from the H∞1i, then ℋ. Throws for < 2 cameras.
MetricUpgrade UpgradeWithPlaneAtInfinity(const Matrix34dList& Ps, const Eigen::Vector4d& plane,
                                         const CalibrationOptions& options = {});

// Whole ladder for constant intrinsics: modulus constraint → K → ℋ.
MetricUpgrade UpgradeConstantIntrinsics(const Matrix34dList& Ps,
                                        const PlaneAtInfinityOptions& options = {});

}  // namespace stratview
