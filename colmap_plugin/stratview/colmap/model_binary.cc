// COLMAP's binary model format (cameras/images/points3D/rigs/frames .bin; model.h).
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
#include "stratview/colmap/model.h"

namespace stratview::colmap {

namespace fs = std::filesystem;

namespace {

Eigen::Vector4d GetQ(ByteReader& r) {
  Eigen::Vector4d q;
  for (int k = 0; k < 4; ++k) q(k) = r.Get<double>();
  return q;
}
Eigen::Vector3d GetT(ByteReader& r) {
  Eigen::Vector3d t;
  for (int k = 0; k < 3; ++k) t(k) = r.Get<double>();
  return t;
}
void PutQT(ByteWriter& w, const Eigen::Vector4d& q, const Eigen::Vector3d& t) {
  for (int k = 0; k < 4; ++k) w.Put(q(k));
  for (int k = 0; k < 3; ++k) w.Put(t(k));
}

}  // namespace

std::vector<Camera> ParseCamerasBinary(const std::string& bytes, const std::string& name) {
  ByteReader r(bytes, name);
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
    STRATVIEW_CHECK(np >= 0,
                    name << ": camera " << c.camera_id << " has unknown model id " << c.model_id);
    r.Need(8 * static_cast<size_t>(np));
    for (int k = 0; k < np; ++k) c.params.push_back(r.Get<double>());
    out.push_back(std::move(c));
  }
  r.End();
  return out;
}

std::vector<Image> ParseImagesBinary(const std::string& bytes, const std::string& name) {
  ByteReader r(bytes, name);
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
      p.xy.x() = r.Get<double>();
      p.xy.y() = r.Get<double>();
      p.point3D_id = r.Get<std::uint64_t>();
    }
    out.push_back(std::move(im));
  }
  r.End();
  return out;
}

std::vector<Point3D> ParsePoints3DBinary(const std::string& bytes, const std::string& name) {
  ByteReader r(bytes, name);
  const std::uint64_t n = r.Count(8 + 24 + 3 + 8 + 8);
  std::vector<Point3D> out;
  out.reserve(n);
  for (std::uint64_t i = 0; i < n; ++i) {
    Point3D p;
    p.point3D_id = r.Get<std::uint64_t>();
    p.xyz = GetT(r);
    for (auto& c : p.rgb) c = r.Get<std::uint8_t>();
    p.error = r.Get<double>();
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
  ByteReader r(bytes, name);
  const std::uint64_t n = r.Count(16);
  std::vector<Rig> out;
  out.reserve(n);
  for (std::uint64_t i = 0; i < n; ++i) {
    Rig rig;
    rig.rig_id = r.Get<std::uint32_t>();
    const std::uint32_t num_sensors = r.Count<std::uint32_t>(0);
    STRATVIEW_CHECK(num_sensors >= 1, name << ": rig " << rig.rig_id << " has no sensor");
    STRATVIEW_CHECK(num_sensors - 1 <= r.Remaining() / 9,
                    name << ": rig " << rig.rig_id << " sensor count exceeds the file");
    rig.ref_sensor.type = r.Get<std::int32_t>();
    rig.ref_sensor.id = r.Get<std::uint32_t>();
    for (std::uint32_t k = 1; k < num_sensors; ++k) {
      RigSensor s;
      s.sensor.type = r.Get<std::int32_t>();
      s.sensor.id = r.Get<std::uint32_t>();
      const std::uint8_t has_pose = r.Get<std::uint8_t>();
      STRATVIEW_CHECK(has_pose <= 1, name << ": rig " << rig.rig_id << ": invalid has_pose byte "
                                          << int(has_pose));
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
  ByteReader r(bytes, name);
  const std::uint64_t n = r.Count(68);
  std::vector<Frame> out;
  out.reserve(n);
  for (std::uint64_t i = 0; i < n; ++i) {
    Frame f;
    f.frame_id = r.Get<std::uint32_t>();
    f.rig_id = r.Get<std::uint32_t>();
    f.qvec = GetQ(r);
    f.tvec = GetT(r);
    const std::uint32_t nd = r.Count<std::uint32_t>(16);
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
  ByteWriter w;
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
  ByteWriter w;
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
  ByteWriter w;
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
  ByteWriter w;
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
  ByteWriter w;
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
  m.cameras = ParseCamerasBinary(ReadFileBytes(d / "cameras.bin"), (d / "cameras.bin").string());
  m.images = ParseImagesBinary(ReadFileBytes(d / "images.bin"), (d / "images.bin").string());
  m.points3D =
      ParsePoints3DBinary(ReadFileBytes(d / "points3D.bin"), (d / "points3D.bin").string());
  const bool rigs = fs::is_regular_file(d / "rigs.bin"),
             frames = fs::is_regular_file(d / "frames.bin");
  STRATVIEW_CHECK(rigs == frames, dir << ": rigs.bin and frames.bin must come together");
  if (rigs) {
    m.rigs = ParseRigsBinary(ReadFileBytes(d / "rigs.bin"), (d / "rigs.bin").string());
    m.frames = ParseFramesBinary(ReadFileBytes(d / "frames.bin"), (d / "frames.bin").string());
    m.has_rigs_and_frames = true;
  }
  return m;
}

void WriteModelBinary(const Model& m, const std::string& dir) {
  fs::create_directories(dir);
  const fs::path d(dir);
  WriteFileBytes(d / "cameras.bin", SerializeCameras(m.cameras));
  WriteFileBytes(d / "images.bin", SerializeImages(m.images));
  WriteFileBytes(d / "points3D.bin", SerializePoints3D(m.points3D));
  if (m.has_rigs_and_frames) {
    WriteFileBytes(d / "rigs.bin", SerializeRigs(m.rigs));
    WriteFileBytes(d / "frames.bin", SerializeFrames(m.frames));
  }
}

}  // namespace stratview::colmap
