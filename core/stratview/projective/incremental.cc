#include "stratview/projective/incremental.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <tuple>

#include "stratview/base/check.h"
#include "stratview/base/ransac.h"
#include "stratview/projective/fundamental_estimation.h"
#include "stratview/projective/multi_view.h"
#include "stratview/projective/plane_homography.h"
#include "stratview/projective/reconstruction.h"
#include "stratview/projective/two_view.h"

namespace stratview {

void IncrementalOptions::Check() const {
  STRATVIEW_CHECK(min_resection_points >= 6, "min_resection_points must be ≥ 6");
  STRATVIEW_CHECK(min_inlier_ratio >= 0.0 && min_inlier_ratio < 1.0,
                  "min_inlier_ratio must be in [0, 1)");
  STRATVIEW_CHECK(min_registration_inliers >= 0, "min_registration_inliers must be ≥ 0");
  STRATVIEW_CHECK(min_initial_matches >= 8, "min_initial_matches must be ≥ 8");
  STRATVIEW_CHECK(max_iterations > 0, "max_iterations must be positive");
  STRATVIEW_CHECK(std::isfinite(outlier_threshold) && outlier_threshold >= 0.0,
                  "outlier_threshold must be ≥ 0");
  STRATVIEW_CHECK(local_ba_views >= 0, "local_ba_views must be ≥ 0");
  STRATVIEW_CHECK(local_ba_iterations > 0, "local_ba_iterations must be positive");
  STRATVIEW_CHECK(global_ba_ratio > 1.0, "global_ba_ratio must be > 1");
  STRATVIEW_CHECK(
      growth_function_tolerance > 0.0 && function_tolerance > 0.0 && final_function_tolerance > 0.0,
      "function tolerances must be positive");
  STRATVIEW_CHECK(ransac_confidence > 0.0 && ransac_confidence < 1.0,
                  "ransac_confidence must be in (0, 1)");
  STRATVIEW_CHECK(ransac_min_iterations >= 1 && ransac_max_iterations >= ransac_min_iterations,
                  "need 1 ≤ ransac_min_iterations ≤ ransac_max_iterations");
  STRATVIEW_CHECK(ransac_local_optimization >= 0, "ransac_local_optimization must be ≥ 0");
  STRATVIEW_CHECK(max_initial_pair_candidates >= 1, "max_initial_pair_candidates must be ≥ 1");
  STRATVIEW_CHECK(stratum.upgrade_after_views >= 0, "stratum.upgrade_after_views must be ≥ 0");
  STRATVIEW_CHECK(!stratum.Active() || (stratum.upgrade && stratum.resect && stratum.adjust),
                  "stratum: upgrade_after_views > 0 needs the upgrade, resect and adjust hooks");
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

// Views up to which the adjustments while growing stop at growth_function_tolerance
// (IncrementalMapper::GrowthTolerance).
constexpr double kGrowthReferenceViews = 30.0;

Eigen::Vector3d H(const Eigen::Vector2d& x) { return Eigen::Vector3d(x.x(), x.y(), 1.0); }

// Reprojection error of a homogeneous point (∞ when it projects to infinity).
double ReprojectionError(const Matrix3x4d& P, const Eigen::Vector4d& X, const Eigen::Vector2d& x) {
  const Eigen::Vector3d y = P * X;
  return std::abs(y.z()) > 0.0 ? (y.hnormalized() - x).norm()
                               : std::numeric_limits<double>::infinity();
}

// Adaptive LO-RANSAC (base/ransac.h) over minimal samples of a linear fit with one model per
// sample (also called with a best model's inliers): fit returns false for a degenerate sample.
// Returns the best inlier mask (empty: no model).
template <typename Fit, typename Error>
std::vector<bool> Ransac(int n, int sample, double threshold, const IncrementalOptions& o, Fit fit,
                         Error error) {
  RansacSettings s;
  s.confidence = o.ransac_confidence;
  s.min_iterations = o.ransac_min_iterations;
  s.max_iterations = o.ransac_max_iterations;
  s.local_optimization_steps = o.ransac_local_optimization;
  return stratview::Ransac(
             n, sample, threshold, s,
             [&](const std::vector<int>& subset) { return fit(subset) ? 1 : 0; },
             [&](int, int i) { return error(i); }, [](int) {})
      .inlier;
}

// The incremental reconstruction's state and steps. Observations are indexed by their position k
// in the input; per view and per track the indices of their observations; inlier[k] says whether
// observation k is used.
class IncrementalMapper {
 public:
  IncrementalMapper(int num_views, const std::vector<Observation>& observations,
                    const IncrementalOptions& o)
      : n_(num_views), obs_(observations), o_(o) {
    for (const auto& ob : obs_) num_points_ = std::max(num_points_, ob.point + 1);
    view_obs_.resize(n_);
    track_.resize(num_points_);
    for (size_t k = 0; k < obs_.size(); ++k) {
      view_obs_[obs_[k].camera].push_back(k);
      track_[obs_[k].point].push_back(k);
    }
    for (int v = 0; v < n_; ++v) {
      std::vector<int> pts;
      for (size_t k : view_obs_[v]) pts.push_back(obs_[k].point);
      std::sort(pts.begin(), pts.end());
      const auto dup = std::adjacent_find(pts.begin(), pts.end());
      STRATVIEW_CHECK(dup == pts.end(), "point " << *dup << " is observed twice in view " << v);
    }
    r_.cameras.assign(n_, Matrix3x4d::Zero());
    r_.registered.assign(n_, false);
    r_.points.assign(num_points_, Eigen::Vector4d::Zero());
    r_.triangulated.assign(num_points_, false);
    r_.inlier.assign(obs_.size(), true);
  }

  ProjectiveReconstruction Run();

 private:
  bool Usable(size_t k) const {
    return r_.inlier[k] && r_.registered[obs_[k].camera] && r_.triangulated[obs_[k].point];
  }
  double Error(size_t k) const {
    return ReprojectionError(r_.cameras[obs_[k].camera], r_.points[obs_[k].point], obs_[k].x);
  }
  void InitialPair();
  int Triangulate(const std::vector<int>& points);  // the tracks newly triangulated
  void TriangulateSeenBy(int v);
  int TriangulateAll();
  bool Register(int v, std::string* why);
  bool EnoughInliers(int inliers, size_t correspondences, const char* what, std::string* why) const;
  // Bundle adjustment of the given cameras (free) and points; every other registered camera
  // observing the points is held fixed (none: the first registered camera is). Then outliers
  // beyond the threshold are dropped and tracks left with < 2 views untriangulated; returns the
  // number dropped.
  int AdjustOnce(const std::vector<int>& free_views, const std::vector<int>& points, int iterations,
                 double tolerance);
  // Returns the observations its last round dropped.
  int AdjustGlobal(double tolerance, int rounds);
  // The stopping tolerance of the adjustments while views are added (local windows and global):
  // growth_function_tolerance for up to kGrowthReferenceViews views, falling as the square of
  // their number beyond (not below function_tolerance). A chain or loop of m views bends along
  // modes whose share of the cost falls as 1/m² (the smallest eigenvalues of its path graph's
  // Laplacian), and each view registered on a loosely adjusted neighbourhood adds to that drift:
  // a fixed relative tolerance leaves it in a long loop (benchmarks/scale.py, 1000 views: camera
  // centres 0.23–1.27 % off at 10⁻⁵–10⁻³, 0.166 % with the tolerance falling with the views
  // registered so far, 0.070 % at 10⁻⁶ throughout, in about the same time).
  double GrowthTolerance() const;
  void AdjustLocal(int v);
  int RetriangulateRejectedTracks();  // the tracks triangulated again
  int Readmit();
  // StratumHooks: the upgrade of the registered set to a metric frame (true when it happened).
  bool TryUpgrade();
  bool metric() const { return r_.metric_from_views > 0; }
  double InlierRms() const;

  int n_;
  int num_points_ = 0;
  const std::vector<Observation>& obs_;
  const IncrementalOptions& o_;
  std::vector<std::vector<size_t>> view_obs_, track_;
  ProjectiveReconstruction r_;
  int registered_at_last_global_ = 0;
  int next_upgrade_ = 0;     // registered views at which TryUpgrade is next called
  bool end_of_run_ = false;  // the global adjustments after the last registration
};

void IncrementalMapper::InitialPair() {
  // Shared tracks per pair of views, counted along the tracks (Σ track length²).
  std::map<std::pair<int, int>, int> shared;
  for (const auto& t : track_)
    for (size_t a = 0; a < t.size(); ++a)
      for (size_t b = a + 1; b < t.size(); ++b) {
        const int i = obs_[t[a]].camera, j = obs_[t[b]].camera;
        ++shared[{std::min(i, j), std::max(i, j)}];
      }
  std::vector<std::tuple<int, int, int>> pairs;  // (shared, i, j)
  int most = 0;
  for (const auto& [ij, c] : shared)
    pairs.emplace_back(c, ij.first, ij.second), most = std::max(most, c);
  STRATVIEW_CHECK(most >= o_.min_initial_matches, "no pair of views shares "
                                                      << o_.min_initial_matches
                                                      << " tracks (best: " << most << ")");
  // Most shared first; ties by view indices (deterministic).
  std::sort(pairs.begin(), pairs.end(), [](const auto& a, const auto& b) {
    return std::get<0>(a) != std::get<0>(b) ? std::get<0>(a) > std::get<0>(b) : a < b;
  });
  auto matches = [&](int i, int j, Vector3dList* a, Vector3dList* b, std::vector<int>* ids) {
    std::map<int, Eigen::Vector2d> in_j;
    for (size_t k : view_obs_[j])
      if (r_.inlier[k]) in_j[obs_[k].point] = obs_[k].x;
    for (size_t k : view_obs_[i]) {
      const auto it = in_j.find(obs_[k].point);
      if (!r_.inlier[k] || it == in_j.end()) continue;
      a->push_back(H(obs_[k].x)), b->push_back(H(it->second));
      if (ids) ids->push_back(obs_[k].point);
    }
  };
  // Among the pairs sharing at least half as many tracks as the best-connected pair, the one with
  // the most parallax — the largest RMS residual of a homography fit relative to the Sampson
  // residual of the 8-point F (a pair related by a homography, e.g. a short baseline, gives a
  // poorly conditioned realization).
  int best_i = -1, best_j = -1;
  double best_score = -1.0;
  int scored = 0;
  for (const auto& [c, i, j] : pairs) {
    if (c < std::max(o_.min_initial_matches, most / 2) || scored >= o_.max_initial_pair_candidates)
      break;
    ++scored;
    Vector3dList a, b;
    matches(i, j, &a, &b, nullptr);
    // A degenerate configuration of this pair's matches: not a candidate.
    const std::optional<Eigen::Matrix3d> Fij = TryFundamentalEightPoint(a, b);
    const std::optional<Eigen::Matrix3d> Hij = Fij ? TryEstimateHomography(a, b) : std::nullopt;
    if (!Hij) continue;
    double sf = 0.0;
    for (size_t k = 0; k < a.size(); ++k) sf += std::pow(SampsonError(*Fij, a[k], b[k]), 2);
    const double hr = HomographyTransferRms(*Hij, a, b);
    const double score = hr / (std::sqrt(sf / a.size()) + 1e-9 * (1.0 + hr));
    if (score > best_score) best_score = score, best_i = i, best_j = j;
  }
  STRATVIEW_CHECK(best_i >= 0, "no pair of views gives a non-degenerate fundamental matrix");

  Vector3dList x1, x2;
  std::vector<int> ids;
  matches(best_i, best_j, &x1, &x2, &ids);
  Eigen::Matrix3d F = FundamentalEightPoint(x1, x2);
  if (o_.outlier_threshold > 0.0 && x1.size() > 8) {
    Eigen::Matrix3d Fs;
    Vector3dList a(8), b(8);
    const std::vector<bool> mask = Ransac(
        static_cast<int>(x1.size()), 8, o_.outlier_threshold, o_,
        [&](const std::vector<int>& sub) {
          for (int s = 0; s < 8; ++s) a[s] = x1[sub[s]], b[s] = x2[sub[s]];
          const std::optional<Eigen::Matrix3d> f = TryFundamentalEightPoint(a, b);
          if (f) Fs = *f;
          return f.has_value();
        },
        [&](int i) { return SampsonError(Fs, x1[i], x2[i]); });
    STRATVIEW_CHECK(!mask.empty(), "every 8-point sample of the initial pair is degenerate");
    a.clear(), b.clear();
    std::map<int, bool> keep;
    for (size_t i = 0; i < mask.size(); ++i) {
      if (mask[i]) a.push_back(x1[i]), b.push_back(x2[i]);
      keep[ids[i]] = mask[i];
    }
    for (int v : {best_i, best_j})
      for (size_t k : view_obs_[v]) {
        const auto it = keep.find(obs_[k].point);
        if (it != keep.end() && !it->second) r_.inlier[k] = false;
      }
    STRATVIEW_CHECK(a.size() >= 8, "the initial pair has fewer than 8 inlier matches");
    F = FundamentalEightPoint(a, b);
  }
  const CameraPair pair = CamerasFromFundamental(F);
  r_.cameras[best_i] = pair.P1;
  r_.cameras[best_j] = pair.P2;
  r_.registered[best_i] = r_.registered[best_j] = true;
  r_.order = {best_i, best_j};
}

int IncrementalMapper::Triangulate(const std::vector<int>& points) {
  Matrix34dList Ps;
  Vector3dList xs;
  int added = 0;
  for (int p : points) {
    if (r_.triangulated[p]) continue;
    Ps.clear(), xs.clear();
    for (size_t k : track_[p])
      if (r_.inlier[k] && r_.registered[obs_[k].camera])
        Ps.push_back(r_.cameras[obs_[k].camera]), xs.push_back(H(obs_[k].x));
    if (Ps.size() < 2) continue;
    const std::optional<Eigen::Vector4d> X = TryTriangulatePoint(Ps, xs);
    if (!X || !X->allFinite() || X->norm() == 0.0)
      continue;  // e.g. along the baseline: retried later
    r_.points[p] = *X;
    r_.triangulated[p] = true;
    ++added;
  }
  return added;
}

void IncrementalMapper::TriangulateSeenBy(int v) {
  std::vector<int> pts;
  for (size_t k : view_obs_[v])
    if (r_.inlier[k]) pts.push_back(obs_[k].point);
  Triangulate(pts);
}

int IncrementalMapper::TriangulateAll() {
  std::vector<int> pts(num_points_);
  for (int p = 0; p < num_points_; ++p) pts[p] = p;
  return Triangulate(pts);
}

// IncrementalOptions::min_registration_inliers and min_inlier_ratio for a pose with `inliers`
// of `correspondences`; *why says what failed.
bool IncrementalMapper::EnoughInliers(int inliers, size_t correspondences, const char* what,
                                      std::string* why) const {
  if (inliers >= o_.min_registration_inliers &&
      inliers >= o_.min_inlier_ratio * static_cast<double>(correspondences))
    return true;
  *why = std::string(what) + " explains only " + std::to_string(inliers) + " of " +
         std::to_string(correspondences) + " correspondences";
  return false;
}

bool IncrementalMapper::Register(int v, std::string* why) {
  Vector4dList X;
  Vector3dList x;
  std::vector<size_t> ks;
  for (size_t k : view_obs_[v])
    if (r_.inlier[k] && r_.triangulated[obs_[k].point])
      X.push_back(r_.points[obs_[k].point]), x.push_back(H(obs_[k].x)), ks.push_back(k);
  if (metric()) {  // calibrated resection (StratumHooks::resect)
    Vector2dList px(x.size());
    for (size_t i = 0; i < x.size(); ++i) px[i] = x[i].hnormalized();
    std::vector<bool> mask;
    const std::optional<Matrix3x4d> P = o_.stratum.resect(X, px, o_.outlier_threshold, &mask);
    int inliers = 0;
    for (bool b : mask) inliers += b ? 1 : 0;
    if (!P || mask.size() != X.size() || inliers < o_.min_resection_points) {
      *why = "no calibrated pose with " + std::to_string(o_.min_resection_points) + " inliers";
      return false;
    }
    if (!EnoughInliers(inliers, X.size(), "the calibrated pose", why)) return false;
    for (size_t i = 0; i < mask.size(); ++i)
      if (!mask[i]) r_.inlier[ks[i]] = false;
    r_.cameras[v] = *P;
    r_.registered[v] = true;
    r_.order.push_back(v);
    return true;
  }
  if (o_.outlier_threshold > 0.0 && X.size() > 6) {
    Matrix3x4d Ps;
    Vector4dList A(6);
    Vector3dList b(6);
    const std::vector<bool> mask = Ransac(
        static_cast<int>(X.size()), 6, o_.outlier_threshold, o_,
        [&](const std::vector<int>& sub) {
          for (int s = 0; s < 6; ++s) A[s] = X[sub[s]], b[s] = x[sub[s]];
          const std::optional<Matrix3x4d> P = TryResectCamera(A, b);
          if (P) Ps = *P;
          return P.has_value();
        },
        [&](int i) { return ReprojectionError(Ps, X[i], x[i].hnormalized()); });
    if (mask.empty()) {
      *why = "every 6-point resection sample is degenerate";
      return false;
    }
    A.clear(), b.clear();
    for (size_t i = 0; i < mask.size(); ++i) {
      if (mask[i])
        A.push_back(X[i]), b.push_back(x[i]);
      else
        r_.inlier[ks[i]] = false;
    }
    if (static_cast<int>(A.size()) < o_.min_resection_points) {
      *why = "fewer than " + std::to_string(o_.min_resection_points) + " inliers for the resection";
      return false;
    }
    if (!EnoughInliers(static_cast<int>(A.size()), mask.size(), "the resection", why)) return false;
    X = A, x = b;
  }
  const std::optional<Matrix3x4d> P = TryResectCamera(X, x);
  if (!P) {
    *why = "degenerate resection";
    return false;
  }
  r_.cameras[v] = *P;
  r_.registered[v] = true;
  r_.order.push_back(v);
  return true;
}

int IncrementalMapper::AdjustOnce(const std::vector<int>& free_views,
                                  const std::vector<int>& points, int iterations,
                                  double tolerance) {
  std::vector<int> cam_map(n_, -1), pt_map(num_points_, -1);
  std::vector<char> is_free(n_, 0);
  for (int v : free_views) is_free[v] = 1;
  Matrix34dList cams;
  Vector4dList pts;
  std::vector<int> cam_of;  // sub-problem camera → view
  // The first registered view first: a global adjustment holds it fixed.
  auto add_cam = [&](int v) {
    if (cam_map[v] < 0)
      cam_map[v] = static_cast<int>(cams.size()), cams.push_back(r_.cameras[v]),
      cam_of.push_back(v);
  };
  const bool global = static_cast<int>(free_views.size()) == static_cast<int>(r_.order.size());
  if (global) add_cam(r_.order[0]);
  std::vector<Observation> sub;
  std::vector<size_t> sub_k;
  for (int p : points) {
    if (!r_.triangulated[p]) continue;
    for (size_t k : track_[p]) {
      if (!Usable(k)) continue;
      if (pt_map[p] < 0) pt_map[p] = static_cast<int>(pts.size()), pts.push_back(r_.points[p]);
      add_cam(obs_[k].camera);
      sub.push_back({cam_map[obs_[k].camera], pt_map[p], obs_[k].x});
      sub_k.push_back(k);
    }
  }
  if (sub.empty()) return 0;
  BundleAdjustmentOptions bo;
  bo.max_iterations = iterations;
  bo.function_tolerance = tolerance;
  bo.huber_delta = end_of_run_ && !o_.final_huber_loss ? 0.0 : 0.5 * o_.outlier_threshold;
  bo.fix_first_camera = global;
  for (size_t c = 0; c < cams.size(); ++c)
    if (!is_free[cam_of[c]]) bo.constant_cameras.push_back(static_cast<int>(c));
  if (bo.constant_cameras.empty()) bo.fix_first_camera = true;
  const BundleAdjustmentResult b = metric() ? o_.stratum.adjust(cams, pts, sub, bo, global)
                                            : BundleAdjustProjective(cams, pts, sub, bo);
  for (size_t c = 0; c < cams.size(); ++c)
    if (is_free[cam_of[c]]) r_.cameras[cam_of[c]] = b.cameras[c];
  for (int p : points)
    if (pt_map[p] >= 0) r_.points[p] = b.points[pt_map[p]];
  if (global) r_.rms = b.final_rms;
  if (!(o_.outlier_threshold > 0.0)) return 0;
  // Outliers: drop them, untriangulate tracks left with < 2 registered inlier views.
  int dropped = 0;
  for (size_t k : sub_k)
    if (!(Error(k) <= o_.outlier_threshold)) r_.inlier[k] = false, ++dropped;
  for (int p : points) {
    if (pt_map[p] < 0) continue;
    int support = 0;
    for (size_t k : track_[p]) support += Usable(k) ? 1 : 0;
    if (support < 2) r_.triangulated[p] = false, r_.points[p].setZero();
  }
  return dropped;
}

double IncrementalMapper::InlierRms() const {
  double s = 0.0;
  int m = 0;
  for (size_t k = 0; k < obs_.size(); ++k)
    if (Usable(k)) s += std::pow(Error(k), 2), ++m;
  return m ? std::sqrt(s / m) : 0.0;
}

double IncrementalMapper::GrowthTolerance() const {
  const double m = static_cast<double>(n_);
  const double shrink = m > kGrowthReferenceViews ? std::pow(kGrowthReferenceViews / m, 2) : 1.0;
  return std::max(o_.function_tolerance, o_.growth_function_tolerance * shrink);
}

int IncrementalMapper::AdjustGlobal(double tolerance, int rounds) {
  std::vector<int> pts(num_points_);
  for (int p = 0; p < num_points_; ++p) pts[p] = p;
  // Another round only while a round drops more than 0.1 % of the observations it adjusted.
  int dropped = 0;
  for (int round = 0; round < rounds; ++round) {
    int used = 0;
    for (size_t k = 0; k < obs_.size(); ++k) used += Usable(k) ? 1 : 0;
    dropped = AdjustOnce(r_.order, pts, o_.max_iterations, tolerance);
    if (dropped <= used / 1000) break;
  }
  if (o_.outlier_threshold > 0.0) r_.rms = InlierRms();  // over the inliers, without the Huber loss
  registered_at_last_global_ = static_cast<int>(r_.order.size());
  return dropped;
}

void IncrementalMapper::AdjustLocal(int v) {
  const int m = static_cast<int>(r_.order.size());
  if (o_.local_ba_views <= 0 || m <= o_.local_ba_views ||
      m >= o_.global_ba_ratio * registered_at_last_global_) {
    AdjustGlobal(GrowthTolerance(), 2);
    return;
  }
  // The new view and its most covisible registered views.
  std::vector<int> covis(n_, 0);
  for (size_t k : view_obs_[v]) {
    if (!Usable(k)) continue;
    for (size_t q : track_[obs_[k].point])
      if (obs_[q].camera != v && Usable(q)) ++covis[obs_[q].camera];
  }
  std::vector<int> others;
  for (int u : r_.order)
    if (u != v && covis[u] > 0) others.push_back(u);
  std::stable_sort(others.begin(), others.end(), [&](int a, int b) { return covis[a] > covis[b]; });
  if (static_cast<int>(others.size()) > o_.local_ba_views - 1) others.resize(o_.local_ba_views - 1);
  std::vector<int> free_views = {v};
  free_views.insert(free_views.end(), others.begin(), others.end());
  std::vector<char> mark(num_points_, 0);
  std::vector<int> pts;
  for (int u : free_views)
    for (size_t k : view_obs_[u])
      if (Usable(k) && !mark[obs_[k].point]) mark[obs_[k].point] = 1, pts.push_back(obs_[k].point);
  for (int round = 0; round < 2; ++round)
    if (AdjustOnce(free_views, pts, o_.local_ba_iterations, GrowthTolerance()) <=
        static_cast<int>(pts.size()) / 1000)
      break;
}

bool IncrementalMapper::TryUpgrade() {
  // The registered views and triangulated tracks, reindexed, with their usable observations.
  std::vector<int> vmap(n_, -1), pmap(num_points_, -1), views, points;
  Matrix34dList cams;
  Vector4dList pts;
  for (int v : r_.order)
    vmap[v] = static_cast<int>(views.size()), views.push_back(v), cams.push_back(r_.cameras[v]);
  for (int p = 0; p < num_points_; ++p)
    if (r_.triangulated[p])
      pmap[p] = static_cast<int>(points.size()), points.push_back(p), pts.push_back(r_.points[p]);
  std::vector<Observation> sub;
  for (size_t k = 0; k < obs_.size(); ++k)
    if (Usable(k)) sub.push_back({vmap[obs_[k].camera], pmap[obs_[k].point], obs_[k].x});
  const int m = static_cast<int>(r_.order.size());
  next_upgrade_ = static_cast<int>(std::ceil(o_.global_ba_ratio * m));
  if (!o_.stratum.upgrade(views, &cams, &pts, sub)) return false;
  STRATVIEW_CHECK(cams.size() == views.size() && pts.size() == points.size(),
                  "stratum.upgrade changed the number of cameras or points");
  for (size_t i = 0; i < views.size(); ++i) r_.cameras[views[i]] = cams[i];
  for (size_t i = 0; i < points.size(); ++i) {
    r_.points[points[i]] = pts[i];
    if (pts[i].isZero()) r_.triangulated[points[i]] = false;  // retriangulated later
  }
  r_.metric_from_views = m;
  ReportProgress(o_.progress, "metric frame", m, n_);
  return true;
}

int IncrementalMapper::RetriangulateRejectedTracks() {
  int again = 0;
  // Tracks with rejections may have been captured by the mismatch itself: re-triangulate them
  // robustly (the two-view triangulation, over all pairs of the track's registered views, that
  // most observations agree with) and reset their inlier flags.
  for (int p = 0; p < num_points_; ++p) {
    std::vector<size_t> t;
    bool any_rejected = false;
    for (size_t k : track_[p])
      if (r_.registered[obs_[k].camera]) t.push_back(k), any_rejected |= !r_.inlier[k];
    if (!any_rejected || t.size() < 3) continue;
    int best_count = -1;
    Eigen::Vector4d best_X = Eigen::Vector4d::Zero();
    for (size_t a = 0; a < t.size(); ++a)
      for (size_t b = a + 1; b < t.size(); ++b) {
        const auto& oa = obs_[t[a]];
        const auto& ob = obs_[t[b]];
        const std::optional<Eigen::Vector4d> X =
            TryTriangulatePoint({r_.cameras[oa.camera], r_.cameras[ob.camera]}, {H(oa.x), H(ob.x)});
        if (!X) continue;
        int count = 0;
        for (size_t k : t)
          count +=
              ReprojectionError(r_.cameras[obs_[k].camera], *X, obs_[k].x) <= o_.outlier_threshold
                  ? 1
                  : 0;
        if (count > best_count) best_count = count, best_X = *X;
      }
    if (best_count < 2) continue;
    for (size_t k : t)
      r_.inlier[k] =
          ReprojectionError(r_.cameras[obs_[k].camera], best_X, obs_[k].x) <= o_.outlier_threshold;
    r_.points[p] = best_X;
    r_.triangulated[p] = true;
    ++again;
  }
  return again;
}

int IncrementalMapper::Readmit() {
  // Early rejections were judged on a weaker reconstruction: re-admit every observation that now
  // reprojects within the threshold.
  int readmitted = 0;
  for (size_t k = 0; k < obs_.size(); ++k) {
    if (r_.inlier[k] || !r_.registered[obs_[k].camera] || !r_.triangulated[obs_[k].point]) continue;
    if (Error(k) <= o_.outlier_threshold) r_.inlier[k] = true, ++readmitted;
  }
  return readmitted;
}

ProjectiveReconstruction IncrementalMapper::Run() {
  next_upgrade_ = o_.stratum.upgrade_after_views;
  InitialPair();
  TriangulateSeenBy(r_.order[0]);
  // A stratum that upgrades from the initial pair (a calibrated start) does so before any
  // resection.
  if (o_.stratum.Active() && next_upgrade_ <= 2 && TryUpgrade()) {
    TriangulateAll();
    AdjustGlobal(GrowthTolerance(), 2);
  }
  ReportProgress(o_.progress, "projective", 2, n_);
  std::ostringstream failures;
  std::vector<bool> failed(n_, false);
  while (true) {
    // The unregistered view that sees the most triangulated tracks.
    int next = -1, next_n = -1;
    for (int v = 0; v < n_; ++v) {
      if (r_.registered[v] || failed[v]) continue;
      int c = 0;
      for (size_t k : view_obs_[v]) c += r_.inlier[k] && r_.triangulated[obs_[k].point] ? 1 : 0;
      if (c > next_n) next = v, next_n = c;
    }
    if (next < 0) break;
    if (next_n < o_.min_resection_points) {
      for (int v = 0; v < n_; ++v)
        if (!r_.registered[v] && !failed[v])
          failures << " view " << v << " (too few triangulated tracks)";
      break;
    }
    std::string why;
    if (!Register(next, &why)) {
      failures << " view " << next << " (" << why << ")";
      failed[next] = true;  // never retried
      continue;
    }
    TriangulateSeenBy(next);
    if (o_.bundle_adjust_each_view) AdjustLocal(next);
    if (o_.stratum.Active() && !metric() && static_cast<int>(r_.order.size()) >= next_upgrade_ &&
        TryUpgrade()) {
      TriangulateAll();
      AdjustGlobal(GrowthTolerance(), 2);
    }
    ReportProgress(o_.progress, "projective", static_cast<int>(r_.order.size()), n_);
  }
  ReportProgress(o_.progress, "projective: final adjustment", static_cast<int>(r_.order.size()),
                 n_);
  end_of_run_ = true;
  // Without outlier handling a projective frame goes straight to the tight final round (from the
  // same start it reaches at least what this one would).
  int changed = o_.outlier_threshold > 0.0 || metric() ? AdjustGlobal(o_.function_tolerance, 4) : 0;
  if (o_.outlier_threshold > 0.0) {
    changed += RetriangulateRejectedTracks();
    changed += Readmit();
    changed += TriangulateAll();  // tracks that lost support
    // The same adjustment again only if something changed since the last one: restarted from its
    // own optimum it only spends an iteration (the benchmark's clean 10-view trials: 4 ms of the
    // 50 ms projective stage).
    if (changed > 0) {
      AdjustGlobal(o_.function_tolerance, 2);
      Readmit();
      TriangulateAll();
    }
  }
  // A metric frame is adjusted once more by the ladder that follows (with its camera model):
  // the tight final round is for the projective fit only.
  if (!metric()) AdjustGlobal(o_.final_function_tolerance, 2);
  r_.status = failures.str().empty() ? "ok" : "not registered:" + failures.str();
  return r_;
}

}  // namespace

ProjectiveReconstruction ReconstructProjective(int num_views,
                                               const std::vector<Observation>& observations,
                                               const IncrementalOptions& options) {
  options.Check();
  STRATVIEW_CHECK(num_views >= 2, "at least two views are needed, got " << num_views);
  for (const auto& o : observations) {
    STRATVIEW_CHECK(o.camera >= 0 && o.camera < num_views, "observation camera index "
                                                               << o.camera << " out of range [0, "
                                                               << num_views << ")");
    STRATVIEW_CHECK(o.point >= 0, "negative point index " << o.point);
    CheckFinite(o.x, "observation");
  }
  return IncrementalMapper(num_views, observations, options).Run();
}

}  // namespace stratview
