// The points of an image for the planar invariant index (issue 7): its corners (keypoints.h),
// the crossings of its line segments' lines (LSD, shapes.h → recognition/features.h) and the
// centres of its ellipses (affine and similarity levels only: a centre is not a projective
// construction), merged so that one vertex found twice (a corner and the crossing of its edges)
// counts once — the ellipse centre or crossing is kept, the corner dropped. Optionally the centres
// of stable regions (MSER), kept after ellipse centres and before crossings.
#pragma once

#include <string>

#include "stratview/invariants/primitives.h"
#include "stratview/recognition/features.h"
#include "stratview/vision/keypoints.h"
#include "stratview/vision/shapes.h"

namespace stratview::vision {

struct ImageFeatureOptions {
  bool corners = true, segments = true, ellipses = true;
  bool regions = false;  // MSER centres (keypoints.h)
  CornerOptions corner;
  RegionOptions region;
  SegmentOptions segment;
  EllipseOptions ellipse;
  // Intersections of the 3 nearest segments; derived points merged within 3 px.
  DerivedPointOptions derived{3, 1.5, 3.0};
  // std::invalid_argument when no feature is selected or a selected detector's options, or the
  // derived points', are out of range.
  void Check() const;
};

// Throws as the detectors do, or when no feature kind is selected.
Vector2dList ImageFeaturePoints(const std::string& image_path, Stratum level,
                                const ImageFeatureOptions& options = {});
Vector2dList ImageFeaturePoints(const unsigned char* grey, int width, int height, Stratum level,
                                const ImageFeatureOptions& options = {});

}  // namespace stratview::vision
