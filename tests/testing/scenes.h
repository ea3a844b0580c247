// Synthetic scenes for tests: random cameras and points with exact projections.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "stratview/base/random.h"
#include "stratview/base/types.h"

namespace stratview::testing {

inline constexpr int kTrials = 40;  // random instances per property test

struct TwoViewScene {
  Matrix3x4d P1, P2;
  Vector4dList X;       // world points near the origin
  Vector3dList x1, x2;  // their exact images (homogeneous)
};

inline TwoViewScene MakeTwoViewScene(Random& rng, int num_points = 20) {
  TwoViewScene s;
  s.P1 = rng.Camera();
  s.P2 = rng.Camera();
  for (int i = 0; i < num_points; ++i) {
    const Eigen::Vector4d X = rng.PointNearOrigin();
    s.X.push_back(X);
    s.x1.push_back(s.P1 * X);
    s.x2.push_back(s.P2 * X);
  }
  return s;
}

}  // namespace stratview::testing
