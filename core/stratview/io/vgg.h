// Reader for the Oxford VGG multi-view datasets (plain text; see ../shared/DATA.md):
// per view NNN.P (3×4 camera), NNN.corners ("x y" per line, top-left pixel (0,0)); nview-corners
// (one row per 3D point, one column per view, 0-based corner index or '*'); p3d ("x y z");
// lines: NNN.lines, nview-lines, l3d (see VggDataset).
// File names may carry a prefix (Corridor uses "bt.000.P", "bt.nview-corners", "bt.p3d").
#pragma once

#include <string>
#include <vector>

#include "stratview/base/types.h"

namespace stratview {

struct VggDataset {
  std::vector<std::string> view_names;   // e.g. "001" or "bt.000"
  Matrix34dList cameras;                 // VGG's P per view
  std::vector<Vector2dList> corners;     // corners per view
  std::vector<std::vector<int>> tracks;  // tracks[p][v] = corner index in view v, or −1
  Vector3dList points;                   // p3d (same row order as tracks)
  // Lines (when the files exist): NNN.lines segments "x0 y0 x1 y1" per view, nview-lines
  // (line index per view or −1), l3d segments "x0 y0 z0 x1 y1 z1" (same row order as line_tracks).
  std::vector<std::vector<Eigen::Vector4d>> lines;
  std::vector<std::vector<int>> line_tracks;
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> segments3d;
};

// Loads every view found in `dir` (files matching *.P, sorted by name). Throws
// std::invalid_argument naming the file for a missing or malformed file.
VggDataset LoadVggDataset(const std::string& dir);

}  // namespace stratview
