// Stratified invariants of a point structure (seed 001 §1, Table 1; seed 000 §6.2). A structure
// is known up to a transformation of its stratum: projective (any 4×4 H), affine (π∞ known: the
// points are expressed in a frame where π∞ = (0, 0, 0, 1)), similarity (after self-calibration:
// a Euclidean frame up to scale), Euclidean (metric scale known). The invariants of every stratum
// up to the structure's own can be computed; asking for a more specific one throws
// (a projective reconstruction has no angles).
//
// Complete invariant sets (all numbers are invariants of the requested group, and determine the
// configuration up to it):
//   projective: the §10.1 canonical-frame coordinates of points 6.. in the frame of points 1..5
//               (3(n−5) numbers, n ≥ 6);
//   affine:     the affine (barycentric) coordinates of points 5.. in the frame of points 1..4 —
//               ratios of tetrahedral volumes V(X 2 3 4)/V(1 2 3 4), … (3(n−4), n ≥ 5);
//   similarity: coordinates in the frame of points 1..3 (origin x1, x-axis towards x2, x2 at unit
//               distance, x3 in the xy half-plane y > 0): 3n − 7 numbers, n ≥ 3;
//   euclidean:  the same without the scaling (3n − 6 numbers).
// Named measurements: volume ratio (affine), ratio of lengths on parallel lines (affine,
// parallelism checked), midpoint (affine), angle and length ratio (similarity), length (Euclidean).
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "stratview/base/types.h"
#include "stratview/invariants/primitives.h"

namespace stratview {

struct Structure {
  Stratum stratum = Stratum::projective;
  Vector4dList points;  // homogeneous, in a frame of that stratum
};

// A projective structure with a known plane at infinity becomes affine: the points are mapped by
// an H with H⁻ᵀ π∞ ∼ (0, 0, 0, 1). Throws for a zero or non-finite π∞; points on π∞ stay at
// infinity (the affine measurements refuse them).
Structure AffineStructure(const Vector4dList& points, const Eigen::Vector4d& plane_at_infinity);

struct StratifiedInvariants {
  Stratum level = Stratum::projective;
  Eigen::VectorXd values;
  std::vector<std::string> names;  // e.g. "x6.a/d", "x5.barycentric1", "x3.y"
};
StratifiedInvariants PointInvariants(const Structure& s, Stratum level);

// The individual measurements (indices into s.points). Each checks s.stratum.
double VolumeRatio(const Structure& s, const std::array<int, 4>& a,
                   const std::array<int, 4>& b);  // affine
double ParallelLengthRatio(const Structure& s, int a0, int a1, int b0, int b1,
                           double parallel_tol = 1e-6);                  // affine
Eigen::Vector4d Midpoint(const Structure& s, int a, int b);              // affine
double Angle(const Structure& s, int vertex, int a, int b);              // similarity, radians
double LengthRatio(const Structure& s, int a0, int a1, int b0, int b1);  // similarity
double Length(const Structure& s, int a, int b);                         // euclidean

}  // namespace stratview
