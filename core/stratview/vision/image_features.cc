#include "stratview/vision/image_features.h"

#include "stratview/base/check.h"
#include "stratview/vision/grey_image.h"

namespace stratview::vision {

void ImageFeatureOptions::Check() const {
  STRATVIEW_CHECK(corners || segments || ellipses || regions,
                  "select at least one image feature (corners, segments, ellipses, regions)");
  if (corners) corner.Check();
  if (regions) region.Check();
  if (segments) segment.Check();
  if (ellipses) ellipse.Check();
  derived.Check();
}

namespace {

Vector2dList Points(const cv::Mat& grey, Stratum level, const ImageFeatureOptions& o) {
  o.Check();
  STRATVIEW_CHECK(
      level == Stratum::projective || level == Stratum::affine || level == Stratum::similarity,
      "image features serve projective, affine or similarity indexes, got " << StratumName(level));
  const auto* px = grey.ptr<unsigned char>(0);
  Vector2dList corners;
  std::vector<Segment> segments;
  std::vector<Eigen::Matrix3d> ellipses;
  if (o.corners) corners = DetectCorners(px, grey.cols, grey.rows, o.corner);
  if (o.segments) segments = DetectSegments(px, grey.cols, grey.rows, o.segment);
  if (o.ellipses && level != Stratum::projective)
    ellipses = DetectEllipses(px, grey.cols, grey.rows, o.ellipse);
  // Fewer than two segments have no crossing.
  if (segments.size() < 2) segments.clear();
  // Ellipse centres and edge crossings first: at a vertex the crossing of the two fitted edge
  // lines is more accurate than the corner (measured: acute corners 2 px off, crossings < 0.5 px).
  Vector2dList out;
  if (!ellipses.empty()) out = ConicCentres(ellipses, level);
  if (o.regions)
    AppendDistinct(out, DetectRegionCentres(px, grey.cols, grey.rows, o.region),
                   o.derived.merge_px);
  if (!segments.empty())
    AppendDistinct(out, SegmentIntersectionPoints(segments, o.derived), o.derived.merge_px);
  AppendDistinct(out, corners, o.derived.merge_px);
  return out;
}

}  // namespace

Vector2dList ImageFeaturePoints(const std::string& image_path, Stratum level,
                                const ImageFeatureOptions& options) {
  cv::Mat grey = detail::ReadGrey(image_path);
  if (!grey.isContinuous()) grey = grey.clone();
  return Points(grey, level, options);
}

Vector2dList ImageFeaturePoints(const unsigned char* grey, int width, int height, Stratum level,
                                const ImageFeatureOptions& options) {
  return Points(detail::WrapGrey(grey, width, height), level, options);
}

}  // namespace stratview::vision
