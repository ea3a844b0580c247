// Internal (not installed): the geometry of a set of metric cameras that names critical and
// near-critical motions for the self-calibration ladder (seed 000 §8.2): relative rotation angles,
// the spread of their axes, coplanar centres, centres on a conic (orbits), forward motion.
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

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

// Orbital (turntable) motion seen projectively (n ≥ 6 centres, the 4 × n matrix of their unit
// homogeneous vectors): coplanar (σ4/σ1 < 1e-3, not collinear) and on a proper conic (σ6/σ1 <
// 1e-3 in whitened plane coordinates). The modulus constraint is then degenerate. `values`: the
// ratios tested, for the stage report.
struct ProjectiveOrbit {
  bool orbital = false;
  std::vector<std::pair<std::string, double>> values;
};
ProjectiveOrbit TestProjectiveOrbit(const Eigen::MatrixXd& centres);

// The largest angle (degrees) between the images of the rotation axes — the real eigenvectors of
// the infinity homographies, image coordinates divided by `scale` so that angles are roughly
// metric — skipping rotations below significant_deg; −1 when no axis is defined.
double ImageRotationAxisSpread(const std::vector<Eigen::Matrix3d>& Hinf, double scale,
                               double significant_deg);

}  // namespace stratview::ladder_internal
