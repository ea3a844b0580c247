// Plane primitives and the hierarchy of plane transformations (seed 001 §3, Table 1).
//
// Conventions: points x and lines l are homogeneous 3-vectors with l·x = 0 for incidence (eq. 10);
// a conic is a symmetric 3×3 C with xᵀCx = 0 (§3.4). Under the point map x′ = T x:
//   l′ = T⁻ᵀ l (§3.2),   C′ = T⁻ᵀ C T⁻¹ (§3.4),   dual (line) conic C* = adj(C) ∼ C⁻¹.
// Duality (§3.3): the line through p, q is p × q; the meet of lines l, m is l × m.
// Table 1 strata, from the most general: projective (8 dof), affine (6: last row (0, 0, 1)),
// similarity (4: s·[R | t]), Euclidean (3: [R | t]). Rotations may include reflections only if
// `allow_reflection` is set (Table 1 has proper rotations).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

#include "stratview/base/types.h"

namespace stratview {

// The strata of a transformation group (or of what a reconstruction is known up to), from the
// most general to the most specific. A structure known at stratum s has every invariant of the
// strata ≤ s (Table 1: "transformations lower in the table inherit the invariants of those above").
enum class Stratum { projective = 0, affine = 1, similarity = 2, euclidean = 3 };
std::string StratumName(Stratum s);
Stratum StratumFromName(const std::string& name);  // throws for an unknown name

Eigen::Vector3d LineThrough(const Eigen::Vector3d& p, const Eigen::Vector3d& q);  // p × q
Eigen::Vector3d Meet(const Eigen::Vector3d& l, const Eigen::Vector3d& m);         // l × m

Eigen::Vector3d TransformPoint2D(const Eigen::Matrix3d& T, const Eigen::Vector3d& x);  // T x
Eigen::Vector3d TransformLine2D(const Eigen::Matrix3d& T, const Eigen::Vector3d& l);   // T⁻ᵀ l
Eigen::Matrix3d TransformConic(const Eigen::Matrix3d& T, const Eigen::Matrix3d& C);  // T⁻ᵀ C T⁻¹
Eigen::Matrix3d DualConic(const Eigen::Matrix3d& C);  // adj(C) (defined for singular C too)

// The conic through five points (exact, DLT null vector) or the algebraic least-squares conic of
// ≥ 5 points (Hartley-conditioned, then mapped back). Throws for < 5 points or a degenerate set
// (four collinear points, coincident points: the conic is not unique).
Eigen::Matrix3d FitConic(const Vector3dList& x);

// The least-specific stratum containing T (relative tolerance `tol` on the defining equalities,
// T normalised so that ‖T‖ = 1 … and T₃₃ = 1 for the affine tests). Throws for singular T.
Stratum ClassifyTransform(const Eigen::Matrix3d& T, double tol = 1e-9,
                          bool allow_reflection = false);

// The transformation of the given stratum mapping x1_i to x2_i (homogeneous, finite points),
// least squares for more points than the minimum (Euclidean 2, similarity 2, affine 3,
// projective 4). Euclidean/similarity: closed-form Procrustes (Umeyama) — least squares in
// x2's coordinates; affine: linear least squares; projective: normalised DLT.
// Throws for too few points or a degenerate configuration.
Eigen::Matrix3d EstimateTransform2D(const Vector3dList& x1, const Vector3dList& x2,
                                    Stratum stratum);
// The same in space (4×4, X2_i ∼ T X1_i): Euclidean/similarity 3, affine 4, projective 5 points
// (normalised DLT, 3 equations per point). Throws for too few points or a degenerate
// configuration (coplanar points for affine/projective).
Eigen::Matrix4d EstimateTransform3D(const Vector4dList& X1, const Vector4dList& X2,
                                    Stratum stratum);
// The same two, but std::nullopt for a degenerate configuration (legal data, e.g. a RANSAC
// sample); they still throw for bad input (lengths, too few points, non-finite, w = 0).
std::optional<Eigen::Matrix3d> TryEstimateTransform2D(const Vector3dList& x1,
                                                      const Vector3dList& x2, Stratum stratum);
std::optional<Eigen::Matrix4d> TryEstimateTransform3D(const Vector4dList& X1,
                                                      const Vector4dList& X2, Stratum stratum);

}  // namespace stratview
