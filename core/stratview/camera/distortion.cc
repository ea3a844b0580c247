#include "stratview/camera/distortion.h"

#include <ceres/jet.h>

#include <Eigen/LU>
#include <cmath>

#include "stratview/base/check.h"

namespace stratview {

CameraModel CameraModelFromName(const std::string& name) {
  if (name == "SIMPLE_PINHOLE") return CameraModel::kSimplePinhole;
  if (name == "PINHOLE") return CameraModel::kPinhole;
  if (name == "SIMPLE_RADIAL") return CameraModel::kSimpleRadial;
  if (name == "RADIAL") return CameraModel::kRadial;
  if (name == "OPENCV") return CameraModel::kOpenCV;
  STRATVIEW_CHECK(false,
                  "camera_model must be SIMPLE_PINHOLE, PINHOLE, SIMPLE_RADIAL, RADIAL or "
                  "OPENCV, got '"
                      << name << "'");
  return CameraModel::kPinhole;
}

const char* CameraModelName(CameraModel model) {
  switch (model) {
    case CameraModel::kSimplePinhole:
      return "SIMPLE_PINHOLE";
    case CameraModel::kPinhole:
      return "PINHOLE";
    case CameraModel::kSimpleRadial:
      return "SIMPLE_RADIAL";
    case CameraModel::kRadial:
      return "RADIAL";
    case CameraModel::kOpenCV:
      return "OPENCV";
  }
  return "PINHOLE";
}

bool HasSquarePixels(CameraModel model) {
  return model == CameraModel::kSimplePinhole || model == CameraModel::kSimpleRadial ||
         model == CameraModel::kRadial;
}

int RadialCoefficients(CameraModel model) {
  switch (model) {
    case CameraModel::kSimpleRadial:
      return 1;
    case CameraModel::kRadial:
    case CameraModel::kOpenCV:
      return 2;
    default:
      return 0;
  }
}

bool HasTangential(CameraModel model) { return model == CameraModel::kOpenCV; }

bool HasDistortion(CameraModel model) {
  return RadialCoefficients(model) > 0 || HasTangential(model);
}

Eigen::Vector2d ProjectWithDistortion(const Eigen::Matrix3d& A, const Eigen::Vector4d& d,
                                      const Eigen::Vector3d& X) {
  const double u = X(0) / X(2), v = X(1) / X(2);
  double ud, vd;
  Distort(d.data(), u, v, &ud, &vd);
  return {A(0, 0) * ud + A(0, 1) * vd + A(0, 2), A(1, 1) * vd + A(1, 2)};
}

std::optional<Eigen::Vector2d> UndistortNormalized(const Eigen::Vector4d& d,
                                                   const Eigen::Vector2d& ud) {
  if (d.isZero()) return ud;
  using J = ceres::Jet<double, 2>;
  const J dj[4] = {J(d(0)), J(d(1)), J(d(2)), J(d(3))};
  Eigen::Vector2d x = ud;
  for (int it = 0; it < 20; ++it) {
    J u(x(0), 0), v(x(1), 1), du, dv;
    Distort(dj, u, v, &du, &dv);
    Eigen::Matrix2d Jm;
    Jm << du.v(0), du.v(1), dv.v(0), dv.v(1);
    const Eigen::Vector2d r(du.a - ud(0), dv.a - ud(1));
    if (!r.allFinite() || std::abs(Jm.determinant()) < 1e-12) return std::nullopt;
    const Eigen::Vector2d step = Jm.partialPivLu().solve(r);
    x -= step;
    if (step.norm() <= 1e-14 * (1.0 + x.norm())) break;
  }
  double u, v;
  Distort(d.data(), x(0), x(1), &u, &v);
  if (!((Eigen::Vector2d(u, v) - ud).norm() <= 1e-9 * (1.0 + ud.norm()))) return std::nullopt;
  return x;
}

}  // namespace stratview
