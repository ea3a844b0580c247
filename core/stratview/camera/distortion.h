// Lens distortion of the COLMAP / OpenCV camera models, applied in normalised image coordinates
// (u, v) = (X/Z, Y/Z) before the intrinsics: with r² = u² + v²,
//   u_d = u (1 + k1 r² + k2 r⁴) + 2 p1 u v + p2 (r² + 2u²)
//   v_d = v (1 + k1 r² + k2 r⁴) + p1 (r² + 2v²) + 2 p2 u v,
// then x = α_u u_d + γ v_d + u0, y = α_v v_d + v0. Coefficients d = (k1, k2, p1, p2): SIMPLE_RADIAL
// uses k1, RADIAL k1 k2, OPENCV all four (COLMAP src/colmap/sensor/models.h, same formulas).
// One template for double and ceres::Jet.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

namespace stratview {

template <typename T>
void Distort(const T* d, const T& u, const T& v, T* ud, T* vd) {
  const T u2 = u * u, v2 = v * v, uv = u * v, r2 = u2 + v2;
  const T radial = T(1) + d[0] * r2 + d[1] * r2 * r2;
  *ud = u * radial + T(2) * d[2] * uv + d[3] * (r2 + T(2) * u2);
  *vd = v * radial + d[2] * (r2 + T(2) * v2) + T(2) * d[3] * uv;
}

// The camera models of COLMAP that the metric stage can estimate.
enum class CameraModel {
  kSimplePinhole,  // f, u0, v0 (square pixels)
  kPinhole,        // fx, fy, u0, v0
  kSimpleRadial,   // f, u0, v0, k1
  kRadial,         // f, u0, v0, k1, k2
  kOpenCV,         // fx, fy, u0, v0, k1, k2, p1, p2
};

// "SIMPLE_PINHOLE", "PINHOLE", "SIMPLE_RADIAL", "RADIAL", "OPENCV" (COLMAP's names); throws
// std::invalid_argument for others.
CameraModel CameraModelFromName(const std::string& name);
const char* CameraModelName(CameraModel model);
bool HasSquarePixels(CameraModel model);    // one focal length
int RadialCoefficients(CameraModel model);  // 0, 1 or 2
bool HasTangential(CameraModel model);
bool HasDistortion(CameraModel model);  // radial or tangential terms

// x = A · distort(X/Z, Y/Z) (pixels) for a point in camera coordinates (Z ≠ 0).
Eigen::Vector2d ProjectWithDistortion(const Eigen::Matrix3d& A, const Eigen::Vector4d& d,
                                      const Eigen::Vector3d& X_cam);

// The inverse of Distort: normalised (u, v) with distort(u, v) = ud (Newton's method from ud).
// std::nullopt when it does not converge (a point beyond the fold of a strong distortion).
std::optional<Eigen::Vector2d> UndistortNormalized(const Eigen::Vector4d& d,
                                                   const Eigen::Vector2d& ud);

}  // namespace stratview
