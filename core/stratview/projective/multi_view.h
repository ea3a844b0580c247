// Three and N views at the projective level (seed 000 §5.2–5.4, Tables 3–4; seed 001 §6).
//
// Notation (seed 000 §5): M_ij maps view i to view j; v_ij is a quantity in view i relative to
// view j. So e_ij is the epipole in view i (the image of C_j), S_ij = S of the pair (i, j),
// r∞ij = r∞ of the pair (i, j). Fundamental matrices follow stratview's convention
// x_jᵀ F_ij x_i = 0 (so the seed's F31 is our F13ᵀ).
// Scale-consistent quantities come from cameras (eq. 12, 15, 17); normalised ones (eq. 28–29)
// carry a subscript N, with β1 = ‖e31‖/‖e21‖, β2 = ‖e32‖/‖e21‖, γ1 = ‖e21‖/‖e12‖ (eq. 37, 40),
// q_N1 = r∞N12 − r∞N13/β1, q_N2 = r∞N23/β2 − γ1 r∞N21 (eq. 41).
// Three-view canonical form (Table 3, first decomposition):
//   P̃1 = [I | 0] 𝒯, P̃2 = [S12 | e_N21] 𝒯, P̃3 = [S13 − β1 e_N31 q_N1ᵀ | β1 e_N31] 𝒯,
// with 𝒯 the projective 𝒯 of the pair (1, 2).
// Trifocal constraints (eq. 42, indices corrected — the OCR prints "F31 e32 = e21 × e13"; the
// line F31e32 lies in image 1, so it is e12 × e13): F31 e32 ∼ e12 × e13, F12 e13 ∼ e23 × e21,
// F23 e21 ∼ e31 × e32, with the seed's F_ij mapping points of view i to lines of view j.
#pragma once

#include <Eigen/Core>
#include <map>
#include <optional>
#include <utility>

#include "stratview/base/types.h"
#include "stratview/projective/two_view.h"

namespace stratview {

// All the quantities of seed 000 eq. (35)–(41) for three finite cameras.
struct ThreeViewProjective {
  Eigen::Matrix3d S12, S13, S23;
  Eigen::Vector3d e21, e31, e32, e12;  // scale-consistent epipoles (eq. 12)
  Eigen::Vector3d e_N21, e_N31, e_N32, e_N12;
  Eigen::Vector3d q1, q2;                         // eq. (36)
  Eigen::Vector3d q_N1, q_N2;                     // eq. (41)
  double beta1 = 0.0, beta2 = 0.0, gamma1 = 0.0;  // eq. (37), (40)
};
ThreeViewProjective ThreeViewProjectiveFromProjections(const Matrix3x4d& P1, const Matrix3x4d& P2,
                                                       const Matrix3x4d& P3);

// Projective composition (eq. 38–39): from the descriptions 1–2 and 2–3 and the additional
// parameters (β2, q_N2, γ1, e_N12), the description 1–3: S13 and β1 e_N31.
struct ProjectiveComposition {
  Eigen::Matrix3d S13;
  Eigen::Vector3d beta1_e_N31;  // β1 e_N31
};
ProjectiveComposition ComposeProjective(const Eigen::Matrix3d& S12, const Eigen::Vector3d& e_N21,
                                        const Eigen::Matrix3d& S23, const Eigen::Vector3d& e_N32,
                                        double beta2, const Eigen::Vector3d& q_N2, double gamma1,
                                        const Eigen::Vector3d& e_N12);

// Trifocal consistency (eq. 42) of three fundamental matrices in stratview's convention
// (x2ᵀF12x1 = 0, x3ᵀF13x1 = 0, x3ᵀF23x2 = 0): the sines of the angles between the two lines of
// each of the three constraints. All ≈ 0 for consistent F's; a caller thresholds max().
Eigen::Vector3d TrifocalResidual(const Eigen::Matrix3d& F12, const Eigen::Matrix3d& F13,
                                 const Eigen::Matrix3d& F23);

// Local → global for a triplet (seed 000 §5.4 and §8.1): from F12, F13, F23 (each up to scale),
// the global projective representation (S12, e_N21, S13, e_N31, β1, q_N1) and cameras
// P1 = [I | 0], P2 = [S12 | e_N21], P3 = [S13 − β1 e_N31 q_N1ᵀ | β1 e_N31] reproducing the three
// F's. β1 q_N1 and β1 are found as in eq. (49) — by writing that the pair (2, 3) has fundamental
// matrix ∼ F23 — but solved as one linear least-squares problem (seed 001 Prop. 4.4: P3ᵀF23P2
// antisymmetric), which is the "vector division" of §5.4 in least squares and stays well defined
// under noise. Throws for invalid F's, and for collinear centres (β1, q_N1 not determined).
struct ThreeViewReconstruction {
  Matrix3x4d P1, P2, P3;
  Eigen::Matrix3d S12, S13;
  Eigen::Vector3d e_N21, e_N31, q_N1;
  double beta1 = 0.0;
  Eigen::Vector3d trifocal_residual;  // TrifocalResidual of the input F's
  double f23_residual = 0.0;          // relative residual of the least-squares fit of F23
};
ThreeViewReconstruction ThreeViewFromFundamentals(const Eigen::Matrix3d& F12,
                                                  const Eigen::Matrix3d& F13,
                                                  const Eigen::Matrix3d& F23);

// The direct linear alternative for one new camera: P with F(P_i, P) ∼ F_i for two or more
// known cameras P_i (F_i in the convention xᵀ F_i x_i = 0), from the null vector of the stacked
// antisymmetry conditions Pᵀ F_i P_i + P_iᵀ F_iᵀ P = 0 (10 each). Throws if the cameras' centres
// and the new one are collinear or the F's are too few (the null space is not one-dimensional).
Matrix3x4d CameraFromFundamentals(const Matrix34dList& known,
                                  const std::vector<Eigen::Matrix3d>& F);

// N views from pairwise F's (keys (i, j), i < j, with x_jᵀ F x_i = 0): P0 = [I | 0], P1 from
// F(0,1) (cameras_from_fundamental), then each later view k from its F's with ≥ 2 earlier views
// (CameraFromFundamentals) — a chain with overlap, or any graph where every view k ≥ 2 sees two
// earlier ones. Throws naming the first view that cannot be placed.
using FundamentalGraph = std::map<std::pair<int, int>, Eigen::Matrix3d>;
Matrix34dList CamerasFromFundamentalGraph(const FundamentalGraph& F, int num_views);

// Resection (seed 001 §6, DLT): P with x_i ∼ P X_i from ≥ 6 correspondences (normalised DLT;
// the space points are homogeneous and may lie at or near infinity: they are whitened, not
// dehomogenised).
// Throws for fewer than six points or a degenerate configuration (e.g. coplanar points).
Matrix3x4d ResectCamera(const Vector4dList& X, const Vector3dList& x);
// The same for robust loops: nullopt for a degenerate configuration; throws only for bad input.
std::optional<Matrix3x4d> TryResectCamera(const Vector4dList& X, const Vector3dList& x);

// Transfer (seed 000 §9; seed 001 §6): the image in `target` of the point seen at x_a, x_b in two
// other views, by triangulation then projection. Throws when the point is in the critical set
// (on the baseline of views a, b: the triangulation is not determined).
Eigen::Vector3d PredictPoint(const Matrix3x4d& Pa, const Matrix3x4d& Pb, const Matrix3x4d& target,
                             const Eigen::Vector3d& xa, const Eigen::Vector3d& xb);

// Table 4, projective level: 𝓘_i = P̃_i 𝒯⁻¹ with 𝒯 the projective 𝒯 of the pair (1, 2), so
// P̃_i = 𝓘_i 𝒯 exactly; 𝓘_1 = [I | 0], 𝓘_2 = [S12 | e_N21]. Counts: 11N − 15 + 15.
struct CanonicalNView {
  Matrix34dList cameras;
  Eigen::Matrix4d T;
  ParameterCount parameters;
};
CanonicalNView CanonicalProjectiveNView(const Matrix34dList& Ps);

}  // namespace stratview
