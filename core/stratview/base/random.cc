#include "stratview/base/random.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "stratview/base/homogeneous.h"

namespace stratview {

double Random::Uniform(double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(engine_);
}

double Random::Normal(double mean, double stddev) {
  return std::normal_distribution<double>(mean, stddev)(engine_);
}

Eigen::MatrixXd Random::NormalMatrix(int rows, int cols) {
  Eigen::MatrixXd m(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) m(i, j) = Normal();
  return m;
}

Eigen::Matrix3d Random::Rotation() {
  Eigen::Quaterniond q(Normal(), Normal(), Normal(), Normal());
  q.normalize();
  return q.toRotationMatrix();
}

Eigen::Matrix3d Random::Intrinsics() {
  const double f = Uniform(500.0, 1500.0);
  const double aspect = Uniform(0.8, 1.25);
  Eigen::Matrix3d A;
  A << f, Uniform(-5.0, 5.0), 320.0 + Uniform(-100.0, 100.0),  //
      0.0, f * aspect, 240.0 + Uniform(-100.0, 100.0),         //
      0.0, 0.0, 1.0;
  return A;
}

Matrix3x4d Random::CameraWithIntrinsics(const Eigen::Matrix3d& A) {
  // Centre at distance d in a random direction; optical axis towards the origin, perturbed.
  Eigen::Vector3d dir(Normal(), Normal(), Normal());
  dir.normalize();
  const Eigen::Vector3d centre = Uniform(4.0, 8.0) * dir;
  const Eigen::Vector3d z =
      (-centre + 0.3 * Eigen::Vector3d(Normal(), Normal(), Normal())).normalized();
  Eigen::Vector3d up(Normal(), Normal(), Normal());
  const Eigen::Vector3d x = up.cross(z).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d R;
  R.row(0) = x.transpose();
  R.row(1) = y.transpose();
  R.row(2) = z.transpose();
  const Eigen::Vector3d T = -R * centre;
  double lambda = Uniform(0.2, 3.0);
  if (Uniform(0.0, 1.0) < 0.5) lambda = -lambda;
  Matrix3x4d P;
  P.leftCols<3>() = A * R;
  P.col(3) = A * T;
  return lambda * P;
}

Matrix3x4d Random::Camera() { return CameraWithIntrinsics(Intrinsics()); }

Eigen::Matrix4d Random::SpaceHomography() {
  for (;;) {
    Eigen::Matrix4d H = Eigen::Matrix4d::Identity() + 0.5 * NormalMatrix(4, 4);
    if (InverseConditionNumber(H) > 0.05) return H;
  }
}

Eigen::Matrix4d Random::SpaceAffinity() {
  for (;;) {
    Eigen::Matrix4d H = SpaceHomography();
    H.row(3) << 0.0, 0.0, 0.0, Uniform(0.5, 2.0);
    if (InverseConditionNumber(H) > 0.05) return H;
  }
}

Eigen::Vector4d Random::PointNearOrigin() {
  return Eigen::Vector4d(Uniform(-1.0, 1.0), Uniform(-1.0, 1.0), Uniform(-1.0, 1.0), 1.0);
}

}  // namespace stratview
