#include "stratview/camera/distortion.h"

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

Eigen::Vector2d ProjectWithDistortion(const Eigen::Matrix3d& A, const Eigen::Vector4d& d,
                                      const Eigen::Vector3d& X) {
  const double u = X(0) / X(2), v = X(1) / X(2);
  double ud, vd;
  Distort(d.data(), u, v, &ud, &vd);
  return {A(0, 0) * ud + A(0, 1) * vd + A(0, 2), A(1, 1) * vd + A(1, 2)};
}

}  // namespace stratview
