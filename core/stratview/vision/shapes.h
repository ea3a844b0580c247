// Line segments and ellipses of images for the invariant index (issue 7: models and queries from
// images — points, line segments, conics). OpenCV stays inside stratview::vision.
//   · DetectSegments: the line segment detector of OpenCV (LSD, von Gioi et al.; standard
//     refinement), segments shorter than `min_length` dropped.
//   · DetectEllipses: edges (Canny) → contours → a direct least-squares ellipse fit
//     (cv::fitEllipseDirect) per contour, kept when the contour is an ellipse: RMS geometric
//     residual ≤ `max_residual` px (Sampson's first-order distance |xᵀCx| / 2‖(Cx)₁,₂‖), the points
//     all round it (≥ `min_coverage` of 36 angular sectors about its centre, in its own frame),
//     axes within [min_axis, image size]; the two contours of one edge ring are merged.
// Conventions as keypoints.h: pixel coordinates, (0, 0) the centre of the top-left pixel; a conic
// is a symmetric 3×3 C with xᵀ C x = 0 for the ellipse's points x = (u, v, 1), scaled to ‖C‖_F = 1
// with xᵀ C x < 0 inside.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "stratview/base/types.h"

namespace stratview::vision {

struct SegmentOptions {
  double min_length = 15.0;  // px
  void Check() const;        // std::invalid_argument for a value out of its range
};

struct EllipseOptions {
  int min_points = 24;         // contour points
  double max_residual = 0.75;  // px, RMS
  double min_coverage = 0.85;  // share of 36 angular sectors holding contour points
  double min_axis = 4.0;       // px (semi-axis)
  double canny_low = 50, canny_high = 150;
  void Check() const;  // std::invalid_argument for a value out of its range
};

// (x1, y1, x2, y2) per segment. Throws std::invalid_argument for an unreadable file, an image
// smaller than 8 × 8 or bad options.
std::vector<Eigen::Vector4d> DetectSegments(const std::string& image_path,
                                            const SegmentOptions& options = {});
std::vector<Eigen::Vector4d> DetectSegments(const unsigned char* grey, int width, int height,
                                            const SegmentOptions& options = {});

std::vector<Eigen::Matrix3d> DetectEllipses(const std::string& image_path,
                                            const EllipseOptions& options = {});
std::vector<Eigen::Matrix3d> DetectEllipses(const unsigned char* grey, int width, int height,
                                            const EllipseOptions& options = {});

// The conic of an ellipse with centre c, semi-axes a, b and the a-axis at angle θ (radians) from x.
Eigen::Matrix3d EllipseConic(const Eigen::Vector2d& centre, double a, double b, double theta);

}  // namespace stratview::vision
