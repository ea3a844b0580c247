// COLMAP databases (SQLite), strictly read-only: opened with SQLITE_OPEN_READONLY and the
// immutable URI flag (no locks taken, no journal written; the file's bytes never change). Both
// the COLMAP 3.8 schema (images with prior pose columns) and the 4.x schema (rigs, frames,
// pose_priors tables) are read; the schema is detected from sqlite_master / PRAGMA table_info.
// Pairs: pair_id = 2147483647·id1 + id2 with id1 < id2 (COLMAP's convention); matches and
// inlier matches are stored for (id1, id2) in that order. F, E, H are row-major 3×3 float64
// blobs (x2ᵀ F x1 = 0 for image_id1 → image_id2).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "stratview/colmap/model.h"

namespace stratview::colmap {

inline constexpr std::uint64_t kMaxImageId = 2147483647;
std::uint64_t PairId(std::uint32_t image_id1, std::uint32_t image_id2);  // orders the ids
std::pair<std::uint32_t, std::uint32_t> ImageIdsFromPairId(std::uint64_t pair_id);

struct DatabaseImage {
  std::uint32_t image_id = 0;
  std::string name;
  std::uint32_t camera_id = 0;
};

struct TwoViewGeometry {
  int config = 0;  // COLMAP's TwoViewGeometry::ConfigurationType (2 CALIBRATED, 3 UNCALIBRATED, …)
  bool has_F = false, has_E = false, has_H = false;
  Eigen::Matrix3d F = Eigen::Matrix3d::Zero(), E = Eigen::Matrix3d::Zero(),
                  H = Eigen::Matrix3d::Zero();
  std::vector<std::pair<std::uint32_t, std::uint32_t>>
      inlier_matches;  // keypoint indices (id1, id2)
};

struct Database {
  std::string schema;  // "3.8" or "4.x"
  std::vector<Camera> cameras;
  std::vector<DatabaseImage> images;
  std::map<std::uint32_t, std::vector<Eigen::Vector2d>> keypoints;  // x, y (first two columns)
  std::map<std::pair<std::uint32_t, std::uint32_t>,
           std::vector<std::pair<std::uint32_t, std::uint32_t>>>
      matches;
  std::map<std::pair<std::uint32_t, std::uint32_t>, TwoViewGeometry> two_view_geometries;
};

// Throws std::invalid_argument for a missing file, a file that is not a COLMAP database, or
// malformed blobs (every blob length is checked against rows × cols).
Database ReadDatabase(const std::string& path);

}  // namespace stratview::colmap
