#include "stratview/base/ransac.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "stratview/base/random.h"

namespace stratview {
namespace {

// A 2-D line n·x = c fitted to any k ≥ 2 points by total least squares (the minimal case is the
// line through both); the error of a point is its distance to the line.
struct LineFit {
  const std::vector<Eigen::Vector2d>& x;
  Eigen::Vector2d n = Eigen::Vector2d::UnitX();
  double c = 0.0;
  int operator()(const std::vector<int>& subset) {
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (int i : subset) mean += x[static_cast<size_t>(i)];
    mean /= static_cast<double>(subset.size());
    Eigen::Matrix2d S = Eigen::Matrix2d::Zero();
    for (int i : subset) {
      const Eigen::Vector2d d = x[static_cast<size_t>(i)] - mean;
      S += d * d.transpose();
    }
    if (!(S.trace() > 1e-12)) return 0;  // coincident points: degenerate
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(S);
    n = es.eigenvectors().col(0);
    c = n.dot(mean);
    return 1;
  }
  double Error(int i) const { return std::abs(n.dot(x[static_cast<size_t>(i)]) - c); }
};

// LO-RANSAC: refitting each new best line on its inliers finds at least the inliers plain
// RANSAC finds, from the same samples, and so needs no more iterations; with the noise spread
// over the threshold it finds nearly all the points within it of the true line.
TEST(Ransac, LocalOptimisationFindsMoreInliersInFewerIterations) {
  Random rng(17);
  for (int trial = 0; trial < 10; ++trial) {
    std::vector<Eigen::Vector2d> x;
    const Eigen::Vector2d n0 = Eigen::Vector2d(rng.Normal(), rng.Normal()).normalized();
    const Eigen::Vector2d t0(-n0.y(), n0.x());
    const double c0 = rng.Uniform(-5.0, 5.0);
    for (int i = 0; i < 150; ++i)
      x.push_back(c0 * n0 + rng.Uniform(-50, 50) * t0 + rng.Normal(0, 0.4) * n0);
    for (int i = 0; i < 150; ++i) x.emplace_back(rng.Uniform(-50, 50), rng.Uniform(-50, 50));
    int truth = 0;
    for (const auto& p : x) truth += std::abs(n0.dot(p) - c0) <= 1.0 ? 1 : 0;
    auto run = [&](int steps) {
      RansacSettings s;
      s.min_iterations = 1;
      s.local_optimization_steps = steps;
      LineFit f{x};
      return Ransac(
          static_cast<int>(x.size()), 2, 1.0, s, [&](const std::vector<int>& k) { return f(k); },
          [&](int, int i) { return f.Error(i); }, [](int) {});
    };
    const RansacOutcome plain = run(0), lo = run(3);
    EXPECT_GE(lo.num_inliers, plain.num_inliers) << "trial " << trial;
    EXPECT_LE(lo.iterations, plain.iterations) << "trial " << trial;
    EXPECT_GE(lo.num_inliers, truth - 3) << "trial " << trial;  // all but a few of the truth's
  }
}

TEST(Ransac, LocalOptimisationSurvivesADegenerateRefit) {
  // Every inlier at one point: the refit on them is degenerate (no model) and the minimal
  // sample's model stands.
  std::vector<Eigen::Vector2d> x(20, Eigen::Vector2d(1, 1));
  x.emplace_back(5, 1);
  RansacSettings s;
  s.local_optimization_steps = 3;
  LineFit f{x};
  const RansacOutcome r = Ransac(
      static_cast<int>(x.size()), 2, 0.1, s, [&](const std::vector<int>& k) { return f(k); },
      [&](int, int i) { return f.Error(i); }, [](int) {});
  EXPECT_EQ(r.num_inliers, 21);  // the line through both distinct points
}

}  // namespace
}  // namespace stratview
