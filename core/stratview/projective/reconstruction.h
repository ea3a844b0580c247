// Triangulation (seed 001 §4.3) and its non-linear refinement (Ceres).
//
// Convention: x_i ∼ P_i X for homogeneous image points x_i (3-vectors) and X a homogeneous
// 4-vector. Results are unit-norm 4-vectors with the sign that puts the point in front of the
// first camera when that is defined (last coordinate ≥ 0 otherwise).
#pragma once

#include <Eigen/Core>
#include <optional>

#include "stratview/base/types.h"

namespace stratview {

// Linear (DLT) triangulation from two or more views: the null vector of the stacked
// [x_i]ₓ P_i rows (rows normalised). Throws for fewer than two views, mismatched sizes, or a
// degenerate geometry (the rays do not determine a point: coincident centres, a point on the
// baseline).
Eigen::Vector4d TriangulatePoint(const Matrix34dList& Ps, const Vector3dList& xs);

// TriangulatePoint without validating its inputs (sizes, finiteness, ranks): for inner loops
// whose callers already checked them. Still throws for a degenerate geometry.
Eigen::Vector4d TriangulatePointUnchecked(const Matrix34dList& Ps, const Vector3dList& xs);
// The same for robust loops: nullopt for a degenerate geometry instead of an exception.
std::optional<Eigen::Vector4d> TryTriangulatePoint(const Matrix34dList& Ps, const Vector3dList& xs);

// seed 001 §4.3 for the canonical pair P1 = [I | 0], P2 = [M | t]: M x1 = β x2 − α t gives
// X = [x1; α]. Throws if x1 lies on the epipolar line degenerate set (x2, M x1, t dependent in
// the wrong way).
Eigen::Vector4d TriangulateCanonicalPair(const Matrix3x4d& P2, const Eigen::Vector3d& x1,
                                         const Eigen::Vector3d& x2);

// Many points, two views: TriangulatePoint for each pair.
Vector4dList TriangulatePoints(const Matrix3x4d& P1, const Matrix3x4d& P2, const Vector3dList& x1,
                               const Vector3dList& x2);

struct TriangulationRefinementOptions {
  int max_iterations = 50;
  double function_tolerance = 1e-14;
  void Check() const;
};

// Minimises the reprojection error Σ ‖π(P_i X) − π(x_i)‖² over X on the unit sphere of ℝ⁴
// (Ceres, SphereManifold), starting from the DLT. Returns the refined point; throws like
// TriangulatePoint. Points x_i must be finite (w ≠ 0).
Eigen::Vector4d TriangulatePointRefined(const Matrix34dList& Ps, const Vector3dList& xs,
                                        const TriangulationRefinementOptions& options = {});

// Root-mean-square reprojection error in pixels of X in the given views (the quantity
// TriangulatePointRefined minimises).
double ReprojectionError(const Matrix34dList& Ps, const Vector3dList& xs, const Eigen::Vector4d& X);

// A line segment seen in two views (image segments s1, s2 = (x0, y0, x1, y1) of the same 3D
// line, not necessarily the same extent): the 3D segment whose end points are the back-projected
// rays of s1's end points met with the plane P2ᵀ l2 of s2's line l2 (x ∼ P X on the plane).
// Returns (X0, X1) finite 3D points (the cameras must give a finite frame, e.g. metric or
// affine). Throws for non-finite input, a zero-length segment, or a segment on an epipolar line
// (the two planes coincide: the line is not determined).
std::pair<Eigen::Vector3d, Eigen::Vector3d> TriangulateSegment(const Matrix3x4d& P1,
                                                               const Eigen::Vector4d& s1,
                                                               const Matrix3x4d& P2,
                                                               const Eigen::Vector4d& s2);

}  // namespace stratview
