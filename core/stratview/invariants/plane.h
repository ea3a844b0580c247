// Plane projective invariants (seed 001 §7). Inputs are homogeneous 3-vectors (points x or lines
// l, any scale) and symmetric 3×3 conics; every function is invariant to the scale of each input
// and to x ↦ T x (l ↦ T⁻ᵀ l, C ↦ T⁻ᵀ C T⁻¹) for any non-singular T. Values are computed from
// row-equilibrated, unit-normalised vectors (a diagonal projective conditioning that cancels in
// every ratio). Degenerate input (coincident points, three collinear of five, a point on the
// conic, a singular conic, …) throws std::invalid_argument naming the degeneracy.
//
// Brackets: |i j k| = det[x_i x_j x_k] (eq. 14).
//  · cross ratio of four collinear points, eq. (13): (X3−X1)(X4−X2) / ((X3−X2)(X4−X1)), computed
//    as |3 1 o||4 2 o| / (|3 2 o||4 1 o|) with o any point off the line (the fitted line's own
//    vector): for collinear points |i j o| ∝ X_i − X_j. Four concurrent lines: the dual.
//  · j(λ) = (λ² − λ + 1)³ / (λ² (λ − 1)²): the same for the six values λ, 1/λ, 1−λ, 1/(1−λ),
//    λ/(λ−1), (λ−1)/λ that the 24 orderings of four elements give — a labelling-free cross ratio.
//    Its minimum is 27/4 (harmonic / equianharmonic sets reach 27/4 and ∞ only when degenerate).
//  · five points, eq. (14): I1 = |431||521| / (|421||531|), I2 = |421||532| / (|432||521|)
//    (pencils at x1 and x2). Five lines: the same expressions in line coordinates (dual).
//    Labelling-free form: for each base element i the j-invariant of the pencil from x_i to the
//    other four (a cross ratio of four concurrent lines), sorted ascending; relabelling permutes
//    the five values, so the sorted vector (2 degrees of freedom, 5 numbers) is invariant.
//  · conic and two points, eq. (15): (x1ᵀCx2)² / ((x1ᵀCx1)(x2ᵀCx2)).
//  · conic and two lines, eq. (16): the same with the line conic C* = adj(C) ∼ C⁻¹.
//  · two conics (§7.4): I1 = tr(C1⁻¹C2)·(|C1|/|C2|)^{1/3}, I2 = tr(C2⁻¹C1)·(|C2|/|C1|)^{1/3}
//    (real cube root; both invariant to the scale and sign of each conic). Swapping the conics
//    swaps I1 and I2; the labelling-free form is the sorted pair.
#pragma once

#include <Eigen/Core>
#include <array>

#include "stratview/base/types.h"

namespace stratview {

struct PlaneInvariantOptions {
  // Tolerance, relative to the largest bracket of the configuration, under which a bracket counts
  // as zero.
  double degenerate_tolerance = 1e-10;
  // Largest allowed σ3/σ2 of the four conditioned points (lines) of a cross ratio; above it
  // they are not collinear (concurrent). Noisy measurements are projected onto the fitted line.
  double max_noncollinearity = 0.05;
  // std::invalid_argument unless 0 ≤ degenerate_tolerance < 1 and 0 < max_noncollinearity ≤ 1.
  void Check() const;
};

double CrossRatio1D(double X1, double X2, double X3, double X4);
double CrossRatio(const Vector3dList& collinear_points, const PlaneInvariantOptions& o = {});
double CrossRatioOfLines(const Vector3dList& concurrent_lines, const PlaneInvariantOptions& o = {});
double JInvariant(double cross_ratio);  // throws for λ ∈ {0, 1} (coincident elements)

Eigen::Vector2d FivePointInvariants(const Vector3dList& points,
                                    const PlaneInvariantOptions& o = {});
Eigen::Vector2d FiveLineInvariants(const Vector3dList& lines, const PlaneInvariantOptions& o = {});

struct SymmetricFiveInvariants {
  Eigen::Matrix<double, 5, 1> j;  // sorted ascending
  std::array<int, 5> order{};     // order[k] = input index of the element with the k-th smallest j
};
SymmetricFiveInvariants SymmetricFivePointInvariants(const Vector3dList& points,
                                                     const PlaneInvariantOptions& o = {});
SymmetricFiveInvariants SymmetricFiveLineInvariants(const Vector3dList& lines,
                                                    const PlaneInvariantOptions& o = {});

double ConicPointInvariant(const Eigen::Matrix3d& C, const Eigen::Vector3d& x1,
                           const Eigen::Vector3d& x2, const PlaneInvariantOptions& o = {});
double ConicLineInvariant(const Eigen::Matrix3d& C, const Eigen::Vector3d& l1,
                          const Eigen::Vector3d& l2, const PlaneInvariantOptions& o = {});
Eigen::Vector2d TwoConicInvariants(const Eigen::Matrix3d& C1, const Eigen::Matrix3d& C2,
                                   const PlaneInvariantOptions& o = {});

// Columns of V (homogeneous vectors) conditioned as every invariant here uses them: finite points
// (points = true, every w ≠ 0) by Hartley's similarity (centroid 0, mean distance √d — smooth in
// the data, so first-order propagation is well defined), then every column to unit norm. Lines,
// planes and points at infinity are only unit-normalised; degeneracy thresholds are relative to
// the largest bracket of the configuration, so pixel-unit lines are judged by their shape.
Eigen::MatrixXd ConditionHomogeneous(const Eigen::MatrixXd& V, bool points = true);

}  // namespace stratview
