#include "stratview/projective/incremental.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <tuple>
#include <map>
#include <sstream>

#include "stratview/base/check.h"
#include "stratview/projective/fundamental_estimation.h"
#include "stratview/projective/multi_view.h"
#include "stratview/projective/plane_homography.h"
#include "stratview/projective/reconstruction.h"
#include "stratview/projective/two_view.h"

namespace stratview {

void IncrementalOptions::Check() const {
  STRATVIEW_CHECK(min_resection_points >= 6, "min_resection_points must be ≥ 6");
  STRATVIEW_CHECK(min_initial_matches >= 8, "min_initial_matches must be ≥ 8");
  STRATVIEW_CHECK(max_iterations > 0, "max_iterations must be positive");
}

std::vector<Observation> ProjectiveReconstruction::UsableObservations(
    const std::vector<Observation>& obs) const {
  std::vector<Observation> out;
  for (const auto& o : obs)
    if (o.camera >= 0 && o.camera < static_cast<int>(registered.size()) && registered[o.camera] &&
        o.point >= 0 && o.point < static_cast<int>(triangulated.size()) && triangulated[o.point])
      out.push_back(o);
  return out;
}

namespace {

Eigen::Vector3d H(const Eigen::Vector2d& x) { return Eigen::Vector3d(x.x(), x.y(), 1.0); }

}  // namespace

ProjectiveReconstruction ReconstructProjective(int num_views,
                                               const std::vector<Observation>& observations,
                                               const IncrementalOptions& options) {
  options.Check();
  STRATVIEW_CHECK(num_views >= 2, "at least two views are needed, got " << num_views);
  int num_points = 0;
  for (const auto& o : observations) {
    STRATVIEW_CHECK(o.camera >= 0 && o.camera < num_views,
                    "observation camera index " << o.camera << " out of range [0, " << num_views << ")");
    STRATVIEW_CHECK(o.point >= 0, "negative point index " << o.point);
    CheckFinite(o.x, "observation");
    num_points = std::max(num_points, o.point + 1);
  }
  // seen[v][p] = x
  std::vector<std::map<int, Eigen::Vector2d>> seen(num_views);
  for (const auto& o : observations) {
    STRATVIEW_CHECK(!seen[o.camera].count(o.point),
                    "point " << o.point << " is observed twice in view " << o.camera);
    seen[o.camera][o.point] = o.x;
  }
  // Initial pair: among the pairs sharing at least half as many tracks as the best-connected
  // pair, the one with the most parallax — the largest RMS residual of a homography fit
  // relative to the Sampson residual of the 8-point F (a pair related by a homography, e.g. a
  // short baseline, gives a poorly conditioned realization).
  std::vector<std::tuple<int, int, int>> pairs;  // (shared, i, j)
  int most = 0;
  for (int i = 0; i < num_views; ++i)
    for (int j = i + 1; j < num_views; ++j) {
      int n = 0;
      for (const auto& [p, x] : seen[i]) n += seen[j].count(p) ? 1 : 0;
      pairs.emplace_back(n, i, j);
      most = std::max(most, n);
    }
  STRATVIEW_CHECK(most >= options.min_initial_matches,
                  "no pair of views shares " << options.min_initial_matches
                                             << " tracks (best: " << most << ")");
  int best_i = -1, best_j = -1;
  double best_score = -1.0;
  for (const auto& [n, i, j] : pairs) {
    if (n < std::max(options.min_initial_matches, most / 2)) continue;
    Vector3dList a, b;
    for (const auto& [p, x] : seen[i])
      if (seen[j].count(p)) a.push_back(H(x)), b.push_back(H(seen[j].at(p)));
    double score = 0.0;
    try {
      const Eigen::Matrix3d Fij = FundamentalEightPoint(a, b);
      double sf = 0.0;
      for (size_t k = 0; k < a.size(); ++k) sf += std::pow(SampsonDistance(Fij, a[k], b[k]), 2);
      const double hr = HomographyTransferRms(EstimateHomography(a, b), a, b);
      score = hr / (std::sqrt(sf / a.size()) + 1e-9 * (1.0 + hr));
    } catch (const std::invalid_argument&) {
      continue;
    }
    if (score > best_score) best_score = score, best_i = i, best_j = j;
  }
  STRATVIEW_CHECK(best_i >= 0, "no pair of views gives a non-degenerate fundamental matrix");
  const int best_n = most;
  (void)best_n;
  ProjectiveReconstruction r;
  r.cameras.assign(num_views, Matrix3x4d::Zero());
  r.registered.assign(num_views, false);
  r.points.assign(num_points, Eigen::Vector4d::Zero());
  r.triangulated.assign(num_points, false);

  Vector3dList x1, x2;
  for (const auto& [p, x] : seen[best_i])
    if (seen[best_j].count(p)) x1.push_back(H(x)), x2.push_back(H(seen[best_j].at(p)));
  const Eigen::Matrix3d F = FundamentalEightPoint(x1, x2);
  const CameraPair pair = CamerasFromFundamental(F);
  r.cameras[best_i] = pair.P1;
  r.cameras[best_j] = pair.P2;
  r.registered[best_i] = r.registered[best_j] = true;
  r.order = {best_i, best_j};

  auto triangulate_new = [&]() {
    for (int p = 0; p < num_points; ++p) {
      if (r.triangulated[p]) continue;
      Matrix34dList Ps;
      Vector3dList xs;
      for (int v = 0; v < num_views; ++v)
        if (r.registered[v] && seen[v].count(p)) Ps.push_back(r.cameras[v]), xs.push_back(H(seen[v].at(p)));
      if (Ps.size() < 2) continue;
      Eigen::Vector4d X;
      try {
        X = TriangulatePointUnchecked(Ps, xs);
      } catch (const std::invalid_argument&) {
        continue;  // e.g. a track along the baseline: retried when another view sees it
      }
      if (!X.allFinite() || X.norm() == 0.0) continue;
      r.points[p] = X;
      r.triangulated[p] = true;
    }
  };
  auto adjust = [&]() {
    std::vector<int> cam_map(num_views, -1), pt_map(num_points, -1);
    Matrix34dList cams;
    Vector4dList pts;
    // The initial view first: bundle adjustment holds the first camera fixed.
    for (int v : r.order) cam_map[v] = static_cast<int>(cams.size()), cams.push_back(r.cameras[v]);
    std::vector<Observation> obs;
    for (const auto& o : observations) {
      if (!r.registered[o.camera] || !r.triangulated[o.point]) continue;
      if (pt_map[o.point] < 0) pt_map[o.point] = static_cast<int>(pts.size()), pts.push_back(r.points[o.point]);
      obs.push_back({cam_map[o.camera], pt_map[o.point], o.x});
    }
    BundleAdjustmentOptions bo;
    bo.max_iterations = options.max_iterations;
    const BundleAdjustmentResult b = BundleAdjustProjective(cams, pts, obs, bo);
    for (int v = 0; v < num_views; ++v)
      if (cam_map[v] >= 0) r.cameras[v] = b.cameras[cam_map[v]];
    for (int p = 0; p < num_points; ++p)
      if (pt_map[p] >= 0) r.points[p] = b.points[pt_map[p]];
    r.rms = b.final_rms;
  };
  triangulate_new();
  std::ostringstream failures;
  std::vector<bool> failed(num_views, false);
  while (true) {
    int next = -1, next_n = -1;
    for (int v = 0; v < num_views; ++v) {
      if (r.registered[v] || failed[v]) continue;
      int n = 0;
      for (const auto& [p, x] : seen[v]) n += r.triangulated[p] ? 1 : 0;
      if (n > next_n) next = v, next_n = n;
    }
    if (next < 0) break;
    if (next_n < options.min_resection_points) {
      for (int v = 0; v < num_views; ++v)
        if (!r.registered[v] && !failed[v]) failures << " view " << v << " (too few triangulated tracks)";
      break;
    }
    Vector4dList X;
    Vector3dList x;
    for (const auto& [p, xp] : seen[next])
      if (r.triangulated[p]) X.push_back(r.points[p]), x.push_back(H(xp));
    try {
      r.cameras[next] = ResectCamera(X, x);
    } catch (const std::invalid_argument& e) {
      failures << " view " << next << " (" << e.what() << ")";
      failed[next] = true;  // never retried
      continue;
    }
    r.registered[next] = true;
    r.order.push_back(next);
    triangulate_new();
    if (options.bundle_adjust_each_view) adjust();
  }
  adjust();
  r.status = failures.str().empty() ? "ok" : "not registered:" + failures.str();
  return r;
}

}  // namespace stratview
