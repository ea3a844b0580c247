// Points derived from line segments and conics, so that planar models and queries made of lines
// and conics can be indexed by the point codes of index.h (seed 001 §8 groups features of any
// kind; here every feature is reduced to points that transform like points under the level):
//   · line segments (x1, y1, x2, y2): the intersection of each segment's line with the lines of
//     its `neighbours` nearest segments (by midpoint distance) — a projective construction
//     (l × m, l′ = T⁻ᵀ l) — kept when it lies within `reach` segment lengths of both midpoints
//     (near-parallel pairs meet far away, where noise dominates); each pair once;
//   · conics (3×3 symmetric, xᵀ C x = 0): the centre C⁻¹ (0, 0, 1)ᵀ — the pole of the line at
//     infinity, an affine construction, so conics serve affine and similarity indexes only.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "stratview/base/types.h"
#include "stratview/invariants/primitives.h"

namespace stratview {

using Segment = Eigen::Vector4d;  // (x1, y1, x2, y2)

struct DerivedPointOptions {
  int neighbours = 3;
  double reach = 1.5;
  // FeaturePoints: a derived point within this distance of one already kept (the given points
  // first, then segment intersections, then conic centres) is dropped — e.g. a polygon vertex
  // found both as a corner and as the crossing of its two edges. 0: keep all.
  double merge_px = 0;
  void Check() const;  // std::invalid_argument: neighbours < 1, reach ≤ 0, merge_px < 0
};

// Throws for non-finite or zero-length segments.
Vector2dList SegmentIntersectionPoints(const std::vector<Segment>& segments,
                                       const DerivedPointOptions& options = {});

// Throws for a conic without a finite centre (a parabola, parallel lines, a double line), or if
// `level` is projective (the centre is not a projective construction).
Vector2dList ConicCentres(const std::vector<Eigen::Matrix3d>& conics, Stratum level);

// Appends to `kept` each point of `more` farther than `radius` from every point kept so far
// (radius 0: all of them).
void AppendDistinct(Vector2dList& kept, const Vector2dList& more, double radius);

// 3D line segments (x0, y0, z0, x1, y1, z1), e.g. VGG l3d, for space models: the junctions of
// each segment's line with those of its `neighbours` nearest segments (by midpoint distance)
// that meet it — the common perpendicular shorter than `meet` × the shorter segment's length and
// an angle of at least `min_angle_deg` between them — within `reach` segment lengths of both
// midpoints; a junction is the midpoint of the common perpendicular (the intersection for lines
// that do meet: a projective construction). Throws for non-finite or zero-length segments.
using Segment3 = Eigen::Matrix<double, 6, 1>;
struct JunctionOptions {  // defaults chosen on the VGG l3d sets, whose lines rarely meet exactly
  int neighbours = 6;
  double reach = 1.5;
  double meet = 0.1;
  double min_angle_deg = 15.0;
  double merge = 0;  // SpaceFeaturePoints: drop a junction within this distance of a point kept
  // std::invalid_argument: neighbours < 1, reach or meet ≤ 0, min_angle_deg outside [0, 90),
  // merge < 0.
  void Check() const;
};
Vector3dList SpaceLineJunctions(const std::vector<Segment3>& segments,
                                const JunctionOptions& options = {});
// points ∪ junctions (merged as `options.merge` says).
Vector3dList SpaceFeaturePoints(const Vector3dList& points, const std::vector<Segment3>& segments,
                                const JunctionOptions& options = {});

// points ∪ segment intersections ∪ conic centres (the index's input for mixed features).
Vector2dList FeaturePoints(const Vector2dList& points, const std::vector<Segment>& segments,
                           const std::vector<Eigen::Matrix3d>& conics, Stratum level,
                           const DerivedPointOptions& options = {});

}  // namespace stratview
