// Real data: the VGG multi-view sets (../shared/data/vgg). F's from the given cameras and from
// the given matches (normalised 8-point), three-view and N-view recovery, reprojection.
#include "stratview/io/vgg.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "stratview/base/homogeneous.h"
#include "stratview/base/random.h"
#include "stratview/camera/camera.h"
#include "stratview/metric/self_calibration.h"
#include "stratview/metric/upgrade.h"
#include "stratview/projective/bundle_adjustment.h"
#include "stratview/projective/fundamental_estimation.h"
#include "stratview/projective/multi_view.h"
#include "stratview/projective/reconstruction.h"
#include "testing/matchers.h"
#include "testing/scale.h"
#include "testing/shared_data.h"

namespace stratview {
namespace {

// Correspondences between views a and b from the nview tracks.
void Matches(const VggDataset& d, int a, int b, Vector3dList* xa, Vector3dList* xb) {
  for (const auto& t : d.tracks) {
    if (t[a] >= 0 && t[b] >= 0) {
      xa->push_back(Homogenize(d.corners[a][t[a]]));
      xb->push_back(Homogenize(d.corners[b][t[b]]));
    }
  }
}

// RMS reprojection error (pixels) of the tracks seen in all given views, triangulating with the
// given cameras from all of them.
double RmsReprojection(const VggDataset& d, const Matrix34dList& P, const std::vector<int>& views,
                       int* count) {
  double sum = 0.0;
  *count = 0;
  for (const auto& t : d.tracks) {
    Matrix34dList Ps;
    Vector3dList xs;
    for (int v : views)
      if (t[v] >= 0) {
        Ps.push_back(P[v]);
        xs.push_back(Homogenize(d.corners[v][t[v]]));
      }
    if (Ps.size() < 2) continue;
    // Optimal (reprojection-error) triangulation, so the RMS does not depend on the frame.
    const Eigen::Vector4d X = TriangulatePointRefined(Ps, xs);
    const double e = ReprojectionError(Ps, xs, X);
    sum += e * e * static_cast<double>(Ps.size());
    *count += static_cast<int>(Ps.size());
  }
  return std::sqrt(sum / *count);
}

void CheckThreeView(const std::string& name) {
  STRATVIEW_REQUIRE_SHARED_DATA("vgg/" + name);
  const VggDataset d = LoadVggDataset(shared_path);
  ASSERT_GE(d.cameras.size(), 3u);
  ASSERT_EQ(d.tracks.size(), d.points.size());
  // F's from the given cameras: the recovered triplet reproduces them and is one projective
  // transformation away from the VGG cameras.
  const Eigen::Matrix3d F12 = FundamentalFromProjections(d.cameras[0], d.cameras[1]);
  const Eigen::Matrix3d F13 = FundamentalFromProjections(d.cameras[0], d.cameras[2]);
  const Eigen::Matrix3d F23 = FundamentalFromProjections(d.cameras[1], d.cameras[2]);
  const ThreeViewReconstruction r = ThreeViewFromFundamentals(F12, F13, F23);
  EXPECT_LE(r.trifocal_residual.maxCoeff(), 1e-9);
  EXPECT_UP_TO_SCALE(FundamentalFromProjections(r.P1, r.P2), F12, 1e-8);
  EXPECT_UP_TO_SCALE(FundamentalFromProjections(r.P1, r.P3), F13, 1e-8);
  EXPECT_UP_TO_SCALE(FundamentalFromProjections(r.P2, r.P3), F23, 1e-8);
  const PairTransform g = TransformBetweenCameraPairs(d.cameras[0], d.cameras[1], r.P1, r.P2);
  EXPECT_UP_TO_SCALE(d.cameras[2] * g.G, r.P3, 1e-6);
  // The given structure through the given cameras.
  double sum = 0.0;
  int n_p3d = 0;
  for (size_t p = 0; p < d.points.size(); ++p)
    for (int v = 0; v < 3; ++v)
      if (d.tracks[p][v] >= 0) {
        const Eigen::Vector2d e =
            (d.cameras[v] * d.points[p].homogeneous()).hnormalized() - d.corners[v][d.tracks[p][v]];
        sum += e.squaredNorm();
        ++n_p3d;
      }
  std::cout << "[vgg " << name << "] p3d through the VGG cameras: RMS " << std::sqrt(sum / n_p3d)
            << " px over " << n_p3d << " observations\n";
  int n_vgg = 0, n_rec = 0;
  const double rms_vgg = RmsReprojection(d, d.cameras, {0, 1, 2}, &n_vgg);
  const double rms_rec = RmsReprojection(d, {r.P1, r.P2, r.P3}, {0, 1, 2}, &n_rec);
  std::cout << "[vgg " << name << "] F from P: RMS reprojection VGG cameras " << rms_vgg
            << " px, recovered cameras " << rms_rec << " px over " << n_rec << " observations\n";
  EXPECT_NEAR(rms_rec, rms_vgg, 1e-3);

  // F's from the point matches (normalised 8-point): a projective reconstruction of the data.
  Vector3dList a, b;
  Matches(d, 0, 1, &a, &b);
  const Eigen::Matrix3d G12 = FundamentalEightPoint(a, b);
  a.clear(), b.clear();
  Matches(d, 0, 2, &a, &b);
  const Eigen::Matrix3d G13 = FundamentalEightPoint(a, b);
  a.clear(), b.clear();
  Matches(d, 1, 2, &a, &b);
  const Eigen::Matrix3d G23 = FundamentalEightPoint(a, b);
  const ThreeViewReconstruction s = ThreeViewFromFundamentals(G12, G13, G23);
  int n_est = 0;
  const double rms_est = RmsReprojection(d, {s.P1, s.P2, s.P3}, {0, 1, 2}, &n_est);
  std::cout << "[vgg " << name << "] F from matches (8-point): trifocal residual "
            << s.trifocal_residual.maxCoeff() << ", F23 fit " << s.f23_residual
            << ", RMS reprojection " << rms_est << " px over " << n_est << " observations\n";
  // Projective bundle adjustment (Ceres) of that reconstruction over all tracks.
  Vector4dList X;
  std::vector<Observation> obs;
  for (const auto& t : d.tracks) {
    Matrix34dList Ps;
    Vector3dList xs;
    std::vector<int> vs;
    for (int v = 0; v < 3; ++v)
      if (t[v] >= 0) {
        Ps.push_back(v == 0 ? s.P1 : v == 1 ? s.P2 : s.P3);
        xs.push_back(Homogenize(d.corners[v][t[v]]));
        vs.push_back(v);
      }
    if (Ps.size() < 2) continue;
    X.push_back(TriangulatePoint(Ps, xs));
    for (size_t k = 0; k < vs.size(); ++k)
      obs.push_back({vs[k], static_cast<int>(X.size()) - 1, xs[k].hnormalized()});
  }
  const BundleAdjustmentResult ba = BundleAdjustProjective({s.P1, s.P2, s.P3}, X, obs);
  std::cout << "[vgg " << name << "] after projective bundle adjustment: RMS " << ba.initial_rms
            << " → " << ba.final_rms << " px (" << ba.iterations << " iterations, " << obs.size()
            << " observations)\n";
  EXPECT_LT(ba.final_rms, ba.initial_rms);
  // The given structure through the given cameras is a (noisy) solution of the same problem; a
  // projective BA must reach at least that level (it has more freedom than the metric one).
  EXPECT_LE(ba.final_rms, rms_vgg * 1.01);
}

TEST(VggRealData, MertonCollegeOneThreeViews) { CheckThreeView("Merton-College-I"); }
TEST(VggRealData, MertonCollegeTwoThreeViews) { CheckThreeView("Merton-College-II"); }

TEST(VggRealData, CorridorElevenViewsAlongAChain) {
  STRATVIEW_REQUIRE_SHARED_DATA("vgg/Corridor");
  const VggDataset d = LoadVggDataset(shared_path);
  const int n = static_cast<int>(d.cameras.size());
  ASSERT_EQ(n, 11);
  FundamentalGraph F;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < std::min(n, i + 3); ++j)
      F[{i, j}] = FundamentalFromProjections(d.cameras[i], d.cameras[j]);
  const Matrix34dList P = CamerasFromFundamentalGraph(F, n);
  for (const auto& [key, f] : F)
    EXPECT_UP_TO_SCALE(FundamentalFromProjections(P[key.first], P[key.second]), f, 1e-7);
  std::vector<int> all(n);
  for (int i = 0; i < n; ++i) all[i] = i;
  int c1 = 0, c2 = 0;
  const double rms_vgg = RmsReprojection(d, d.cameras, all, &c1);
  const double rms_rec = RmsReprojection(d, P, all, &c2);
  // How far the chain drifts from one projective transformation of the VGG cameras.
  const PairTransform g = TransformBetweenCameraPairs(d.cameras[0], d.cameras[1], P[0], P[1]);
  double drift = 0.0;
  for (int i = 2; i < n; ++i)
    drift = std::max(drift, RelativeErrorUpToScale(d.cameras[i] * g.G, P[i]));
  std::cout << "[vgg Corridor] 11-view chain from F(P): RMS reprojection VGG " << rms_vgg
            << " px, recovered " << rms_rec << " px over " << c2
            << " observations; max camera drift from VGG·G " << drift << "\n";
  EXPECT_LE(drift, 1e-9);
  // Same projective geometry, so the same optimal (non-linear) triangulation error.
  EXPECT_NEAR(rms_rec, rms_vgg, 1e-3);
}

TEST(VggRealData, LoaderRejectsMissingDirectories) {
  EXPECT_THROW(LoadVggDataset("/nonexistent/stratview"), std::invalid_argument);
}

TEST(VggLoader, ReadsNumbersAsWrittenAndNamesMalformedOnes) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("stratview_vgg_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto write_camera = [&](const std::string& row0) {
    std::ofstream(dir / "000.P") << row0 << "\n0 1 0 0\n0 0 1 0\n";
  };
  write_camera("+1.5 -2e-3 0 7");
  const VggDataset d = LoadVggDataset(dir.string());
  ASSERT_EQ(d.cameras.size(), 1u);
  EXPECT_EQ(d.cameras[0](0, 0), 1.5);
  EXPECT_EQ(d.cameras[0](0, 1), -2e-3);
  EXPECT_EQ(d.cameras[0](0, 3), 7.0);
  for (const std::string bad : {"1.5x", "1e999", "+", "+-1", "--2", "0x1p3"}) {
    write_camera(bad + " 0 0 0");
    try {
      LoadVggDataset(dir.string());
      ADD_FAILURE() << "'" << bad << "' was read";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("malformed number '" + bad + "'"), std::string::npos)
          << e.what();
    }
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace stratview

namespace stratview {
namespace {

// Issue 4: the whole constant-intrinsics ladder on real data, from the VGG cameras moved to a
// random projective frame, the VGG tracks (nview-corners) and p3d. Square pixels and zero skew
// are assumed; nothing else (no principal point, no image size). The VGG cameras' own
// intrinsics differ by a few percent between views, so they are a reference, not a truth.
// Merton I/II: the upgrade must be "ok", cost little over the projective fit, and give f within
// 5 % of the VGG mean. Corridor (forward motion, rotations ≤ 8°): it must be reported
// near-critical, never "ok".
TEST(VggRealData, ConstantIntrinsicsLadderWithMetricBundleAdjustment) {
  // The sanitizer build (memory checks, -O0) runs the smallest set only; Release runs all three.
  const std::vector<std::string> sets =
      testing::kSanitizerBuild
          ? std::vector<std::string>{"Merton-College-II"}
          : std::vector<std::string>{"Merton-College-I", "Merton-College-II", "Corridor"};
  for (const std::string& name : sets) {
    STRATVIEW_REQUIRE_SHARED_DATA("vgg/" + name);
    const VggDataset d = LoadVggDataset(shared_path);
    double f = 0.0;
    for (const auto& P : d.cameras) f += DecomposeCamera(P).A(0, 0) / d.cameras.size();
    Random rng(3);
    const Eigen::Matrix4d G = rng.SpaceHomography();
    Matrix34dList Q;
    for (const auto& P : d.cameras) Q.push_back(P * G);
    Vector4dList X;
    for (const auto& p : d.points) X.push_back(G.inverse() * p.homogeneous());
    std::vector<Observation> obs;
    for (size_t p = 0; p < d.tracks.size(); ++p)
      for (size_t v = 0; v < d.tracks[p].size(); ++v)
        if (d.tracks[p][v] >= 0)
          obs.push_back({static_cast<int>(v), static_cast<int>(p), d.corners[v][d.tracks[p][v]]});
    SelfCalibrationOptions o;
    o.calibration.square_pixels = true;
    o.bundle.square_pixels = true;
    o.modulus.num_starts = testing::Trials(1000);  // fewer starts under the sanitizers
    const SelfCalibrationResult r = SelfCalibrate(Q, X, obs, o);
    std::cout << "[vgg " << name << "] " << r.status
              << (r.critical_motion.empty() ? "" : " (" + r.critical_motion + ")")
              << ": f = " << (r.A.empty() ? 0.0 : r.A[0](0, 0)) << " (VGG mean " << f
              << "), principal point (" << (r.A.empty() ? 0.0 : r.A[0](0, 2)) << ", "
              << (r.A.empty() ? 0.0 : r.A[0](1, 2)) << "), RMS projective BA " << r.projective_rms
              << " px, metric BA " << r.metric_rms << " px, focal 1σ "
              << 100.0 * r.focal_uncertainty << " %\n";
    if (name == "Corridor") {
      EXPECT_EQ(r.status, SelfCalibrationStatus::kNearCritical) << r.Report();
      EXPECT_FALSE(r.unobservable.empty());
      continue;
    }
    ASSERT_EQ(r.status, SelfCalibrationStatus::kOk) << r.Report();
    EXPECT_LE(r.metric_rms, 1.15 * r.projective_rms);
    EXPECT_NEAR(r.A[0](0, 0), f, 0.05 * f);
  }
}

}  // namespace
}  // namespace stratview

namespace stratview {
namespace {

TEST(VggRealData, LinesLoadAndReprojectOntoTheirImageSegments) {
  for (const char* name : {"Merton-College-I", "Corridor"}) {
    STRATVIEW_REQUIRE_SHARED_DATA(std::string("vgg/") + name);
    const VggDataset d = LoadVggDataset(shared_path);
    ASSERT_FALSE(d.line_tracks.empty()) << name;
    ASSERT_EQ(d.line_tracks.size(), d.segments3d.size()) << name;
    std::vector<double> dist;
    for (size_t l = 0; l < d.line_tracks.size(); ++l)
      for (size_t v = 0; v < d.cameras.size(); ++v) {
        const int k = d.line_tracks[l][v];
        if (k < 0) continue;
        const Eigen::Vector4d s = d.lines[v][static_cast<size_t>(k)];
        const Eigen::Vector3d line =
            Eigen::Vector3d(s(0), s(1), 1).cross(Eigen::Vector3d(s(2), s(3), 1));
        for (const auto& X : {d.segments3d[l].first, d.segments3d[l].second}) {
          const Eigen::Vector3d x = d.cameras[v] * X.homogeneous();
          dist.push_back(std::abs(line.dot(x / x(2))) / line.head<2>().norm());
        }
      }
    std::sort(dist.begin(), dist.end());
    const double median = dist[dist.size() / 2];
    std::cout << name << ": " << d.segments3d.size()
              << " 3D lines, median distance of projected l3d endpoints to "
              << "their image lines " << median << " px\n";
    EXPECT_LE(median, 1.0) << name;
  }
}

}  // namespace
}  // namespace stratview
