#include "stratview/metric/motion_geometry.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <vector>

#include "stratview/camera/camera.h"

namespace stratview::ladder_internal {

namespace {
constexpr double kPi = 3.14159265358979323846;
double Deg(double rad) { return rad * 180.0 / kPi; }
}  // namespace

MotionGeometry AnalyseMotion(const Matrix34dList& metric, double significant_deg) {
  MotionGeometry g;
  const int n = static_cast<int>(metric.size());
  std::vector<Eigen::Matrix3d> R;
  std::vector<Eigen::Vector3d> C;
  for (const auto& P : metric) {
    const CameraDecomposition d = DecomposeCamera(P);
    R.push_back(d.R);
    C.push_back(d.center);
  }
  std::vector<Eigen::Vector3d> axes;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const Eigen::AngleAxisd aa(R[j] * R[i].transpose());
      // The axis in world coordinates: R_i ᵀ times the axis in camera i.
      const double deg = Deg(std::abs(aa.angle()));
      g.max_rotation_deg = std::max(g.max_rotation_deg, deg);
      if (deg > significant_deg) axes.push_back(R[i].transpose() * aa.axis());
    }
  std::vector<double> fwd;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const Eigen::Vector3d b = C[j] - C[i];
      if (b.norm() == 0.0) continue;
      const double c = std::abs(b.normalized().dot(R[i].row(2).transpose()));
      fwd.push_back(Deg(std::acos(std::min(1.0, c))));
    }
  if (!fwd.empty()) {
    std::nth_element(fwd.begin(), fwd.begin() + fwd.size() / 2, fwd.end());
    g.forward_deg = fwd[fwd.size() / 2];
  }
  for (size_t a = 0; a < axes.size(); ++a)
    for (size_t b = a + 1; b < axes.size(); ++b)
      g.axis_spread_deg = std::max(g.axis_spread_deg,
                                   Deg(std::acos(std::min(1.0, std::abs(axes[a].dot(axes[b]))))));
  if (!axes.empty()) g.axis = axes.front();
  if (n >= 4) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& c : C) mean += c;
    mean /= n;
    Eigen::MatrixXd D(n, 3);
    for (int i = 0; i < n; ++i) D.row(i) = (C[i] - mean).transpose();
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(D, Eigen::ComputeFullV);
    const Eigen::Vector3d s = svd.singularValues();
    g.coplanar_centres = s(0) > 0.0 && s(2) <= 1e-3 * s(0);
    if (g.coplanar_centres) {
      const Eigen::Vector3d normal = svd.matrixV().col(2);
      g.axis_normal_to_plane =
          !axes.empty() && std::abs(normal.dot(g.axis)) > std::cos(significant_deg * kPi / 180.0);
      if (n >= 6) {
        Eigen::MatrixXd Q(n, 6);
        const double scale = s(0) / std::sqrt(static_cast<double>(n));
        for (int i = 0; i < n; ++i) {
          const double x = D.row(i).dot(svd.matrixV().col(0)) / scale;
          const double y = D.row(i).dot(svd.matrixV().col(1)) / scale;
          Q.row(i) << x * x, x * y, y * y, x, y, 1.0;
        }
        Eigen::JacobiSVD<Eigen::MatrixXd> cs(Q);
        const Eigen::VectorXd q = cs.singularValues();
        g.centres_on_conic = q(5) <= 1e-3 * q(0);
      }
    }
  }
  return g;
}

}  // namespace stratview::ladder_internal
