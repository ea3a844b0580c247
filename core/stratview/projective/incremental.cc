#include "stratview/projective/incremental.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <tuple>
#include <limits>
#include <map>
#include <random>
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
  STRATVIEW_CHECK(std::isfinite(outlier_threshold) && outlier_threshold >= 0.0, "outlier_threshold must be ≥ 0");
}

std::vector<Observation> ProjectiveReconstruction::UsableObservations(
    const std::vector<Observation>& obs) const {
  std::vector<Observation> out;
  for (size_t k = 0; k < obs.size(); ++k) {
    const auto& o = obs[k];
    if (o.camera >= 0 && o.camera < static_cast<int>(registered.size()) && registered[o.camera] &&
        o.point >= 0 && o.point < static_cast<int>(triangulated.size()) && triangulated[o.point] &&
        (inlier.size() != obs.size() || inlier[k]))
      out.push_back(o);
  }
  return out;
}

namespace {

Eigen::Vector3d H(const Eigen::Vector2d& x) { return Eigen::Vector3d(x.x(), x.y(), 1.0); }

// RANSAC (fixed seed, so results are reproducible) over minimal samples of a linear fit;
// returns the inlier mask of the best model refitted on its inliers.
template <typename Fit, typename Error>
std::vector<bool> Ransac(int n, int sample, double threshold, int iterations, Fit fit, Error error) {
  std::mt19937 rng(12345);
  std::vector<bool> best;
  int best_count = -1;
  std::vector<int> idx(n);
  for (int i = 0; i < n; ++i) idx[i] = i;
  for (int it = 0; it < iterations; ++it) {
    for (int k = 0; k < sample; ++k) std::swap(idx[k], idx[k + static_cast<int>(rng() % (n - k))]);
    std::vector<int> subset(idx.begin(), idx.begin() + sample);
    std::vector<bool> mask(n, false);
    int count = 0;
    try {
      fit(subset);
      for (int i = 0; i < n; ++i)
        if (error(i) <= threshold) mask[i] = true, ++count;
    } catch (const std::invalid_argument&) {
      continue;  // a degenerate sample
    }
    if (count > best_count) best_count = count, best = mask;
  }
  return best;
}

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
  ProjectiveReconstruction r;
  r.cameras.assign(num_views, Matrix3x4d::Zero());
  r.registered.assign(num_views, false);
  r.points.assign(num_points, Eigen::Vector4d::Zero());
  r.triangulated.assign(num_points, false);

  r.inlier.assign(observations.size(), true);
  std::vector<std::map<int, size_t>> obs_index(num_views);
  for (size_t k = 0; k < observations.size(); ++k) obs_index[observations[k].camera][observations[k].point] = k;
  auto reject = [&](int v, int p) {
    r.inlier[obs_index[v].at(p)] = false;
    seen[v].erase(p);
  };
  Vector3dList x1, x2;
  std::vector<int> ids;
  for (const auto& [p, x] : seen[best_i])
    if (seen[best_j].count(p)) x1.push_back(H(x)), x2.push_back(H(seen[best_j].at(p))), ids.push_back(p);
  Eigen::Matrix3d F = FundamentalEightPoint(x1, x2);
  if (options.outlier_threshold > 0.0 && x1.size() > 8) {
    Eigen::Matrix3d Fs;
    const std::vector<bool> mask = Ransac(
        static_cast<int>(x1.size()), 8, options.outlier_threshold, 500,
        [&](const std::vector<int>& sub) {
          Vector3dList a, b;
          for (int i : sub) a.push_back(x1[i]), b.push_back(x2[i]);
          Fs = FundamentalEightPoint(a, b);
        },
        [&](int i) { return SampsonDistance(Fs, x1[i], x2[i]); });
    Vector3dList a, b;
    for (size_t i = 0; i < mask.size(); ++i) {
      if (mask[i]) {
        a.push_back(x1[i]), b.push_back(x2[i]);
      } else {
        reject(best_i, ids[i]);
        reject(best_j, ids[i]);
      }
    }
    STRATVIEW_CHECK(a.size() >= 8, "the initial pair has fewer than 8 inlier matches");
    F = FundamentalEightPoint(a, b);
  }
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
  auto adjust_once = [&]() {
    std::vector<int> cam_map(num_views, -1), pt_map(num_points, -1);
    Matrix34dList cams;
    Vector4dList pts;
    // The initial view first: bundle adjustment holds the first camera fixed.
    for (int v : r.order) cam_map[v] = static_cast<int>(cams.size()), cams.push_back(r.cameras[v]);
    std::vector<Observation> obs;
    for (size_t k = 0; k < observations.size(); ++k) {
      const auto& o = observations[k];
      if (!r.inlier[k] || !r.registered[o.camera] || !r.triangulated[o.point]) continue;
      if (pt_map[o.point] < 0) pt_map[o.point] = static_cast<int>(pts.size()), pts.push_back(r.points[o.point]);
      obs.push_back({cam_map[o.camera], pt_map[o.point], o.x});
    }
    if (obs.empty()) return 0;
    BundleAdjustmentOptions bo;
    bo.max_iterations = options.max_iterations;
    bo.huber_delta = 0.5 * options.outlier_threshold;
    const BundleAdjustmentResult b = BundleAdjustProjective(cams, pts, obs, bo);
    for (int v = 0; v < num_views; ++v)
      if (cam_map[v] >= 0) r.cameras[v] = b.cameras[cam_map[v]];
    for (int p = 0; p < num_points; ++p)
      if (pt_map[p] >= 0) r.points[p] = b.points[pt_map[p]];
    r.rms = b.final_rms;
    if (!(options.outlier_threshold > 0.0)) return 0;
    // Outliers: drop them, untriangulate tracks left with < 2 registered inlier views.
    int dropped = 0;
    std::vector<int> support(num_points, 0);
    for (size_t k = 0; k < observations.size(); ++k) {
      const auto& o = observations[k];
      if (!r.inlier[k] || !r.registered[o.camera] || !r.triangulated[o.point]) continue;
      const Eigen::Vector3d x = r.cameras[o.camera] * r.points[o.point];
      const double e = std::abs(x.z()) > 0.0 ? (x.hnormalized() - o.x).norm() : std::numeric_limits<double>::infinity();
      if (!(e <= options.outlier_threshold)) {
        r.inlier[k] = false;
        seen[o.camera].erase(o.point);
        ++dropped;
      } else {
        ++support[o.point];
      }
    }
    for (int p = 0; p < num_points; ++p)
      if (r.triangulated[p] && support[p] < 2) r.triangulated[p] = false, r.points[p].setZero();
    return dropped;
  };
  auto adjust = [&]() {
    for (int round = 0; round < 4; ++round)
      if (adjust_once() == 0) break;
    if (options.outlier_threshold > 0.0) {  // final RMS over the inliers, without the Huber loss
      double s = 0.0;
      int m = 0;
      for (size_t k = 0; k < observations.size(); ++k) {
        const auto& o = observations[k];
        if (!r.inlier[k] || !r.registered[o.camera] || !r.triangulated[o.point]) continue;
        s += ((r.cameras[o.camera] * r.points[o.point]).hnormalized() - o.x).squaredNorm();
        ++m;
      }
      r.rms = m ? std::sqrt(s / m) : 0.0;
    }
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
    std::vector<int> pids;
    for (const auto& [p, xp] : seen[next])
      if (r.triangulated[p]) X.push_back(r.points[p]), x.push_back(H(xp)), pids.push_back(p);
    try {
      if (options.outlier_threshold > 0.0 && X.size() > 6) {
        Matrix3x4d Ps;
        const std::vector<bool> mask = Ransac(
            static_cast<int>(X.size()), 6, options.outlier_threshold, 300,
            [&](const std::vector<int>& sub) {
              Vector4dList A;
              Vector3dList b;
              for (int i : sub) A.push_back(X[i]), b.push_back(x[i]);
              Ps = ResectCamera(A, b);
            },
            [&](int i) {
              const Eigen::Vector3d y = Ps * X[i];
              return std::abs(y.z()) > 0.0 ? (y.hnormalized() - x[i].hnormalized()).norm()
                                           : std::numeric_limits<double>::infinity();
            });
        Vector4dList A;
        Vector3dList b;
        for (size_t i = 0; i < mask.size(); ++i) {
          if (mask[i]) A.push_back(X[i]), b.push_back(x[i]);
          else reject(next, pids[i]);
        }
        STRATVIEW_CHECK(static_cast<int>(A.size()) >= options.min_resection_points,
                        "fewer than " << options.min_resection_points << " inliers for the resection");
        X = A;
        x = b;
      }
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
  if (options.outlier_threshold > 0.0) {
    // Tracks with rejections may have been captured by the mismatch itself: re-triangulate them
    // robustly (the two-view triangulation, over all pairs of the track's registered views,
    // that most observations agree with) and reset their inlier flags.
    std::vector<std::vector<size_t>> track(num_points);
    for (size_t k = 0; k < observations.size(); ++k)
      if (r.registered[observations[k].camera]) track[observations[k].point].push_back(k);
    for (int p = 0; p < num_points; ++p) {
      bool any_rejected = false;
      for (size_t k : track[p]) any_rejected |= !r.inlier[k];
      if (!any_rejected || track[p].size() < 3) continue;
      int best_count = -1;
      Eigen::Vector4d best_X = Eigen::Vector4d::Zero();
      for (size_t a = 0; a < track[p].size(); ++a)
        for (size_t b = a + 1; b < track[p].size(); ++b) {
          const auto& oa = observations[track[p][a]];
          const auto& ob = observations[track[p][b]];
          Eigen::Vector4d X;
          try {
            X = TriangulatePointUnchecked({r.cameras[oa.camera], r.cameras[ob.camera]}, {H(oa.x), H(ob.x)});
          } catch (const std::invalid_argument&) {
            continue;
          }
          int count = 0;
          for (size_t k : track[p]) {
            const Eigen::Vector3d y = r.cameras[observations[k].camera] * X;
            if (std::abs(y.z()) > 0.0 && (y.hnormalized() - observations[k].x).norm() <= options.outlier_threshold) ++count;
          }
          if (count > best_count) best_count = count, best_X = X;
        }
      if (best_count < 2) continue;
      for (size_t k : track[p]) {
        const auto& o = observations[k];
        const Eigen::Vector3d y = r.cameras[o.camera] * best_X;
        const bool in = std::abs(y.z()) > 0.0 && (y.hnormalized() - o.x).norm() <= options.outlier_threshold;
        r.inlier[k] = in;
        if (in) seen[o.camera][o.point] = o.x;
        else seen[o.camera].erase(o.point);
      }
      r.points[p] = best_X;
      r.triangulated[p] = true;
    }
    adjust();
    // Early rejections were judged on a weaker reconstruction: re-admit every observation that
    // now reprojects within the threshold (re-triangulating tracks that lost support), adjust.
    for (int round = 0; round < 2; ++round) {
      int readmitted = 0;
      for (size_t k = 0; k < observations.size(); ++k) {
        const auto& o = observations[k];
        if (r.inlier[k] || !r.registered[o.camera]) continue;
        if (!r.triangulated[o.point]) continue;
        const Eigen::Vector3d y = r.cameras[o.camera] * r.points[o.point];
        if (std::abs(y.z()) > 0.0 && (y.hnormalized() - o.x).norm() <= options.outlier_threshold) {
          r.inlier[k] = true;
          seen[o.camera][o.point] = o.x;
          ++readmitted;
        }
      }
      triangulate_new();
      if (readmitted == 0) break;
      adjust();
    }
  }
  r.status = failures.str().empty() ? "ok" : "not registered:" + failures.str();
  return r;
}

}  // namespace stratview
