// Internal (not installed): the geometry of a set of metric cameras that names critical and
// near-critical motions for the self-calibration ladder (seed 000 §8.2): relative rotation angles,
// the spread of their axes, coplanar centres, centres on a conic (orbits), forward motion.
#pragma once

#include <Eigen/Core>

#include "stratview/base/types.h"

namespace stratview::ladder_internal {

// Geometry of the metric cameras used to name critical and near-critical motions.
struct MotionGeometry {
  double max_rotation_deg = 0.0;  // largest relative rotation angle between two views
  double axis_spread_deg = 0.0;   // largest angle between the axes of significant rotations
  bool coplanar_centres = false;
  bool axis_normal_to_plane = false;
  bool centres_on_conic = false;  // only tested for ≥ 6 views
  double forward_deg = 90.0;      // median angle between baselines and the optical axis
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
};

// significant_deg: rotations below this angle do not count for the axis spread.
MotionGeometry AnalyseMotion(const Matrix34dList& metric, double significant_deg);

}  // namespace stratview::ladder_internal
