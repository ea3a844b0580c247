// COLMAP's text model format (cameras/images/points3D/rigs/frames .txt; model.h).
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <optional>
#include <sstream>
#include <unordered_map>

#include "stratview/base/byte_io.h"
#include "stratview/base/check.h"
#include "stratview/base/text_io.h"
#include "stratview/colmap/model.h"

namespace stratview::colmap {

namespace fs = std::filesystem;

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
      // images.txt: an empty POINTS2D line is meaningful; keep blank lines there (handled by
      // caller).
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
    const std::optional<double> v = ParseDouble(s, /*overflow_to_infinity=*/true);
    STRATVIEW_CHECK(v.has_value(), where_ << ": bad number '" << s << "'");
    return *v;
  }
  template <typename T>
  T Int() {
    const std::string s = Str();
    if (s == "-1") return static_cast<T>(-1);
    const std::optional<unsigned long long> v =
        ParseUnsigned(s, static_cast<unsigned long long>(std::numeric_limits<T>::max()));
    STRATVIEW_CHECK(v.has_value(), where_ << ": bad integer '" << s << "'");
    return static_cast<T>(*v);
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
  STRATVIEW_CHECK(fs::is_directory(dir), "model directory not found: " << dir);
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
    while (!lines.empty() && lines.back().find_first_not_of(" \t") == std::string::npos)
      lines.pop_back();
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
      STRATVIEW_CHECK(fields.size() % 3 == 0, "images.txt: POINTS2D of image "
                                                  << im.image_id
                                                  << " is not a multiple of 3 values");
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
  const bool rigs = fs::is_regular_file(d / "rigs.txt"),
             frames = fs::is_regular_file(d / "frames.txt");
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
    WriteFileBytes(d / "cameras.txt", os.str());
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
        if (p.point3D_id == kInvalidPoint3DId)
          os << -1;
        else
          os << p.point3D_id;
        first = false;
      }
      os << "\n";
    }
    WriteFileBytes(d / "images.txt", os.str());
  }
  {
    size_t tl = 0;
    for (const auto& p : m.points3D) tl += p.track.size();
    std::ostringstream os;
    os << "# 3D point list with one line of data per point:\n"
       << "#   POINT3D_ID, X, Y, Z, R, G, B, ERROR, TRACK[] as (IMAGE_ID, POINT2D_IDX)\n"
       << "# Number of points: " << m.points3D.size()
       << ", mean track length: " << (m.points3D.empty() ? 0.0 : double(tl) / m.points3D.size())
       << "\n";
    for (const auto& p : m.points3D) {
      os << p.point3D_id;
      for (int k = 0; k < 3; ++k) os << " " << Num << p.xyz(k);
      for (auto c : p.rgb) os << " " << int(c);
      os << " " << Num << p.error;
      for (const auto& t : p.track) os << " " << t.image_id << " " << t.point2D_idx;
      os << "\n";
    }
    WriteFileBytes(d / "points3D.txt", os.str());
  }
  if (m.has_rigs_and_frames) {
    std::ostringstream os;
    os << "# Rig calib list with one line of data per calib:\n"
       << "#   RIG_ID, NUM_SENSORS, REF_SENSOR_TYPE, REF_SENSOR_ID, SENSORS[] as (SENSOR_TYPE, "
          "SENSOR_ID, HAS_POSE, [QW, QX, QY, QZ, TX, TY, TZ])\n"
       << "# Number of rigs: " << m.rigs.size() << "\n";
    for (const auto& r : m.rigs) {
      os << r.rig_id << " " << r.sensors.size() + 1 << " " << SensorTypeName(r.ref_sensor.type)
         << " " << r.ref_sensor.id;
      for (const auto& s : r.sensors) {
        os << " " << SensorTypeName(s.sensor.type) << " " << s.sensor.id << " "
           << (s.has_pose ? 1 : 0);
        if (s.has_pose) {
          for (int k = 0; k < 4; ++k) os << " " << Num << s.qvec(k);
          for (int k = 0; k < 3; ++k) os << " " << Num << s.tvec(k);
        }
      }
      os << "\n";
    }
    WriteFileBytes(d / "rigs.txt", os.str());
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
      for (const auto& dd : f.data)
        fs_ << " " << SensorTypeName(dd.sensor.type) << " " << dd.sensor.id << " " << dd.data_id;
      fs_ << "\n";
    }
    WriteFileBytes(d / "frames.txt", fs_.str());
  }
}

}  // namespace stratview::colmap
