#include "stratview/colmap/model.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

namespace stratview::colmap {
namespace {

namespace fs = std::filesystem;

std::string Slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// A scratch directory, removed when the test ends (passed or failed).
struct TempDir {
  explicit TempDir(const std::string& name)
      : path(fs::temp_directory_path() /
             ("stratview_colmap_test_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string string() const { return path.string(); }
  fs::path operator/(const fs::path& p) const { return path / p; }
  fs::path path;
};

// A small model exercising every field: two cameras of different models, images with matched
// and unmatched keypoints, tracks, one rig with a posed second sensor, frames.
Model SampleModel() {
  Model m;
  m.cameras.push_back({1, 2, 640, 480, {500.0, 320.0, 240.0, -0.01}});
  m.cameras.push_back({7, 4, 800, 600, {700.0, 710.0, 400.5, 299.5, 0.01, -0.002, 1e-4, -2e-4}});
  for (std::uint32_t i = 0; i < 3; ++i) {
    Image im;
    im.image_id = 10 + i;
    im.qvec = Eigen::Vector4d(0.9, 0.1 * i, -0.2, 0.3).normalized();
    im.tvec = Eigen::Vector3d(0.1 * i, -1.0, 2.5);
    im.camera_id = i == 2 ? 7 : 1;
    im.name = "dir/image " + std::to_string(i) + ".png";
    for (int k = 0; k < 4; ++k)
      im.points2D.push_back({Eigen::Vector2d(10.25 * k + i, 5.5 * k),
                             k < 2 ? std::uint64_t(100 + k) : kInvalidPoint3DId});
    m.images.push_back(im);
  }
  for (int k = 0; k < 2; ++k) {
    Point3D p;
    p.point3D_id = 100 + k;
    p.xyz = Eigen::Vector3d(0.1, -0.2 * k, 3.0);
    p.rgb[0] = 255;
    p.rgb[1] = static_cast<std::uint8_t>(k);
    p.error = 0.25;
    for (std::uint32_t i = 0; i < 3; ++i)
      p.track.push_back({10 + i, static_cast<std::uint32_t>(k)});
    m.points3D.push_back(p);
  }
  m.has_rigs_and_frames = true;
  Rig rig;
  rig.rig_id = 1;
  rig.ref_sensor = {0, 1};
  rig.sensors.push_back({{0, 7}, true, Eigen::Vector4d(1, 0, 0, 0), Eigen::Vector3d(0.1, 0, 0)});
  m.rigs.push_back(rig);
  for (std::uint32_t f = 0; f < 2; ++f) {
    Frame fr;
    fr.frame_id = f + 1;
    fr.rig_id = 1;
    fr.data.push_back({{0, 1}, 10 + f});
    m.frames.push_back(fr);
  }
  return m;
}

TEST(ColmapModel, BinaryRoundTripIsByteIdentical) {
  const TempDir a("bin_a"), b("bin_b");
  WriteModelBinary(SampleModel(), a.string());
  const Model m = ReadModelBinary(a.string());
  m.Validate();
  WriteModelBinary(m, b.string());
  for (const char* f : {"cameras.bin", "images.bin", "points3D.bin", "rigs.bin", "frames.bin"})
    EXPECT_EQ(Slurp(a / f), Slurp(b / f)) << f;
  EXPECT_EQ(m.images[1].name, "dir/image 1.png");
  EXPECT_EQ(m.images[0].points2D[3].point3D_id, kInvalidPoint3DId);
  EXPECT_TRUE(m.rigs[0].sensors[0].has_pose);
}

TEST(ColmapModel, TextRoundTripIsValueIdentical) {
  const TempDir a("txt_a"), b("txt_b");
  const Model s = SampleModel();
  WriteModelText(s, a.string());
  const Model m = ReadModelText(a.string());
  m.Validate();
  ASSERT_EQ(m.cameras.size(), 2u);
  EXPECT_EQ(m.cameras[1].params, s.cameras[1].params);
  ASSERT_EQ(m.images.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(m.images[i].qvec, s.images[i].qvec);
    EXPECT_EQ(m.images[i].tvec, s.images[i].tvec);
    EXPECT_EQ(m.images[i].name, s.images[i].name);
    ASSERT_EQ(m.images[i].points2D.size(), 4u);
    for (size_t k = 0; k < 4; ++k) {
      EXPECT_EQ(m.images[i].points2D[k].xy, s.images[i].points2D[k].xy);
      EXPECT_EQ(m.images[i].points2D[k].point3D_id, s.images[i].points2D[k].point3D_id);
    }
  }
  EXPECT_EQ(m.points3D[1].xyz, s.points3D[1].xyz);
  EXPECT_EQ(m.points3D[1].track.size(), 3u);
  EXPECT_EQ(m.rigs[0].sensors[0].tvec, s.rigs[0].sensors[0].tvec);
  EXPECT_EQ(m.frames[1].data[0].data_id, 11u);
  WriteModelText(m, b.string());
  for (const char* f : {"cameras.txt", "images.txt", "points3D.txt", "rigs.txt", "frames.txt"})
    EXPECT_EQ(Slurp(a / f), Slurp(b / f)) << f;
}

TEST(ColmapModel, EveryTruncationOfEveryBinaryFileIsAClearError) {
  const TempDir a("trunc");
  WriteModelBinary(SampleModel(), a.string());
  const std::string cams = Slurp(a / "cameras.bin"), imgs = Slurp(a / "images.bin"),
                    pts = Slurp(a / "points3D.bin"), rigs = Slurp(a / "rigs.bin"),
                    frames = Slurp(a / "frames.bin");
  for (size_t n = 0; n < cams.size(); ++n)
    EXPECT_THROW(ParseCamerasBinary(cams.substr(0, n)), std::invalid_argument) << n;
  for (size_t n = 0; n < imgs.size(); ++n)
    EXPECT_THROW(ParseImagesBinary(imgs.substr(0, n)), std::invalid_argument) << n;
  for (size_t n = 0; n < pts.size(); ++n)
    EXPECT_THROW(ParsePoints3DBinary(pts.substr(0, n)), std::invalid_argument) << n;
  for (size_t n = 0; n < rigs.size(); ++n)
    EXPECT_THROW(ParseRigsBinary(rigs.substr(0, n)), std::invalid_argument) << n;
  for (size_t n = 0; n < frames.size(); ++n)
    EXPECT_THROW(ParseFramesBinary(frames.substr(0, n)), std::invalid_argument) << n;
  EXPECT_THROW(ParseCamerasBinary(cams + "x"), std::invalid_argument);  // trailing bytes
}

TEST(ColmapModel, CorruptedCountsAndModelIdsAreClearErrors) {
  const TempDir a("corrupt");
  WriteModelBinary(SampleModel(), a.string());
  std::string cams = Slurp(a / "cameras.bin");
  std::string huge = cams;
  huge[7] = '\x7f';  // num_cameras ≈ 9e18
  EXPECT_THROW(ParseCamerasBinary(huge), std::invalid_argument);
  std::string model = cams;
  model[12] = '\x63';  // model id 99
  try {
    ParseCamerasBinary(model);
    ADD_FAILURE() << "unknown model id accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown model id"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ReadModel((a / "missing").string()), std::invalid_argument);
  fs::remove(a / "points3D.bin");
  EXPECT_THROW(ReadModelBinary(a.string()), std::invalid_argument);
}

TEST(ColmapModel, RandomByteCorruptionNeverCrashes) {
  // A seeded mutation fuzz of every reader (the sanitizer build checks memory safety).
  const TempDir a("fuzz");
  WriteModelBinary(SampleModel(), a.string());
  std::mt19937 rng(7);
  for (const char* f : {"cameras.bin", "images.bin", "points3D.bin", "rigs.bin", "frames.bin"}) {
    const std::string base = Slurp(a / f);
    int parsed = 0, rejected = 0;
    for (int trial = 0; trial < 400; ++trial) {
      std::string s = base;
      const int flips = 1 + static_cast<int>(rng() % 4);
      for (int k = 0; k < flips; ++k) s[rng() % s.size()] = static_cast<char>(rng() & 0xff);
      try {
        const std::string name(f);
        if (name == "cameras.bin")
          ParseCamerasBinary(s);
        else if (name == "images.bin")
          ParseImagesBinary(s);
        else if (name == "points3D.bin")
          ParsePoints3DBinary(s);
        else if (name == "rigs.bin")
          ParseRigsBinary(s);
        else
          ParseFramesBinary(s);
        ++parsed;
      } catch (const std::invalid_argument&) {
        ++rejected;
      }
    }
    EXPECT_EQ(parsed + rejected, 400) << f;
  }
}

TEST(ColmapCamera, UndistortInvertsDistortForEverySupportedModel) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const std::vector<std::pair<int, std::vector<double>>> cams = {
      {0, {500, 320, 240}},
      {1, {500, 520, 320, 240}},
      {2, {500, 320, 240, 0.05}},
      {3, {500, 320, 240, 0.05, -0.01}},
      {4, {500, 510, 320, 240, 0.05, -0.01, 1e-3, -2e-3}},
      {5, {500, 510, 320, 240, 0.05, -0.01, 0.002, -0.001}},
      {6, {500, 510, 320, 240, 0.05, -0.01, 1e-3, -2e-3, 1e-3, 0.01, -0.002, 1e-4}},
      {7, {500, 510, 320, 240, 0.9}},
      {8, {500, 320, 240, 0.05}},
      {9, {500, 320, 240, 0.05, -0.01}},
      {10, {500, 510, 320, 240, 0.05, -0.01, 1e-3, -2e-3, 1e-3, 1e-4, 1e-3, -1e-3}},
      {12, {500, 320, 240, -0.05}},
      {13, {500, 510, 320, 240, -0.05}},
      {14, {500, 320, 240}},
      {15, {500, 510, 320, 240}},
  };
  for (const auto& [model, params] : cams) {
    Camera c{1, model, 640, 480, params};
    for (int k = 0; k < 50; ++k) {
      const Eigen::Vector2d ideal(320 + 250 * U(rng), 240 + 200 * U(rng));
      const Eigen::Vector2d d = c.Distort(ideal);
      EXPECT_LE((c.Undistort(d) - ideal).norm(), 1e-7) << CameraModelName(model);
    }
  }
  Camera bad{1, 17, 640, 480, {640, 480}};
  EXPECT_THROW(bad.Undistort(Eigen::Vector2d(1, 1)), std::invalid_argument);
  Camera wrong{1, 0, 640, 480, {500, 320}};
  EXPECT_THROW(wrong.PinholeIntrinsics(), std::invalid_argument);
}

}  // namespace
}  // namespace stratview::colmap

#include "stratview/colmap/database.h"

namespace stratview::colmap {
namespace {

TEST(ColmapDatabase, PairIdsFollowColmapsConvention) {
  EXPECT_EQ(PairId(1, 2), 2147483647ull + 2);
  EXPECT_EQ(PairId(2, 1), PairId(1, 2));
  for (std::uint32_t a : {1u, 7u, 100000u})
    for (std::uint32_t b : {a, a + 1, a + 12345})
      EXPECT_EQ(ImageIdsFromPairId(PairId(a, b)), std::make_pair(a, b));
}

TEST(ColmapDatabase, MissingOrForeignFilesAreClearErrors) {
  const TempDir d("db");
  EXPECT_THROW(ReadDatabase((d / "none.db").string()), std::invalid_argument);
  std::ofstream((d / "junk.db").string()) << "not an sqlite file, not at all, really not";
  EXPECT_THROW(ReadDatabase((d / "junk.db").string()), std::invalid_argument);
}

}  // namespace
}  // namespace stratview::colmap
