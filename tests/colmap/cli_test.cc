// The stratview CLI, run as a subprocess (path from CMake): help, usage errors, missing input,
// and a full upgrade of a synthetic COLMAP model whose intrinsics are known.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <Eigen/Geometry>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "stratview/colmap/model.h"

namespace stratview::colmap {
namespace {

namespace fs = std::filesystem;

int RunCli(const std::string& args) {
  const std::string cmd = std::string(STRATVIEW_CLI) + " " + args + " > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(StratviewCli, HelpAndUsageErrors) {
  EXPECT_EQ(RunCli("--help"), 0);
  for (const char* c : {"upgrade", "reconstruct", "analyze"})
    EXPECT_EQ(RunCli(std::string(c) + " --help"), 0) << c;
  EXPECT_EQ(RunCli(""), 2);
  EXPECT_EQ(RunCli("frobnicate"), 2);
  EXPECT_EQ(RunCli("upgrade --input_path x"), 2);  // --output_path missing
  EXPECT_EQ(RunCli("upgrade --input_path x --output_path y --bogus 1"), 2);
  EXPECT_EQ(RunCli("upgrade --input_path /nonexistent --output_path /tmp/never"), 1);
  EXPECT_EQ(RunCli("reconstruct --database_path /nonexistent.db --output_path /tmp/never"), 1);
  EXPECT_EQ(RunCli("analyze"), 2);
}

// A PINHOLE model (f = 800, pp (320, 240)) of the points X seen by `views` cameras 6 away from
// the origin, looking at it; image noise σ px.
Model SyntheticModel(const std::vector<Eigen::Vector3d>& X, int views, unsigned seed,
                     double sigma = 0.0) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0.0, 1.0);
  Model m;
  m.cameras.push_back(
      {1, static_cast<int>(CameraModelId::kPinhole), 640, 480, {800, 800, 320, 240}});
  const int n = static_cast<int>(X.size());
  for (int i = 0; i < views; ++i) {
    Eigen::Vector3d C(N(rng), N(rng), N(rng));
    C = C.normalized() * 6.0;
    const Eigen::Vector3d z = (-C + 0.2 * Eigen::Vector3d(N(rng), N(rng), N(rng))).normalized();
    const Eigen::Vector3d x = Eigen::Vector3d(N(rng), N(rng), N(rng)).cross(z).normalized();
    Eigen::Matrix3d R;
    R << x.transpose(), z.cross(x).transpose(), z.transpose();
    Image im;
    im.image_id = 100 + i;
    im.camera_id = 1;
    im.name = "img" + std::to_string(i) + ".png";
    const Eigen::Quaterniond q(R);
    im.qvec = Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
    im.tvec = -R * C;
    for (int p = 0; p < n; ++p) {
      const Eigen::Vector3d c = R * X[p] + im.tvec;
      im.points2D.push_back({Eigen::Vector2d(800 * c.x() / c.z() + 320 + sigma * N(rng),
                                             800 * c.y() / c.z() + 240 + sigma * N(rng)),
                             static_cast<std::uint64_t>(p + 1)});
    }
    m.images.push_back(im);
  }
  for (int p = 0; p < n; ++p) {
    Point3D pt;
    pt.point3D_id = p + 1;
    pt.xyz = X[p];
    for (int i = 0; i < views; ++i)
      pt.track.push_back({static_cast<std::uint32_t>(100 + i), static_cast<std::uint32_t>(p)});
    m.points3D.push_back(pt);
  }
  return m;
}

TEST(StratviewCli, UpgradesASyntheticModelAndWritesAValidModel) {
  // 8 views of 150 points with f = 800, pp (320, 240), PINHOLE, poses around the origin.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<Eigen::Vector3d> X;
  for (int p = 0; p < 150; ++p) X.emplace_back(U(rng), U(rng), U(rng));
  const Model m = SyntheticModel(X, 8, 6);
  const fs::path dir = fs::temp_directory_path() / ("stratview_cli_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  WriteModelBinary(m, (dir / "in").string());
  ASSERT_EQ(RunCli("upgrade --input_path " + (dir / "in").string() + " --output_path " +
                   (dir / "out").string()),
            0);
  const Model out = ReadModel((dir / "out").string());
  out.Validate();
  ASSERT_EQ(out.cameras.size(), 1u);
  // The default camera model is COLMAP's SIMPLE_RADIAL: f, cx, cy, k (no distortion here).
  EXPECT_EQ(out.cameras[0].model_id, static_cast<int>(CameraModelId::kSimpleRadial));
  EXPECT_NEAR(out.cameras[0].params[0], 800.0, 1e-5);
  EXPECT_NEAR(out.cameras[0].params[1], 320.0, 1e-5);
  EXPECT_NEAR(out.cameras[0].params[2], 240.0, 1e-5);
  EXPECT_NEAR(out.cameras[0].params[3], 0.0, 1e-8);
  ASSERT_EQ(RunCli("upgrade --camera_model PINHOLE --input_path " + (dir / "in").string() +
                   " --output_path " + (dir / "pinhole").string()),
            0);
  const Model pinhole = ReadModel((dir / "pinhole").string());
  EXPECT_EQ(pinhole.cameras[0].model_id, static_cast<int>(CameraModelId::kPinhole));
  EXPECT_NEAR(pinhole.cameras[0].params[2], 320.0, 1e-5);
  EXPECT_EQ(RunCli("upgrade --camera_model FISHEYE --input_path " + (dir / "in").string() +
                   " --output_path " + (dir / "never").string()),
            1);
  ASSERT_EQ(out.images.size(), 8u);
  EXPECT_EQ(out.images[3].name, "img3.png");
  EXPECT_EQ(out.images[3].image_id, 103u);
  EXPECT_EQ(out.points3D.size(), 150u);
  EXPECT_EQ(RunCli("analyze --input_path " + (dir / "in").string()), 0);
  fs::remove_all(dir);
}

TEST(StratviewCli, IndexBuildQueryInfo) {
  const fs::path d = fs::temp_directory_path() / "stratview_cli_index";
  fs::remove_all(d);
  fs::create_directories(d / "models");
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> U(0, 500);
  std::vector<std::vector<std::pair<double, double>>> models(6);
  for (size_t m = 0; m < models.size(); ++m) {
    std::ofstream f(d / "models" / ("m" + std::to_string(m) + ".txt"));
    f << "# x y\n";
    for (int i = 0; i < 40; ++i) {
      models[m].push_back({U(rng), U(rng)});
      f << models[m].back().first << " " << models[m].back().second << "\n";
    }
  }
  {
    std::ofstream q(d / "query.txt");  // model 3, rotated, scaled and shifted
    for (const auto& [x, y] : models[3])
      q << 1.1 * (0.9 * x - 0.3 * y) + 20 << " " << 1.1 * (0.3 * x + 0.9 * y) - 10 << "\n";
    std::ofstream c(d / "clutter.txt");
    for (int i = 0; i < 40; ++i) c << U(rng) << " " << U(rng) << "\n";
  }
  const std::string idx = (d / "i.svx").string();
  EXPECT_EQ(RunCli("index build --models " + (d / "models").string() + " --output " + idx +
                   " --level similarity --sigma 0.5"),
            0);
  EXPECT_EQ(RunCli("index info --index " + idx), 0);
  EXPECT_EQ(RunCli("index query --index " + idx + " --points " + (d / "query.txt").string()), 0);
  EXPECT_EQ(RunCli("index query --index " + idx + " --points " + (d / "clutter.txt").string()),
            3);  // nothing accepted
  // Six-point groups (--group 6), reported by info.
  const std::string idx6 = (d / "i6.svx").string();
  EXPECT_EQ(RunCli("index build --models " + (d / "models").string() + " --output " + idx6 +
                   " --level similarity --group 6"),
            0);
  EXPECT_EQ(RunCli("index query --index " + idx6 + " --points " + (d / "query.txt").string()), 0);
  EXPECT_EQ(std::system((std::string(STRATVIEW_CLI) + " index info --index " + idx6 +
                         " | grep -q 'groups of 6 points'")
                            .c_str()),
            0);
  EXPECT_EQ(RunCli("index build --models " + (d / "models").string() + " --output " + idx6 +
                   " --group 4"),
            1);
  EXPECT_EQ(RunCli("index --help"), 0);
  EXPECT_EQ(RunCli("index"), 2);
  EXPECT_EQ(RunCli("index frob"), 2);
  EXPECT_EQ(RunCli("index query --index " + (d / "missing.svx").string() + " --points x"), 1);
  std::ofstream(d / "bad.txt") << "1 2\nnot a number\n";
  EXPECT_EQ(RunCli("index build --models " + (d / "bad.txt").string() + " --output " + idx), 1);
  fs::remove_all(d);
}

// A 640 × 480 PGM of rotated black squares (centre, half side, angle), seen through the
// similarity x ↦ s R(θ) (x − c) + c + t about the image centre c; 2 × 2 supersampling.
void WriteSquaresPgm(const fs::path& path, const std::vector<Eigen::Vector4d>& squares, double s,
                     double th, const Eigen::Vector2d& t) {
  const int w = 640, h = 480;
  const Eigen::Vector2d c(320, 240);
  const Eigen::Matrix2d Ri = Eigen::Rotation2Dd(-th).toRotationMatrix() / s;
  std::string pix(static_cast<size_t>(w * h), '\0');
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int black = 0;
      for (int sy = 0; sy < 2; ++sy)
        for (int sx = 0; sx < 2; ++sx) {
          const Eigen::Vector2d p =
              Ri * (Eigen::Vector2d(x - 0.25 + 0.5 * sx, y - 0.25 + 0.5 * sy) - c - t) + c;
          for (const auto& q : squares) {
            const Eigen::Vector2d d =
                Eigen::Rotation2Dd(-q(3)).toRotationMatrix() * (p - q.head<2>());
            if (std::abs(d.x()) < q(2) && std::abs(d.y()) < q(2)) {
              ++black;
              break;
            }
          }
        }
      pix[static_cast<size_t>(y * w + x)] = static_cast<char>(255 - 255 * black / 4);
    }
  std::ofstream f(path, std::ios::binary);
  f << "P5\n" << w << " " << h << "\n255\n" << pix;
}

TEST(StratviewCli, PlaneIndexFromImagesQueriedWithAnImage) {
  const fs::path d =
      fs::temp_directory_path() / ("stratview_cli_images_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d / "models");
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> X(90, 550), Y(90, 390), S(12, 26), A(0, 1.5);
  std::vector<std::vector<Eigen::Vector4d>> patterns(4);
  for (size_t k = 0; k < patterns.size(); ++k) {
    for (int i = 0; i < 12; ++i) patterns[k].emplace_back(X(rng), Y(rng), S(rng), A(rng));
    WriteSquaresPgm(d / "models" / ("pattern" + std::to_string(k) + ".pgm"), patterns[k], 1.0, 0.0,
                    Eigen::Vector2d::Zero());
  }
  WriteSquaresPgm(d / "query.pgm", patterns[2], 0.9, 0.3, Eigen::Vector2d(12, -8));
  const std::string idx = (d / "images.svx").string();
  EXPECT_EQ(RunCli("index build --models " + (d / "models").string() + " --output " + idx +
                   " --level similarity --sigma 1"),
            0);
  const std::string out = (d / "out.txt").string();
  const int rc = std::system((std::string(STRATVIEW_CLI) + " index query --index " + idx +
                              " --image " + (d / "query.pgm").string() + " > " + out + " 2>&1")
                                 .c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 0);
  std::ifstream in(out);
  std::string line, all;
  while (std::getline(in, line)) all += line + "\n";
  EXPECT_NE(all.find("1 pattern2 score"), std::string::npos) << all;
  EXPECT_EQ(RunCli("index query --index " + idx + " --image " + (d / "missing.png").string()), 1);
  EXPECT_EQ(RunCli("index query --index " + idx + " --image " + out), 2);  // not an image file
  EXPECT_EQ(RunCli("index query --index " + idx + " --image " + (d / "query.pgm").string() +
                   " --points " + out),
            2);
  // Corners only, both sides; an unknown feature kind is a usage error.
  const std::string corners = (d / "corners.svx").string();
  EXPECT_EQ(RunCli("index build --models " + (d / "models").string() + " --output " + corners +
                   " --level similarity --sigma 1 --image_features corners"),
            0);
  EXPECT_EQ(RunCli("index query --index " + corners + " --image " + (d / "query.pgm").string() +
                   " --image_features corners"),
            0);
  EXPECT_EQ(RunCli("index query --index " + corners + " --image " + (d / "query.pgm").string() +
                   " --image_features blobs"),
            2);
  fs::remove_all(d);
}

TEST(StratviewCli, SpaceIndexFromColmapModelsQueriedWithAColmapModel) {
  const fs::path d =
      fs::temp_directory_path() / ("stratview_cli_space_" + std::to_string(::getpid()));
  fs::remove_all(d);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<std::vector<Eigen::Vector3d>> structures(6);
  std::string list;
  for (size_t k = 0; k < structures.size(); ++k) {
    for (int p = 0; p < 40; ++p) structures[k].emplace_back(U(rng), U(rng), U(rng));
    const fs::path dir = d / ("structure" + std::to_string(k));
    WriteModelBinary(SyntheticModel(structures[k], 2, 10 + static_cast<unsigned>(k)), dir.string());
    list += (list.empty() ? "" : ",") + dir.string();
  }
  // The query: structure 3 in another metric frame (rotation, scale 2, shift), three new views,
  // σ = 0.3 px; and an unrelated structure.
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  std::vector<Eigen::Vector3d> moved, other;
  for (const auto& x : structures[3])
    moved.push_back(2.0 * R * x + Eigen::Vector3d(0.3, -0.2, 0.1));
  for (int p = 0; p < 40; ++p) other.emplace_back(U(rng), U(rng), U(rng));
  WriteModelBinary(SyntheticModel(moved, 3, 30, 0.3), (d / "query").string());
  WriteModelBinary(SyntheticModel(other, 3, 31, 0.3), (d / "other").string());
  const std::string idx = (d / "space.svx").string();
  EXPECT_EQ(RunCli("index build --model_path " + list + " --output " + idx +
                   " --level similarity --sigma 0.5"),
            0);
  EXPECT_EQ(RunCli("index info --index " + idx), 0);
  EXPECT_EQ(RunCli("index query --index " + idx + " --model_path " + (d / "query").string()), 0);
  EXPECT_EQ(RunCli("index query --index " + idx + " --model_path " + (d / "other").string()), 3);
  // Usage errors: both model sources, a space index queried with points, plane kind for COLMAP
  // models.
  EXPECT_EQ(RunCli("index build --models x --model_path " + list + " --output " + idx), 2);
  EXPECT_EQ(RunCli("index query --index " + idx + " --points x"), 2);
  EXPECT_EQ(RunCli("index build --model_path " + list + " --kind plane --output " + idx), 2);
  EXPECT_EQ(RunCli("index build --model_path " + (d / "missing").string() + " --output " + idx), 1);
  fs::remove_all(d);
}

}  // namespace
}  // namespace stratview::colmap
