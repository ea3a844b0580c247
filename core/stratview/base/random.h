// Seeded random geometry for tests, demos and benchmarks (std::mt19937_64, reproducible).
// Random cameras follow P̃ = λ A [R | T] (seed 000 eq. 6) with a plausible A and a camera
// looking at the origin from a distance of a few units, so scenes near the origin are visible.
#pragma once

#include <Eigen/Core>
#include <random>

#include "stratview/base/types.h"

namespace stratview {

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}

  double Uniform(double lo, double hi);
  double Normal(double mean = 0.0, double stddev = 1.0);
  Eigen::MatrixXd NormalMatrix(int rows, int cols);

  // Uniformly distributed rotation (from a random unit quaternion).
  Eigen::Matrix3d Rotation();
  // Upper-triangular intrinsics: focal in [500, 1500], aspect in [0.8, 1.25], small skew,
  // principal point within ±100 of (320, 240); A(2,2) = 1.
  Eigen::Matrix3d Intrinsics();
  // A finite camera λ A [R | T] whose centre lies at distance 4–8 from the origin, looking roughly
  // at the origin; λ is a random non-zero scale (of random sign) so scale handling is exercised.
  Matrix3x4d Camera();
  // Camera with given intrinsics (same pose distribution as Camera()).
  Matrix3x4d CameraWithIntrinsics(const Eigen::Matrix3d& A);
  // A random, well-conditioned 4×4 projective transformation of space.
  Eigen::Matrix4d SpaceHomography();
  // A random, well-conditioned affine transformation of space ([M V; 0 1]).
  Eigen::Matrix4d SpaceAffinity();
  // A random point in the cube [-1, 1]³ (homogeneous, last coordinate 1).
  Eigen::Vector4d PointNearOrigin();

  std::mt19937_64& engine() { return engine_; }

 private:
  std::mt19937_64 engine_;
};

}  // namespace stratview
