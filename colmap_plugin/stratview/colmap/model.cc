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
    {0, "SIMPLE_PINHOLE", 3},        {1, "PINHOLE", 4},
    {2, "SIMPLE_RADIAL", 4},         {3, "RADIAL", 5},
    {4, "OPENCV", 8},                {5, "OPENCV_FISHEYE", 8},
    {6, "FULL_OPENCV", 12},          {7, "FOV", 5},
    {8, "SIMPLE_RADIAL_FISHEYE", 4}, {9, "RADIAL_FISHEYE", 5},
    {10, "THIN_PRISM_FISHEYE", 12},  {11, "RAD_TAN_THIN_PRISM_FISHEYE", 16},
    {12, "SIMPLE_DIVISION", 4},      {13, "DIVISION", 5},
    {14, "SIMPLE_FISHEYE", 3},       {15, "FISHEYE", 4},
    {16, "EUCM", 6},                 {17, "EQUIRECTANGULAR", 2},
};

const ModelInfo* Find(int id) {
  for (const auto& m : kModels)
    if (m.id == id) return &m;
  return nullptr;
}

bool SingleFocal(int id) { return id == 0 || id == 2 || id == 3 || id == 8 || id == 9 || id == 12 || id == 14; }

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
      const double k1 = p[4], k2 = p[5], p1 = p[6], p2 = p[7], k3 = p[8], k4 = p[9], k5 = p[10], k6 = p[11];
      const double r4 = r2 * r2, r6 = r4 * r2;
      const double radial = (1 + k1 * r2 + k2 * r4 + k3 * r6) / (1 + k4 * r2 + k5 * r4 + k6 * r6);
      return {u * radial + 2 * p1 * u * v + p2 * (r2 + 2 * u * u),
              v * radial + 2 * p2 * u * v + p1 * (r2 + 2 * v * v)};
    }
    case 5: {
      double ut, vt, th;
      fisheye_theta(&ut, &vt, &th);
      const double t2 = th * th;
      const double f = 1 + p[4] * t2 + p[5] * t2 * t2 + p[6] * t2 * t2 * t2 + p[7] * t2 * t2 * t2 * t2;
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
      const double k1 = p[4], k2 = p[5], p1 = p[6], p2 = p[7], k3 = p[8], k4 = p[9], sx1 = p[10], sy1 = p[11];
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
      STRATVIEW_CHECK(false, "camera model " << CameraModelName(id)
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
                            << CameraModelNumParams(model_id) << " parameters, has " << params.size());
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
  const Eigen::Vector2d uv((ideal_pixel.x() - A(0, 2)) / A(0, 0), (ideal_pixel.y() - A(1, 2)) / A(1, 1));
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
        J.col(k) = (UndistortDivision(params, d + h) - UndistortDivision(params, d - h)) / (2 * h(k));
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
        J.col(k) = (DistortNormalised(model_id, params, uv + h) - DistortNormalised(model_id, params, uv - h)) / (2 * h(k));
      }
      const double det = J.determinant();
      if (!std::isfinite(det) || std::abs(det) < 1e-14) break;
      uv -= J.inverse() * r;
      if (!uv.allFinite()) break;
    }
    STRATVIEW_CHECK(converged, "camera " << camera_id << " (" << CameraModelName(model_id)
                                         << "): undistortion of (" << pixel.x() << ", " << pixel.y()
                                         << ") did not converge (outside the model's valid field?)");
  }
  return {A(0, 0) * uv.x() + A(0, 2), A(1, 1) * uv.y() + A(1, 2)};
}

Eigen::Matrix3d Image::Rotation() const {
  STRATVIEW_CHECK(qvec.allFinite() && qvec.norm() > 0.0, "image " << image_id << ": invalid quaternion");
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
      STRATVIEW_CHECK(it != by_id.end(), "point3D " << p.point3D_id << ": track refers to missing image " << t.image_id);
      STRATVIEW_CHECK(t.point2D_idx < it->second->points2D.size(),
                      "point3D " << p.point3D_id << ": keypoint " << t.point2D_idx << " out of range in image " << t.image_id);
      STRATVIEW_CHECK(it->second->points2D[t.point2D_idx].point3D_id == p.point3D_id,
                      "point3D " << p.point3D_id << ": image " << t.image_id << " keypoint " << t.point2D_idx
                                 << " does not refer back to it");
    }
}

// ---------------------------------------------------------------- binary

namespace {

class Reader {
 public:
  Reader(const std::string& bytes, std::string name) : b_(bytes), name_(std::move(name)) {}
  template <typename T>
  T Get() {
    Need(sizeof(T));
    T v;
    std::memcpy(&v, b_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  double Double() {
    const double v = Get<double>();
    return v;
  }
  std::string CString() {
    const size_t end = b_.find('\0', pos_);
    STRATVIEW_CHECK(end != std::string::npos, name_ << ": unterminated string at byte " << pos_ << " (truncated file?)");
    std::string s = b_.substr(pos_, end - pos_);
    pos_ = end + 1;
    return s;
  }
  // A count of records each at least `min_record` bytes: checked against what remains.
  std::uint64_t Count(size_t min_record) {
    const std::uint64_t n = Get<std::uint64_t>();
    STRATVIEW_CHECK(min_record == 0 || n <= Remaining() / min_record,
                    name_ << ": count " << n << " at byte " << pos_ - 8 << " exceeds the file size (corrupted or truncated)");
    return n;
  }
  std::uint32_t Count32(size_t min_record) {
    const std::uint32_t n = Get<std::uint32_t>();
    STRATVIEW_CHECK(min_record == 0 || n <= Remaining() / min_record,
                    name_ << ": count " << n << " at byte " << pos_ - 4 << " exceeds the file size (corrupted or truncated)");
    return n;
  }
  void Need(size_t n) const {
    STRATVIEW_CHECK(n <= Remaining(), name_ << ": truncated at byte " << pos_ << " (needs " << n << " more bytes, "
                                            << Remaining() << " left)");
  }
  size_t Remaining() const { return b_.size() - pos_; }
  void End() const {
    STRATVIEW_CHECK(pos_ == b_.size(), name_ << ": " << Remaining() << " trailing bytes after the last record");
  }
  const std::string& name() const { return name_; }

 private:
  const std::string& b_;
  std::string name_;
  size_t pos_ = 0;
};

class Writer {
 public:
  template <typename T>
  void Put(T v) {
    char buf[sizeof(T)];
    std::memcpy(buf, &v, sizeof(T));
    s_.append(buf, sizeof(T));
  }
  void CString(const std::string& s) {
    s_.append(s);
    s_.push_back('\0');
  }
  const std::string& str() const { return s_; }

 private:
  std::string s_;
};

std::string ReadFile(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  STRATVIEW_CHECK(f, "cannot open " << p.string());
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

void WriteFile(const fs::path& p, const std::string& s) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  STRATVIEW_CHECK(f, "cannot write " << p.string());
  f.write(s.data(), static_cast<std::streamsize>(s.size()));
  STRATVIEW_CHECK(f, "error writing " << p.string());
}

Eigen::Vector4d GetQ(Reader& r) {
  Eigen::Vector4d q;
  for (int k = 0; k < 4; ++k) q(k) = r.Double();
  return q;
}
Eigen::Vector3d GetT(Reader& r) {
  Eigen::Vector3d t;
  for (int k = 0; k < 3; ++k) t(k) = r.Double();
  return t;
}
void PutQT(Writer& w, const Eigen::Vector4d& q, const Eigen::Vector3d& t) {
  for (int k = 0; k < 4; ++k) w.Put(q(k));
  for (int k = 0; k < 3; ++k) w.Put(t(k));
}

}  // namespace

std::vector<Camera> ParseCamerasBinary(const std::string& bytes, const std::string& name) {
  Reader r(bytes, name);
  const std::uint64_t n = r.Count(24);
  std::vector<Camera> out;
  out.reserve(n);
  for (std::uint64_t i = 0; i < n; ++i) {
    Camera c;
    c.camera_id = r.Get<std::uint32_t>();
    c.model_id = r.Get<std::int32_t>();
    c.width = r.Get<std::uint64_t>();
    c.height = r.Get<std::uint64_t>();
    const int np = CameraModelNumParams(c.model_id);
    STRATVIEW_CHECK(np >= 0, name << ": camera " << c.camera_id << " has unknown model id " << c.model_id);
    r.Need(8 * static_cast<size_t>(np));
    for (int k = 0; k < np; ++k) c.params.push_back(r.Double());
    out.push_back(std::move(c));
  }
  r.End();
  return out;
}

std::vector<Image> ParseImagesBinary(const std::string& bytes, const std::string& name) {
  Reader r(bytes, name);
  const std::uint64_t n = r.Count(4 + 56 + 4 + 1 + 8);
  std::vector<Image> out;
  out.reserve(n);
  for (std::uint64_t i = 0; i < n; ++i) {
    Image im;
    im.image_id = r.Get<std::uint32_t>();
    im.qvec = GetQ(r);
    im.tvec = GetT(r);
    im.camera_id = r.Get<std::uint32_t>();
    im.name = r.CString();
    const std::uint64_t np = r.Count(24);
    im.points2D.resize(np);
    for (auto& p : im.points2D) {
      p.xy.x() = r.Double();
      p.xy.y() = r.Double();
      p.point3D_id = r.Get<std::uint64_t>();
    }
    out.push_back(std::move(im));
  }
  r.End();
  return out;
}

std::vector<Point3D> ParsePoints3DBinary(const std::string& bytes, const std::string& name) {
  Reader r(bytes, name);
  const std::uint64_t n = r.Count(8 + 24 + 3 + 8 + 8);
  std::vector<Point3D> out;
  out.reserve(n);
  for (std::uint64_t i = 0; i < n; ++i) {
    Point3D p;
    p.point3D_id = r.Get<std::uint64_t>();
    p.xyz = GetT(r);
    for (auto& c : p.rgb) c = r.Get<std::uint8_t>();
    p.error = r.Double();
    const std::uint64_t nt = r.Count(8);
    p.track.resize(nt);
    for (auto& t : p.track) {
      t.image_id = r.Get<std::uint32_t>();
      t.point2D_idx = r.Get<std::uint32_t>();
    }
    out.push_back(std::move(p));
  }
  r.End();
  return out;
}

std::vector<Rig> ParseRigsBinary(const std::string& bytes, const std::string& name) {
  Reader r(bytes, name);
  const std::uint64_t n = r.Count(16);
  std::vector<Rig> out;
  out.reserve(n);
  for (std::uint64_t i = 0; i < n; ++i) {
    Rig rig;
    rig.rig_id = r.Get<std::uint32_t>();
    const std::uint32_t num_sensors = r.Count32(0);
    STRATVIEW_CHECK(num_sensors >= 1, name << ": rig " << rig.rig_id << " has no sensor");
    STRATVIEW_CHECK(num_sensors - 1 <= r.Remaining() / 9, name << ": rig " << rig.rig_id << " sensor count exceeds the file");
    rig.ref_sensor.type = r.Get<std::int32_t>();
    rig.ref_sensor.id = r.Get<std::uint32_t>();
    for (std::uint32_t k = 1; k < num_sensors; ++k) {
      RigSensor s;
      s.sensor.type = r.Get<std::int32_t>();
      s.sensor.id = r.Get<std::uint32_t>();
      const std::uint8_t has_pose = r.Get<std::uint8_t>();
      STRATVIEW_CHECK(has_pose <= 1, name << ": rig " << rig.rig_id << ": invalid has_pose byte " << int(has_pose));
      s.has_pose = has_pose == 1;
      if (s.has_pose) {
        s.qvec = GetQ(r);
        s.tvec = GetT(r);
      }
      rig.sensors.push_back(s);
    }
    out.push_back(std::move(rig));
  }
  r.End();
  return out;
}

std::vector<Frame> ParseFramesBinary(const std::string& bytes, const std::string& name) {
  Reader r(bytes, name);
  const std::uint64_t n = r.Count(68);
  std::vector<Frame> out;
  out.reserve(n);
  for (std::uint64_t i = 0; i < n; ++i) {
    Frame f;
    f.frame_id = r.Get<std::uint32_t>();
    f.rig_id = r.Get<std::uint32_t>();
    f.qvec = GetQ(r);
    f.tvec = GetT(r);
    const std::uint32_t nd = r.Count32(16);
    f.data.resize(nd);
    for (auto& d : f.data) {
      d.sensor.type = r.Get<std::int32_t>();
      d.sensor.id = r.Get<std::uint32_t>();
      d.data_id = r.Get<std::uint64_t>();
    }
    out.push_back(std::move(f));
  }
  r.End();
  return out;
}

namespace {

std::string SerializeCameras(const std::vector<Camera>& cams) {
  Writer w;
  w.Put<std::uint64_t>(cams.size());
  for (const auto& c : cams) {
    STRATVIEW_CHECK(CameraModelNumParams(c.model_id) == static_cast<int>(c.params.size()),
                    "camera " << c.camera_id << ": " << c.params.size() << " parameters for model "
                              << CameraModelName(c.model_id));
    w.Put<std::uint32_t>(c.camera_id);
    w.Put<std::int32_t>(c.model_id);
    w.Put<std::uint64_t>(c.width);
    w.Put<std::uint64_t>(c.height);
    for (double p : c.params) w.Put(p);
  }
  return w.str();
}

std::string SerializeImages(const std::vector<Image>& images) {
  Writer w;
  w.Put<std::uint64_t>(images.size());
  for (const auto& im : images) {
    STRATVIEW_CHECK(im.name.find('\0') == std::string::npos, "image name contains a NUL byte");
    w.Put<std::uint32_t>(im.image_id);
    PutQT(w, im.qvec, im.tvec);
    w.Put<std::uint32_t>(im.camera_id);
    w.CString(im.name);
    w.Put<std::uint64_t>(im.points2D.size());
    for (const auto& p : im.points2D) {
      w.Put(p.xy.x());
      w.Put(p.xy.y());
      w.Put<std::uint64_t>(p.point3D_id);
    }
  }
  return w.str();
}

std::string SerializePoints3D(const std::vector<Point3D>& pts) {
  Writer w;
  w.Put<std::uint64_t>(pts.size());
  for (const auto& p : pts) {
    w.Put<std::uint64_t>(p.point3D_id);
    for (int k = 0; k < 3; ++k) w.Put(p.xyz(k));
    for (auto c : p.rgb) w.Put<std::uint8_t>(c);
    w.Put(p.error);
    w.Put<std::uint64_t>(p.track.size());
    for (const auto& t : p.track) {
      w.Put<std::uint32_t>(t.image_id);
      w.Put<std::uint32_t>(t.point2D_idx);
    }
  }
  return w.str();
}

std::string SerializeRigs(const std::vector<Rig>& rigs) {
  Writer w;
  w.Put<std::uint64_t>(rigs.size());
  for (const auto& rig : rigs) {
    w.Put<std::uint32_t>(rig.rig_id);
    w.Put<std::uint32_t>(static_cast<std::uint32_t>(rig.sensors.size() + 1));
    w.Put<std::int32_t>(rig.ref_sensor.type);
    w.Put<std::uint32_t>(rig.ref_sensor.id);
    for (const auto& s : rig.sensors) {
      w.Put<std::int32_t>(s.sensor.type);
      w.Put<std::uint32_t>(s.sensor.id);
      w.Put<std::uint8_t>(s.has_pose ? 1 : 0);
      if (s.has_pose) PutQT(w, s.qvec, s.tvec);
    }
  }
  return w.str();
}

std::string SerializeFrames(const std::vector<Frame>& frames) {
  Writer w;
  w.Put<std::uint64_t>(frames.size());
  for (const auto& f : frames) {
    w.Put<std::uint32_t>(f.frame_id);
    w.Put<std::uint32_t>(f.rig_id);
    PutQT(w, f.qvec, f.tvec);
    w.Put<std::uint32_t>(static_cast<std::uint32_t>(f.data.size()));
    for (const auto& d : f.data) {
      w.Put<std::int32_t>(d.sensor.type);
      w.Put<std::uint32_t>(d.sensor.id);
      w.Put<std::uint64_t>(d.data_id);
    }
  }
  return w.str();
}

void CheckDir(const std::string& dir) {
  STRATVIEW_CHECK(fs::is_directory(dir), "model directory not found: " << dir);
}

}  // namespace

Model ReadModelBinary(const std::string& dir) {
  CheckDir(dir);
  const fs::path d(dir);
  Model m;
  for (const char* f : {"cameras.bin", "images.bin", "points3D.bin"})
    STRATVIEW_CHECK(fs::is_regular_file(d / f), "missing " << (d / f).string());
  m.cameras = ParseCamerasBinary(ReadFile(d / "cameras.bin"), (d / "cameras.bin").string());
  m.images = ParseImagesBinary(ReadFile(d / "images.bin"), (d / "images.bin").string());
  m.points3D = ParsePoints3DBinary(ReadFile(d / "points3D.bin"), (d / "points3D.bin").string());
  const bool rigs = fs::is_regular_file(d / "rigs.bin"), frames = fs::is_regular_file(d / "frames.bin");
  STRATVIEW_CHECK(rigs == frames, dir << ": rigs.bin and frames.bin must come together");
  if (rigs) {
    m.rigs = ParseRigsBinary(ReadFile(d / "rigs.bin"), (d / "rigs.bin").string());
    m.frames = ParseFramesBinary(ReadFile(d / "frames.bin"), (d / "frames.bin").string());
    m.has_rigs_and_frames = true;
  }
  return m;
}

void WriteModelBinary(const Model& m, const std::string& dir) {
  fs::create_directories(dir);
  const fs::path d(dir);
  WriteFile(d / "cameras.bin", SerializeCameras(m.cameras));
  WriteFile(d / "images.bin", SerializeImages(m.images));
  WriteFile(d / "points3D.bin", SerializePoints3D(m.points3D));
  if (m.has_rigs_and_frames) {
    WriteFile(d / "rigs.bin", SerializeRigs(m.rigs));
    WriteFile(d / "frames.bin", SerializeFrames(m.frames));
  }
}

// ---------------------------------------------------------------- text

namespace {

std::string SensorTypeName(std::int32_t t) {
  if (t == 0) return "CAMERA";
  if (t == 1) return "IMU";
  STRATVIEW_CHECK(false, "unknown sensor type " << t);
  return "";
}

std::int32_t SensorTypeFromName(const std::string& s, const std::string& where) {
  if (s == "CAMERA") return 0;
  if (s == "IMU") return 1;
  STRATVIEW_CHECK(false, where << ": unknown sensor type '" << s << "'");
  return 0;
}

// Data lines (non-empty, not starting with '#').
std::vector<std::string> DataLines(const fs::path& p) {
  std::ifstream f(p);
  STRATVIEW_CHECK(f, "cannot open " << p.string());
  std::vector<std::string> out;
  std::string line;
  while (std::getline(f, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') {
      // images.txt: an empty POINTS2D line is meaningful; keep blank lines there (handled by caller).
      if (first == std::string::npos) out.push_back("");
      continue;
    }
    out.push_back(line);
  }
  return out;
}

class Tokens {
 public:
  Tokens(const std::string& line, std::string where) : ss_(line), where_(std::move(where)) {}
  std::string Str() {
    std::string s;
    STRATVIEW_CHECK(static_cast<bool>(ss_ >> s), where_ << ": missing field");
    return s;
  }
  double Dbl() {
    const std::string s = Str();
    try {
      size_t used = 0;
      const double v = std::stod(s, &used);
      STRATVIEW_CHECK(used == s.size(), where_ << ": bad number '" << s << "'");
      return v;
    } catch (const std::out_of_range&) {
      return s[0] == '-' ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
    } catch (const std::invalid_argument&) {
      STRATVIEW_CHECK(false, where_ << ": bad number '" << s << "'");
    }
    return 0.0;
  }
  template <typename T>
  T Int() {
    const std::string s = Str();
    try {
      size_t used = 0;
      if (s == "-1") return static_cast<T>(-1);
      const unsigned long long v = std::stoull(s, &used);
      STRATVIEW_CHECK(used == s.size() && s[0] != '-' && v <= std::numeric_limits<T>::max(),
                      where_ << ": bad integer '" << s << "'");
      return static_cast<T>(v);
    } catch (const std::logic_error&) {
      STRATVIEW_CHECK(false, where_ << ": bad integer '" << s << "'");
    }
    return 0;
  }
  bool Done() {
    std::string s;
    return !(ss_ >> s);
  }

 private:
  std::istringstream ss_;
  std::string where_;
};

std::vector<std::string> NonBlank(const std::vector<std::string>& lines) {
  std::vector<std::string> out;
  for (const auto& l : lines)
    if (!l.empty()) out.push_back(l);
  return out;
}

std::ostream& Num(std::ostream& os) { return os << std::setprecision(17); }

}  // namespace

Model ReadModelText(const std::string& dir) {
  CheckDir(dir);
  const fs::path d(dir);
  Model m;
  for (const char* f : {"cameras.txt", "images.txt", "points3D.txt"})
    STRATVIEW_CHECK(fs::is_regular_file(d / f), "missing " << (d / f).string());
  int ln = 0;
  for (const auto& line : NonBlank(DataLines(d / "cameras.txt"))) {
    Tokens t(line, (d / "cameras.txt").string() + " record " + std::to_string(++ln));
    Camera c;
    c.camera_id = t.Int<std::uint32_t>();
    const std::string model = t.Str();
    c.model_id = CameraModelIdFromName(model);
    STRATVIEW_CHECK(c.model_id >= 0, "cameras.txt: unknown camera model '" << model << "'");
    c.width = t.Int<std::uint64_t>();
    c.height = t.Int<std::uint64_t>();
    for (int k = 0; k < CameraModelNumParams(c.model_id); ++k) c.params.push_back(t.Dbl());
    STRATVIEW_CHECK(t.Done(), "cameras.txt: extra fields for camera " << c.camera_id);
    m.cameras.push_back(c);
  }
  {
    // Two lines per image; the second (POINTS2D) may be empty.
    std::vector<std::string> lines;
    std::ifstream f(d / "images.txt");
    std::string line;
    while (std::getline(f, line)) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (!line.empty() && line[0] == '#') continue;
      lines.push_back(line);
    }
    while (!lines.empty() && lines.back().find_first_not_of(" \t") == std::string::npos) lines.pop_back();
    size_t i = 0;
    while (i < lines.size()) {
      if (lines[i].find_first_not_of(" \t") == std::string::npos) {
        ++i;
        continue;
      }
      Tokens t(lines[i], "images.txt line " + std::to_string(i + 1));
      Image im;
      im.image_id = t.Int<std::uint32_t>();
      for (int k = 0; k < 4; ++k) im.qvec(k) = t.Dbl();
      for (int k = 0; k < 3; ++k) im.tvec(k) = t.Dbl();
      im.camera_id = t.Int<std::uint32_t>();
      // The name is the rest of the line (it may contain spaces).
      {
        std::istringstream ss(lines[i]);
        std::string tok;
        for (int k = 0; k < 9; ++k) ss >> tok;
        std::string rest;
        std::getline(ss, rest);
        const size_t b = rest.find_first_not_of(' ');
        im.name = b == std::string::npos ? "" : rest.substr(b);
      }
      STRATVIEW_CHECK(!im.name.empty(), "images.txt: image " << im.image_id << " has no name");
      const std::string pts = i + 1 < lines.size() ? lines[i + 1] : "";
      Tokens p(pts, "images.txt line " + std::to_string(i + 2));
      std::istringstream probe(pts);
      std::vector<std::string> fields;
      std::string tok;
      while (probe >> tok) fields.push_back(tok);
      STRATVIEW_CHECK(fields.size() % 3 == 0, "images.txt: POINTS2D of image " << im.image_id << " is not a multiple of 3 values");
      for (size_t k = 0; k < fields.size() / 3; ++k) {
        Point2D q;
        q.xy.x() = p.Dbl();
        q.xy.y() = p.Dbl();
        q.point3D_id = p.Int<std::uint64_t>();
        im.points2D.push_back(q);
      }
      m.images.push_back(im);
      i += 2;
    }
  }
  ln = 0;
  for (const auto& line : NonBlank(DataLines(d / "points3D.txt"))) {
    Tokens t(line, "points3D.txt record " + std::to_string(++ln));
    Point3D p;
    p.point3D_id = t.Int<std::uint64_t>();
    for (int k = 0; k < 3; ++k) p.xyz(k) = t.Dbl();
    for (auto& c : p.rgb) c = t.Int<std::uint8_t>();
    p.error = t.Dbl();
    std::istringstream ss(line);
    std::string tok;
    for (int k = 0; k < 8; ++k) ss >> tok;
    std::vector<std::string> rest;
    while (ss >> tok) rest.push_back(tok);
    STRATVIEW_CHECK(rest.size() % 2 == 0, "points3D.txt: odd TRACK for point " << p.point3D_id);
    for (size_t k = 0; k < rest.size(); k += 2) {
      Tokens e(rest[k] + " " + rest[k + 1], "points3D.txt point " + std::to_string(p.point3D_id));
      TrackElement te;
      te.image_id = e.Int<std::uint32_t>();
      te.point2D_idx = e.Int<std::uint32_t>();
      p.track.push_back(te);
    }
    m.points3D.push_back(p);
  }
  const bool rigs = fs::is_regular_file(d / "rigs.txt"), frames = fs::is_regular_file(d / "frames.txt");
  STRATVIEW_CHECK(rigs == frames, dir << ": rigs.txt and frames.txt must come together");
  if (rigs) {
    m.has_rigs_and_frames = true;
    ln = 0;
    for (const auto& line : NonBlank(DataLines(d / "rigs.txt"))) {
      const std::string where = "rigs.txt record " + std::to_string(++ln);
      Tokens t(line, where);
      Rig r;
      r.rig_id = t.Int<std::uint32_t>();
      const std::uint32_t ns = t.Int<std::uint32_t>();
      STRATVIEW_CHECK(ns >= 1 && ns < 100000, where << ": bad sensor count " << ns);
      r.ref_sensor.type = SensorTypeFromName(t.Str(), where);
      r.ref_sensor.id = t.Int<std::uint32_t>();
      for (std::uint32_t k = 1; k < ns; ++k) {
        RigSensor s;
        s.sensor.type = SensorTypeFromName(t.Str(), where);
        s.sensor.id = t.Int<std::uint32_t>();
        const int hp = t.Int<std::uint32_t>();
        STRATVIEW_CHECK(hp <= 1, where << ": HAS_POSE must be 0 or 1");
        s.has_pose = hp == 1;
        if (s.has_pose) {
          for (int q = 0; q < 4; ++q) s.qvec(q) = t.Dbl();
          for (int q = 0; q < 3; ++q) s.tvec(q) = t.Dbl();
        }
        r.sensors.push_back(s);
      }
      STRATVIEW_CHECK(t.Done(), where << ": extra fields");
      m.rigs.push_back(r);
    }
    ln = 0;
    for (const auto& line : NonBlank(DataLines(d / "frames.txt"))) {
      const std::string where = "frames.txt record " + std::to_string(++ln);
      Tokens t(line, where);
      Frame f;
      f.frame_id = t.Int<std::uint32_t>();
      f.rig_id = t.Int<std::uint32_t>();
      for (int q = 0; q < 4; ++q) f.qvec(q) = t.Dbl();
      for (int q = 0; q < 3; ++q) f.tvec(q) = t.Dbl();
      const std::uint32_t nd = t.Int<std::uint32_t>();
      STRATVIEW_CHECK(nd < 1000000, where << ": bad data count");
      for (std::uint32_t k = 0; k < nd; ++k) {
        FrameData fd;
        fd.sensor.type = SensorTypeFromName(t.Str(), where);
        fd.sensor.id = t.Int<std::uint32_t>();
        fd.data_id = t.Int<std::uint64_t>();
        f.data.push_back(fd);
      }
      STRATVIEW_CHECK(t.Done(), where << ": extra fields");
      m.frames.push_back(f);
    }
  }
  return m;
}

void WriteModelText(const Model& m, const std::string& dir) {
  fs::create_directories(dir);
  const fs::path d(dir);
  {
    std::ostringstream os;
    os << "# Camera list with one line of data per camera:\n"
       << "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n"
       << "# Number of cameras: " << m.cameras.size() << "\n";
    for (const auto& c : m.cameras) {
      os << c.camera_id << " " << CameraModelName(c.model_id) << " " << c.width << " " << c.height;
      for (double p : c.params) os << " " << Num << p;
      os << "\n";
    }
    WriteFile(d / "cameras.txt", os.str());
  }
  {
    size_t obs = 0;
    for (const auto& im : m.images) obs += im.points2D.size();
    std::ostringstream os;
    os << "# Image list with two lines of data per image:\n"
       << "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
       << "#   POINTS2D[] as (X, Y, POINT3D_ID)\n"
       << "# Number of images: " << m.images.size() << ", mean observations per image: "
       << (m.images.empty() ? 0.0 : double(obs) / m.images.size()) << "\n";
    for (const auto& im : m.images) {
      os << im.image_id;
      for (int k = 0; k < 4; ++k) os << " " << Num << im.qvec(k);
      for (int k = 0; k < 3; ++k) os << " " << Num << im.tvec(k);
      os << " " << im.camera_id << " " << im.name << "\n";
      bool first = true;
      for (const auto& p : im.points2D) {
        os << (first ? "" : " ") << Num << p.xy.x() << " " << Num << p.xy.y() << " ";
        if (p.point3D_id == kInvalidPoint3DId) os << -1;
        else os << p.point3D_id;
        first = false;
      }
      os << "\n";
    }
    WriteFile(d / "images.txt", os.str());
  }
  {
    size_t tl = 0;
    for (const auto& p : m.points3D) tl += p.track.size();
    std::ostringstream os;
    os << "# 3D point list with one line of data per point:\n"
       << "#   POINT3D_ID, X, Y, Z, R, G, B, ERROR, TRACK[] as (IMAGE_ID, POINT2D_IDX)\n"
       << "# Number of points: " << m.points3D.size() << ", mean track length: "
       << (m.points3D.empty() ? 0.0 : double(tl) / m.points3D.size()) << "\n";
    for (const auto& p : m.points3D) {
      os << p.point3D_id;
      for (int k = 0; k < 3; ++k) os << " " << Num << p.xyz(k);
      for (auto c : p.rgb) os << " " << int(c);
      os << " " << Num << p.error;
      for (const auto& t : p.track) os << " " << t.image_id << " " << t.point2D_idx;
      os << "\n";
    }
    WriteFile(d / "points3D.txt", os.str());
  }
  if (m.has_rigs_and_frames) {
    std::ostringstream os;
    os << "# Rig calib list with one line of data per calib:\n"
       << "#   RIG_ID, NUM_SENSORS, REF_SENSOR_TYPE, REF_SENSOR_ID, SENSORS[] as (SENSOR_TYPE, "
          "SENSOR_ID, HAS_POSE, [QW, QX, QY, QZ, TX, TY, TZ])\n"
       << "# Number of rigs: " << m.rigs.size() << "\n";
    for (const auto& r : m.rigs) {
      os << r.rig_id << " " << r.sensors.size() + 1 << " " << SensorTypeName(r.ref_sensor.type) << " "
         << r.ref_sensor.id;
      for (const auto& s : r.sensors) {
        os << " " << SensorTypeName(s.sensor.type) << " " << s.sensor.id << " " << (s.has_pose ? 1 : 0);
        if (s.has_pose) {
          for (int k = 0; k < 4; ++k) os << " " << Num << s.qvec(k);
          for (int k = 0; k < 3; ++k) os << " " << Num << s.tvec(k);
        }
      }
      os << "\n";
    }
    WriteFile(d / "rigs.txt", os.str());
    std::ostringstream fs_;
    fs_ << "# Frame list with one line of data per frame:\n"
        << "#   FRAME_ID, RIG_ID, RIG_FROM_WORLD[QW, QX, QY, QZ, TX, TY, TZ], NUM_DATA_IDS, "
           "DATA_IDS[] as (SENSOR_TYPE, SENSOR_ID, DATA_ID)\n"
        << "# Number of frames: " << m.frames.size() << "\n";
    for (const auto& f : m.frames) {
      fs_ << f.frame_id << " " << f.rig_id;
      for (int k = 0; k < 4; ++k) fs_ << " " << Num << f.qvec(k);
      for (int k = 0; k < 3; ++k) fs_ << " " << Num << f.tvec(k);
      fs_ << " " << f.data.size();
      for (const auto& dd : f.data) fs_ << " " << SensorTypeName(dd.sensor.type) << " " << dd.sensor.id << " " << dd.data_id;
      fs_ << "\n";
    }
    WriteFile(d / "frames.txt", fs_.str());
  }
}

Model ReadModel(const std::string& dir) {
  CheckDir(dir);
  if (fs::is_regular_file(fs::path(dir) / "cameras.bin")) return ReadModelBinary(dir);
  if (fs::is_regular_file(fs::path(dir) / "cameras.txt")) return ReadModelText(dir);
  STRATVIEW_CHECK(false, dir << " holds no COLMAP model (no cameras.bin or cameras.txt)");
  return {};
}

}  // namespace stratview::colmap
