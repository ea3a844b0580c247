// Point features of images for the invariant index (issue 7): corners by the minimum-eigenvalue
// (Shi–Tomasi) detector refined to sub-pixel accuracy. OpenCV stays inside stratview::vision.
// Convention: pixel coordinates with (0, 0) the centre of the top-left pixel, x to the right.
#pragma once

#include <string>

#include "stratview/base/types.h"

namespace stratview::vision {

struct CornerOptions {
  int max_corners = 300;
  double quality = 0.01;      // relative to the strongest corner's response
  double min_distance = 8.0;  // px between corners
  int block_size = 5;
  bool subpixel = true;  // cv::cornerSubPix on a 5×5 window
  void Check() const;    // std::invalid_argument for a value out of its range
};

// Corners of an 8-bit grey or colour image file. Throws std::invalid_argument for an unreadable
// file, an empty image or bad options.
Vector2dList DetectCorners(const std::string& image_path, const CornerOptions& options = {});

// The same on a row-major 8-bit grey image in memory (width × height bytes).
Vector2dList DetectCorners(const unsigned char* grey, int width, int height,
                           const CornerOptions& options = {});

// Centres of maximally stable extremal regions (MSER, OpenCV): each region's pixel centroid,
// nested regions whose centres lie within `min_separation` counted once. An area centroid is
// covariant with affine maps and, for a region a few tens of pixels across, with a perspective
// view up to a fraction of a pixel — far more repeatable under a change of viewpoint than corners
// (benchmarks/results/defaults.md).
struct RegionOptions {
  int delta = 5;                // MSER stability step, grey levels
  int min_area = 30;            // px
  int max_area = 3000;          // px
  double min_separation = 1.5;  // px
  void Check() const;           // std::invalid_argument for a value out of its range
};

// Throws std::invalid_argument for an unreadable file, an empty image or bad options.
Vector2dList DetectRegionCentres(const std::string& image_path, const RegionOptions& options = {});
Vector2dList DetectRegionCentres(const unsigned char* grey, int width, int height,
                                 const RegionOptions& options = {});

// Whether a path names an image file this detector reads (by extension: png, jpg, jpeg, tif,
// tiff, bmp, pgm, ppm; case-insensitive).
bool IsImagePath(const std::string& path);

}  // namespace stratview::vision
