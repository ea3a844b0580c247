// A separate project using an installed stratview through find_package(stratview).
#include <iostream>

#include "stratview/base/random.h"
#include "stratview/projective/two_view.h"

int main() {
  stratview::Random rng(7);
  const auto P1 = rng.Camera();
  const auto P2 = rng.Camera();
  const Eigen::Vector4d X = rng.PointNearOrigin();
  const Eigen::Matrix3d F = stratview::FundamentalFromProjections(P1, P2);
  const double r = std::abs((P2 * X).normalized().dot(F.normalized() * (P1 * X).normalized()));
  std::cout << "epipolar residual " << r << "\n";
  return r < 1e-9 ? 0 : 1;
}
