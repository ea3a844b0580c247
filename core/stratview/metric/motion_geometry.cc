#include "stratview/metric/motion_geometry.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <vector>

#include "stratview/base/decompositions.h"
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
  // The largest angle between two rotation axes, over at most kMaxAxes of them evenly spread over
  // the pairs (all of them up to 90 views): every pair of the n(n − 1)/2 axes took O(n⁴) — hours
  // at 1000 views.
  constexpr size_t kMaxAxes = 4000;
  std::vector<Eigen::Vector3d> spread;
  if (axes.size() <= kMaxAxes) {
    spread = axes;
  } else {
    for (size_t k = 0; k < kMaxAxes; ++k) spread.push_back(axes[k * axes.size() / kMaxAxes]);
  }
  double min_dot = 1.0;
  for (size_t a = 0; a < spread.size(); ++a)
    for (size_t b = a + 1; b < spread.size(); ++b)
      min_dot = std::min(min_dot, std::abs(spread[a].dot(spread[b])));
  if (spread.size() >= 2) g.axis_spread_deg = Deg(std::acos(std::min(1.0, min_dot)));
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

ProjectiveOrbit TestProjectiveOrbit(const Eigen::MatrixXd& Cm) {
  ProjectiveOrbit out;
  const int n = static_cast<int>(Cm.cols());
  Eigen::JacobiSVD<Eigen::MatrixXd> full(Cm, Eigen::ComputeFullU);
  const Eigen::VectorXd sv4 = full.singularValues();
  const double planarity = sv4(3) / sv4(0);
  out.values.push_back({"centres σ4/σ1 (coplanarity)", planarity});
  const double collinearity = sv4(2) / sv4(0);
  if (!(planarity < 1e-3 && collinearity > 1e-2)) return out;  // coplanar, not collinear
  const Eigen::Matrix<double, 4, 3> U3 = full.matrixU().leftCols<3>();
  // Plane coordinates, whitened (a projective change of frame that conditions the fit).
  std::vector<Eigen::Vector3d> pc(n);
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i)
    pc[i] = (U3.transpose() * Cm.col(i)).normalized(), M += pc[i] * pc[i].transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> wes(M / n);
  const Eigen::Matrix3d W =
      wes.eigenvectors() *
      wes.eigenvalues().cwiseMax(1e-300).cwiseSqrt().cwiseInverse().asDiagonal() *
      wes.eigenvectors().transpose();
  Eigen::MatrixXd Q(n, 6);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d c = (W * pc[i]).normalized();
    Q.row(i) << c(0) * c(0), c(0) * c(1), c(1) * c(1), c(0) * c(2), c(1) * c(2), c(2) * c(2);
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> cs(Q, Eigen::ComputeFullV);
  const double conic = cs.singularValues()(5) / cs.singularValues()(0);
  const Eigen::VectorXd q = cs.matrixV().col(5);
  Eigen::Matrix3d C;
  C << q(0), q(1) / 2, q(3) / 2, q(1) / 2, q(2), q(4) / 2, q(3) / 2, q(4) / 2, q(5);
  const Eigen::Vector3d ce = Eigen::JacobiSVD<Eigen::Matrix3d>(C).singularValues();
  const bool proper = ce(2) > 1e-3 * ce(0);  // not a line pair
  out.values.push_back({"centres on a conic (σ6/σ1)", conic});
  out.values.push_back({"conic properness (σ3/σ1)", ce(2) / ce(0)});
  out.orbital = conic < 1e-3 && proper;
  return out;
}

double ImageRotationAxisSpread(const std::vector<Eigen::Matrix3d>& Hinf, double scale,
                               double significant_deg) {
  std::vector<Eigen::Vector3d> axes;
  for (const auto& Hm : Hinf) {
    const double d = Hm.determinant();
    if (!(std::abs(d) > 0.0)) continue;
    Eigen::EigenSolver<Eigen::Matrix3d> es(Hm / std::cbrt(d));
    int best = -1;
    double gap = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) {
      const std::complex<double> l = es.eigenvalues()(k);
      const double g = std::abs(l.imag()) + std::abs(l.real() - 1.0);
      if (std::abs(l.imag()) < 1e-9 * std::abs(l) && g < gap) gap = g, best = k;
    }
    if (best < 0) continue;
    Eigen::Vector3d v = es.eigenvectors().col(best).real();
    v.head<2>() /= scale;
    // A rotation by a tiny angle has no well-defined axis: skip it.
    const Eigen::Vector3cd ev = es.eigenvalues();
    double max_imag = 0.0;
    for (int k = 0; k < 3; ++k) max_imag = std::max(max_imag, std::abs(ev(k).imag()));
    if (max_imag < std::sin(significant_deg * kPi / 180.0)) continue;
    axes.push_back(v.normalized());
  }
  if (axes.empty()) return -1.0;
  double spread = 0.0;
  for (size_t a = 0; a < axes.size(); ++a)
    for (size_t b = a + 1; b < axes.size(); ++b)
      spread =
          std::max(spread, std::acos(std::min(1.0, std::abs(axes[a].dot(axes[b])))) * 180.0 / kPi);
  return spread;
}

}  // namespace stratview::ladder_internal
