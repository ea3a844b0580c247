// COLMAP camera models (distortion, undistortion, pinhole cores) and the model's consistency
// checks; the binary and text formats are in model_binary.cc and model_text.cc.
#include "stratview/colmap/model.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <unordered_map>

#include "stratview/base/byte_io.h"
#include "stratview/base/check.h"

namespace stratview::colmap {

namespace fs = std::filesystem;

// ---------------------------------------------------------------- camera models

namespace {

struct ModelInfo {
  int id;
  const char* name;
  int num_params;
};
constexpr ModelInfo kModels[] = {
    {0, "SIMPLE_PINHOLE", 3},
    {1, "PINHOLE", 4},
    {2, "SIMPLE_RADIAL", 4},
    {3, "RADIAL", 5},
    {4, "OPENCV", 8},
    {5, "OPENCV_FISHEYE", 8},
    {6, "FULL_OPENCV", 12},
    {7, "FOV", 5},
    {8, "SIMPLE_RADIAL_FISHEYE", 4},
    {9, "RADIAL_FISHEYE", 5},
    {10, "THIN_PRISM_FISHEYE", 12},
    {11, "RAD_TAN_THIN_PRISM_FISHEYE", 16},
    {12, "SIMPLE_DIVISION", 4},
    {13, "DIVISION", 5},
    {14, "SIMPLE_FISHEYE", 3},
    {15, "FISHEYE", 4},
    {16, "EUCM", 6},
    {17, "EQUIRECTANGULAR", 2},
};

const ModelInfo* Find(int id) {
  for (const auto& m : kModels)
    if (m.id == id) return &m;
  return nullptr;
}

bool SingleFocal(int id) {
  return id == 0 || id == 2 || id == 3 || id == 8 || id == 9 || id == 12 || id == 14;
}

// Normalised ideal (u, v) → normalised distorted, for the models with a pinhole core.
Eigen::Vector2d DistortNormalised(int id, const std::vector<double>& p, const Eigen::Vector2d& uv) {
  const double u = uv.x(), v = uv.y();
  const double r2 = u * u + v * v;
  auto fisheye_theta = [&](double* ut, double* vt, double* theta) {
    const double r = std::sqrt(r2);
    if (r > std::numeric_limits<double>::epsilon()) {
      *theta = std::atan(r);
      *ut = u * *theta / r;
      *vt = v * *theta / r;
    } else {
      *theta = r;
      *ut = u;
      *vt = v;
    }
  };
  switch (id) {
    case 0:
    case 1:
      return uv;
    case 2: {
      const double radial = p[3] * r2;
      return uv * (1.0 + radial);
    }
    case 3: {
      const double radial = p[3] * r2 + p[4] * r2 * r2;
      return uv * (1.0 + radial);
    }
    case 4: {
      const double k1 = p[4], k2 = p[5], p1 = p[6], p2 = p[7];
      const double radial = k1 * r2 + k2 * r2 * r2;
      return {u + u * radial + 2 * p1 * u * v + p2 * (r2 + 2 * u * u),
              v + v * radial + 2 * p2 * u * v + p1 * (r2 + 2 * v * v)};
    }
    case 6: {
      const double k1 = p[4], k2 = p[5], p1 = p[6], p2 = p[7], k3 = p[8], k4 = p[9], k5 = p[10],
                   k6 = p[11];
      const double r4 = r2 * r2, r6 = r4 * r2;
      const double radial = (1 + k1 * r2 + k2 * r4 + k3 * r6) / (1 + k4 * r2 + k5 * r4 + k6 * r6);
      return {u * radial + 2 * p1 * u * v + p2 * (r2 + 2 * u * u),
              v * radial + 2 * p2 * u * v + p1 * (r2 + 2 * v * v)};
    }
    case 5: {
      double ut, vt, th;
      fisheye_theta(&ut, &vt, &th);
      const double t2 = th * th;
      const double f =
          1 + p[4] * t2 + p[5] * t2 * t2 + p[6] * t2 * t2 * t2 + p[7] * t2 * t2 * t2 * t2;
      return {ut * f, vt * f};
    }
    case 8:
    case 9: {
      double ut, vt, th;
      fisheye_theta(&ut, &vt, &th);
      const double t2 = th * th;
      const double f = id == 8 ? 1 + p[3] * t2 : 1 + p[3] * t2 + p[4] * t2 * t2;
      return {ut * f, vt * f};
    }
    case 14:
    case 15: {
      double ut, vt, th;
      fisheye_theta(&ut, &vt, &th);
      return {ut, vt};
    }
    case 10: {
      double ut, vt, th;
      fisheye_theta(&ut, &vt, &th);
      const double k1 = p[4], k2 = p[5], p1 = p[6], p2 = p[7], k3 = p[8], k4 = p[9], sx1 = p[10],
                   sy1 = p[11];
      const double s2 = ut * ut + vt * vt, s4 = s2 * s2;
      const double radial = k1 * s2 + k2 * s4 + k3 * s4 * s2 + k4 * s4 * s4;
      return {ut + ut * radial + 2 * p1 * ut * vt + p2 * (s2 + 2 * ut * ut) + sx1 * s2,
              vt + vt * radial + 2 * p2 * ut * vt + p1 * (s2 + 2 * vt * vt) + sy1 * s2};
    }
    case 7: {
      const double omega = p[4];
      const double radius = std::sqrt(r2);
      double factor;
      if (omega * omega < 1e-4) {
        factor = (omega * omega * r2) / 3.0 - omega * omega / 12.0 + 1.0;
      } else if (r2 < 1e-4) {
        const double th = std::tan(omega / 2.0);
        factor = (-2.0 * th * (4.0 * r2 * th * th - 3.0)) / (3.0 * omega);
      } else {
        factor = std::atan(radius * 2.0 * std::tan(omega / 2.0)) / (radius * omega);
      }
      return uv * factor;
    }
    default:
      STRATVIEW_CHECK(false, "camera model "
                                 << CameraModelName(id)
                                 << " has no pinhole core: undistortion is not supported");
  }
  return uv;
}

// Normalised distorted → normalised ideal for the division models (their closed form).
Eigen::Vector2d UndistortDivision(const std::vector<double>& p, const Eigen::Vector2d& d) {
  const double k = p.size() == 4 ? p[3] : p[4];
  return d / (1.0 + k * d.squaredNorm());
}

}  // namespace

int CameraModelNumParams(int model_id) {
  const ModelInfo* m = Find(model_id);
  return m ? m->num_params : -1;
}

std::string CameraModelName(int model_id) {
  const ModelInfo* m = Find(model_id);
  return m ? m->name : "UNKNOWN(" + std::to_string(model_id) + ")";
}

int CameraModelIdFromName(const std::string& name) {
  for (const auto& m : kModels)
    if (name == m.name) return m.id;
  return -1;
}

Eigen::Matrix3d Camera::PinholeIntrinsics() const {
  STRATVIEW_CHECK(CameraModelNumParams(model_id) == static_cast<int>(params.size()),
                  "camera " << camera_id << ": model " << CameraModelName(model_id) << " needs "
                            << CameraModelNumParams(model_id) << " parameters, has "
                            << params.size());
  STRATVIEW_CHECK(model_id != 11 && model_id != 16 && model_id != 17,
                  "camera " << camera_id << ": model " << CameraModelName(model_id)
                            << " is not supported for undistortion to a pinhole camera");
  Eigen::Matrix3d A = Eigen::Matrix3d::Identity();
  if (SingleFocal(model_id)) {
    A(0, 0) = A(1, 1) = params[0];
    A(0, 2) = params[1];
    A(1, 2) = params[2];
  } else {
    A(0, 0) = params[0];
    A(1, 1) = params[1];
    A(0, 2) = params[2];
    A(1, 2) = params[3];
  }
  STRATVIEW_CHECK(std::isfinite(A.sum()) && A(0, 0) > 0.0 && A(1, 1) > 0.0,
                  "camera " << camera_id << ": non-positive or non-finite focal length");
  return A;
}

Eigen::Vector2d Camera::Distort(const Eigen::Vector2d& ideal_pixel) const {
  const Eigen::Matrix3d A = PinholeIntrinsics();
  const Eigen::Vector2d uv((ideal_pixel.x() - A(0, 2)) / A(0, 0),
                           (ideal_pixel.y() - A(1, 2)) / A(1, 1));
  Eigen::Vector2d d;
  if (model_id == 12 || model_id == 13) {
    // Invert the division model's undistortion by Newton.
    d = uv;
    for (int it = 0; it < 100; ++it) {
      const Eigen::Vector2d r = UndistortDivision(params, d) - uv;
      if (r.norm() <= 1e-14 * (1.0 + uv.norm())) break;
      Eigen::Matrix2d J;
      for (int k = 0; k < 2; ++k) {
        Eigen::Vector2d h = Eigen::Vector2d::Zero();
        h(k) = 1e-7 * (1.0 + std::abs(d(k)));
        J.col(k) =
            (UndistortDivision(params, d + h) - UndistortDivision(params, d - h)) / (2 * h(k));
      }
      d -= J.inverse() * r;
    }
  } else {
    d = DistortNormalised(model_id, params, uv);
  }
  return {A(0, 0) * d.x() + A(0, 2), A(1, 1) * d.y() + A(1, 2)};
}

Eigen::Vector2d Camera::Undistort(const Eigen::Vector2d& pixel) const {
  const Eigen::Matrix3d A = PinholeIntrinsics();
  STRATVIEW_CHECK(pixel.allFinite(), "camera " << camera_id << ": non-finite pixel");
  const Eigen::Vector2d d((pixel.x() - A(0, 2)) / A(0, 0), (pixel.y() - A(1, 2)) / A(1, 1));
  Eigen::Vector2d uv;
  if (model_id == 0 || model_id == 1) {
    uv = d;
  } else if (model_id == 12 || model_id == 13) {
    uv = UndistortDivision(params, d);
  } else {
    // Newton on D(uv) = d from uv = d, numerical Jacobian.
    uv = d;
    bool converged = false;
    for (int it = 0; it < 100; ++it) {
      const Eigen::Vector2d r = DistortNormalised(model_id, params, uv) - d;
      if (r.norm() <= 1e-13 * (1.0 + d.norm())) {
        converged = true;
        break;
      }
      Eigen::Matrix2d J;
      for (int k = 0; k < 2; ++k) {
        Eigen::Vector2d h = Eigen::Vector2d::Zero();
        h(k) = 1e-7 * (1.0 + std::abs(uv(k)));
        J.col(k) = (DistortNormalised(model_id, params, uv + h) -
                    DistortNormalised(model_id, params, uv - h)) /
                   (2 * h(k));
      }
      const double det = J.determinant();
      if (!std::isfinite(det) || std::abs(det) < 1e-14) break;
      uv -= J.inverse() * r;
      if (!uv.allFinite()) break;
    }
    STRATVIEW_CHECK(converged, "camera "
                                   << camera_id << " (" << CameraModelName(model_id)
                                   << "): undistortion of (" << pixel.x() << ", " << pixel.y()
                                   << ") did not converge (outside the model's valid field?)");
  }
  return {A(0, 0) * uv.x() + A(0, 2), A(1, 1) * uv.y() + A(1, 2)};
}

Eigen::Matrix3d Image::Rotation() const {
  STRATVIEW_CHECK(qvec.allFinite() && qvec.norm() > 0.0,
                  "image " << image_id << ": invalid quaternion");
  const Eigen::Quaterniond q(qvec(0), qvec(1), qvec(2), qvec(3));
  return q.normalized().toRotationMatrix();
}

const Camera& Model::CameraById(std::uint32_t id) const {
  for (const auto& c : cameras)
    if (c.camera_id == id) return c;
  STRATVIEW_CHECK(false, "no camera with id " << id);
  return cameras.front();
}

const Image& Model::ImageById(std::uint32_t id) const {
  for (const auto& i : images)
    if (i.image_id == id) return i;
  STRATVIEW_CHECK(false, "no image with id " << id);
  return images.front();
}

void Model::Validate() const {
  std::unordered_map<std::uint32_t, const Image*> by_id;
  for (const auto& im : images) {
    CameraById(im.camera_id);
    by_id[im.image_id] = &im;
  }
  for (const auto& p : points3D)
    for (const auto& t : p.track) {
      const auto it = by_id.find(t.image_id);
      STRATVIEW_CHECK(it != by_id.end(), "point3D " << p.point3D_id
                                                    << ": track refers to missing image "
                                                    << t.image_id);
      STRATVIEW_CHECK(t.point2D_idx < it->second->points2D.size(),
                      "point3D " << p.point3D_id << ": keypoint " << t.point2D_idx
                                 << " out of range in image " << t.image_id);
      STRATVIEW_CHECK(it->second->points2D[t.point2D_idx].point3D_id == p.point3D_id,
                      "point3D " << p.point3D_id << ": image " << t.image_id << " keypoint "
                                 << t.point2D_idx << " does not refer back to it");
    }
}

Model ReadModel(const std::string& dir) {
  STRATVIEW_CHECK(fs::is_directory(dir), "model directory not found: " << dir);
  if (fs::is_regular_file(fs::path(dir) / "cameras.bin")) return ReadModelBinary(dir);
  if (fs::is_regular_file(fs::path(dir) / "cameras.txt")) return ReadModelText(dir);
  STRATVIEW_CHECK(false, dir << " holds no COLMAP model (no cameras.bin or cameras.txt)");
  return {};
}

}  // namespace stratview::colmap
