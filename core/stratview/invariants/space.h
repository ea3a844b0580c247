// Projective invariants of points and lines in space (seed 001 §9–§11). Points are homogeneous
// 4-vectors; every function is invariant to the scale of each input and to X ↦ H X for any
// non-singular 4×4 H. Brackets [i j k l] = det[X_i X_j X_k X_l] of row-equilibrated unit vectors.
//
//  · Six points, three independent invariants (seed 001 eq. 24 form, the one Carlsson's
//    two-view formula (eq. 25) reproduces exactly):
//      I(a; b, c | d; e, f) = [a b d e][a c d f] / ([a b d f][a c d e])
//    (the four lines ab, ac, de, df: eq. 24 is I(1; 2, 3 | 4; 5, 6)); we return
//      I(1; 2, 3 | 4; 5, 6), I(2; 1, 3 | 5; 4, 6), I(3; 1, 2 | 6; 4, 5)
//    whose Jacobian has rank 3 at a general configuration (tested).
//  · eq. (17): [1234][1256] / ([1235][1246]) — the cross ratio of the pencil of planes through the
//    line x1x2 and x3, x4, x5, x6 (§10.1, second construction).
//  · §10.1 canonical frame: the H with H x1..x4 = e1..e4, H x5 ∼ (1, 1, 1, 1); the invariants are
//    the coordinates of H x6 = (a, b, c, d) as (a/d, b/d, c/d).
//  · Labelling-free six-point form: for each of the 15 lines x_i x_j, the j-invariant of its
//    pencil of planes through the other four points, sorted.
//  · Four lines (eq. 18–22): each line as two points (or dually two planes — the same algebra);
//    |λi λj| = det[a_i; b_i; a_j; b_j]; I = (|λ1λ2||λ3λ4|, |λ1λ3||λ2λ4|, |λ1λ4||λ2λ3|) as a unit
//    homogeneous vector (sign fixed). The degenerate configurations of §11.3 (all three
//    components vanish) are detected and named; a line meeting one or two others is not degenerate.
//  · §11.4: the two transversals meeting all four lines (real or complex conjugate) and, on each,
//    the cross ratio of its four intersection points.
//  · §9.1 butterfly: x1, x2 on the hinge, x3, x4 on one wing, x5, x6 on the other; the cross ratio
//    of x1, x2 and the points where x3x4 and x5x6 meet the hinge (measurable in one image).
#pragma once

#include <Eigen/Core>
#include <array>
#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "stratview/base/types.h"

namespace stratview {

struct SpaceInvariantOptions {
  double degenerate_tolerance = 1e-10;  // brackets of unit conditioned vectors below this are zero
  void Check() const;  // std::invalid_argument unless 0 ≤ degenerate_tolerance < 1
};

Eigen::Vector3d SixPointInvariants(const Vector4dList& X, const SpaceInvariantOptions& o = {});
double SixPointInvariantEq17(const Vector4dList& X, const SpaceInvariantOptions& o = {});
Eigen::Vector3d SixPointCanonicalFrameInvariants(const Vector4dList& X,
                                                 const SpaceInvariantOptions& o = {});
// The H of §10.1 for five points in general position (no four coplanar).
Eigen::Matrix4d CanonicalFrame(const Vector4dList& five, const SpaceInvariantOptions& o = {});
Eigen::Matrix<double, 15, 1> SymmetricSixPointInvariants(const Vector4dList& X,
                                                         const SpaceInvariantOptions& o = {});
// The same 15 j's unsorted, line x_a x_b in lexicographic order (a < b): (0,1), (0,2), …, (4,5).
Eigen::Matrix<double, 15, 1> SixPointLinePencilJ(const Vector4dList& X,
                                                 const SpaceInvariantOptions& o = {});
// The same, none where the six points are not in general position (three collinear, four
// coplanar) or one is not finite or zero; std::invalid_argument only for a count other than six.
std::optional<Eigen::Matrix<double, 15, 1>> TrySixPointLinePencilJ(
    const Vector4dList& X, const SpaceInvariantOptions& o = {});

// A line in space given by two points (representation = points) or two planes (= planes).
struct SpaceLine {
  Eigen::Vector4d a, b;
};
enum class LineRepresentation { points, planes };

enum class FourLineConfiguration {
  general,
  three_coplanar,
  three_concurrent,
  one_meets_three,
  coincident
};
std::string FourLineConfigurationName(FourLineConfiguration c);

struct FourLineResult {
  Eigen::Vector3d invariant = Eigen::Vector3d::Zero();  // unit, sign fixed; zero if degenerate
  FourLineConfiguration configuration = FourLineConfiguration::general;
  bool degenerate = false;
  std::string description;                         // e.g. "lines 0, 1, 2 are coplanar"
  Eigen::Matrix4d meet = Eigen::Matrix4d::Zero();  // |λiλj| of orthonormalised lines, in [−1, 1]
};
FourLineResult FourLineInvariants(const std::vector<SpaceLine>& lines,
                                  LineRepresentation representation = LineRepresentation::points,
                                  const SpaceInvariantOptions& o = {});

struct Transversals {
  std::array<Eigen::Matrix<std::complex<double>, 4, 1>, 2> line_point_a,
      line_point_b;  // two points on each
  std::array<std::complex<double>, 2>
      cross_ratio;   // of the intersections with lines 1..4, eq. (13) order
  bool real = true;  // false: complex-conjugate pair
};
// Throws for a degenerate configuration (FourLineInvariants(...).degenerate) or infinitely many
// transversals (the four lines on one quadric ruling).
Transversals FourLineTransversals(const std::vector<SpaceLine>& lines,
                                  LineRepresentation representation = LineRepresentation::points,
                                  const SpaceInvariantOptions& o = {});

// Two points spanning a line given by two planes (and the identity for two points).
SpaceLine LineAsPoints(const SpaceLine& line, LineRepresentation representation);

// Cross ratio (eq. 13 order) of four collinear points of P³. Throws if not collinear.
double CrossRatioSpace(const Vector4dList& collinear, const SpaceInvariantOptions& o = {});

// §9.1. Image version (six image points) and space version (six 4-vectors; the two wings must be
// coplanar quadruples {1,2,3,4} and {1,2,5,6}, checked).
double ButterflyInvariant(const Vector3dList& x);
double ButterflyInvariant3D(const Vector4dList& X, const SpaceInvariantOptions& o = {});

}  // namespace stratview
