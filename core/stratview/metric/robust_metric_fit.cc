// The robust metric fit (model_ladder.h): a fit carried to other tracks (each point from the
// homography or its triangulation, then at its optimum in the fit's cameras), the views a start
// misplaced registered again, and RobustMetricFit — least squares from far, a Huber fit, the
// outliers dropped, a least-squares polish.
#include <algorithm>
#include <cmath>
#include <limits>

#include "stratview/base/check.h"
#include "stratview/camera/camera.h"
#include "stratview/camera/distortion.h"
#include "stratview/metric/absolute_pose.h"
#include "stratview/metric/model_ladder.h"
#include "stratview/projective/reconstruction.h"

namespace stratview::ladder_internal {

std::vector<std::optional<Eigen::Vector3d>> NormalisedObservations(
    const MetricBundleResult& b, const std::vector<Observation>& obs) {
  std::vector<Eigen::Matrix3d> Ai(b.A.size());
  for (size_t i = 0; i < b.A.size(); ++i) Ai[i] = b.A[i].inverse();
  std::vector<std::optional<Eigen::Vector3d>> u(obs.size());
  for (size_t k = 0; k < obs.size(); ++k) {
    const int c = obs[k].camera;
    const Eigen::Vector2d ud = (Ai[c] * obs[k].x.homogeneous()).head<2>();
    if (const auto v = UndistortNormalized(b.distortion[c], ud)) u[k] = v->homogeneous();
  }
  return u;
}

std::optional<Eigen::Vector3d> TriangulateNormalised(const Matrix34dList& Rt,
                                                     const Vector3dList& u) {
  if (Rt.size() < 2) return std::nullopt;
  const auto Y = TryTriangulatePoint(Rt, u);
  if (!Y || !(std::abs((*Y)(3)) > 1e-12 * Y->head<3>().norm())) return std::nullopt;
  return Eigen::Vector3d(Y->head<3>() / (*Y)(3));
}

// Each point of X in the frame of a fit's cameras: the better, by squared reprojection error
// under those cameras (distortion included), of its image under the homography Ps → cameras and
// its linear triangulation from the cameras, a candidate in front of more of the cameras that
// see it first; a point with no finite candidate is left out (map −1). The homography alone is
// not enough: fitted on a subset, it maps points near the subset's plane at infinity far off.
// The point is then moved to its optimum in those cameras (RefineProjectivePoints on the pinhole
// cameras and the undistorted observations, A_i·u: kept when it lowers the error): the adjustment
// that follows starts with every point at its optimum, and on clean data (every observation
// within the outlier threshold) is one least-squares solve instead of a Huber fit and a polish.
MetricProblem CarriedProblem(const MetricBundleResult& ba, const Matrix34dList& Ps,
                             const Vector4dList& X, const std::vector<Observation>& observations) {
  const Matrix34dList Pm = ba.Cameras();
  int at_inf = 0;
  const Vector4dList Xm = MetricPoints(HomographyToCameras(Ps, Pm), X, &at_inf);
  std::vector<std::vector<const Observation*>> seen(X.size());
  for (const auto& o : observations) seen[o.point].push_back(&o);
  // (observations behind their camera, squared reprojection error): fewer behind first.
  using Cost = std::pair<int, double>;
  const Cost none{std::numeric_limits<int>::max(), 0.0};
  auto cost = [&](const std::vector<const Observation*>& v, const Eigen::Vector3d& Y) {
    Cost c{0, 0.0};
    for (const Observation* o : v) {
      if ((Pm[o->camera] * Y.homogeneous())(2) <= 0.0) ++c.first;
      c.second += (ba.Project(o->camera, Y) - o->x).squaredNorm();
    }
    return std::isfinite(c.second) ? c : none;
  };
  MetricProblem p;
  p.map.assign(X.size(), -1);
  std::vector<char> place(X.size(), 0);
  Matrix34dList P;
  Vector3dList x;
  for (size_t k = 0; k < X.size(); ++k) {
    const auto& v = seen[k];
    if (v.empty()) continue;
    Eigen::Vector3d best = Xm[k].head<3>();
    Cost best_cost = Xm[k](3) != 0.0 ? cost(v, best) : none;
    if (v.size() >= 2) {
      P.clear(), x.clear();
      for (const Observation* o : v) P.push_back(Pm[o->camera]), x.push_back(o->x.homogeneous());
      const auto Y = TryTriangulatePoint(P, x);
      if (Y && std::abs((*Y)(3)) > 1e-12 * Y->head<3>().norm()) {
        const Eigen::Vector3d y = Y->head<3>() / (*Y)(3);
        const Cost c = cost(v, y);
        if (c < best_cost) best = y, best_cost = c;
      }
    }
    if (best_cost == none) continue;
    p.map[k] = static_cast<int>(p.X3.size());
    p.X3.push_back(best);
    if (v.size() >= 2 && best_cost.first == 0) place[k] = 1;
  }
  // Every placed point with all its observations in front and undistortable moved to its optimum.
  const std::vector<std::optional<Eigen::Vector3d>> un = NormalisedObservations(ba, observations);
  for (size_t k = 0; k < observations.size(); ++k)
    if (!un[k]) place[observations[k].point] = 0;
  std::vector<Observation> undistorted;
  for (size_t k = 0; k < observations.size(); ++k) {
    const Observation& o = observations[k];
    if (place[o.point])
      undistorted.push_back({o.camera, p.map[o.point], (ba.A[o.camera] * *un[k]).hnormalized()});
  }
  Vector4dList Y;
  for (const Eigen::Vector3d& q : p.X3) Y.push_back(q.homogeneous());
  std::vector<char> refine(p.X3.size(), 0);
  for (size_t k = 0; k < X.size(); ++k)
    if (place[k]) refine[p.map[k]] = 1;
  RefineProjectivePoints(Pm, undistorted, refine, &Y, kCarriedPointIterations);
  for (size_t k = 0; k < X.size(); ++k) {
    if (!place[k]) continue;
    const Eigen::Vector4d& y = Y[p.map[k]];
    if (!(std::abs(y(3)) > 1e-12 * y.head<3>().norm())) continue;
    const Eigen::Vector3d z = y.hnormalized();
    if (cost(seen[k], z) < cost(seen[k], p.X3[p.map[k]])) p.X3[p.map[k]] = z;
  }
  for (size_t k = 0; k < observations.size(); ++k) {
    const Observation& o = observations[k];
    if (p.map[o.point] >= 0)
      p.obs.push_back({o.camera, p.map[o.point], o.x}), p.source.push_back(static_cast<int>(k));
  }
  return p;
}

void NormalizeDepthSign(MetricBundleResult* b, const std::vector<Observation>& obs) {
  if (BehindFraction(*b, obs) <= 0.5) return;
  for (auto& t : b->t) t = -t;
  for (auto& X : b->points) X = -X;
}

namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

std::optional<std::pair<Matrix34dList, Vector3dList>> ReRegisterMisplacedViews(
    const MetricBundleResult& r, const std::vector<Observation>& obs,
    const std::vector<double>& err, double threshold, int* reregistered) {
  const int n = static_cast<int>(r.A.size());
  std::vector<std::vector<double>> view_err(n);
  for (size_t k = 0; k < obs.size(); ++k) view_err[obs[k].camera].push_back(err[k]);
  const double overall = Median(err);
  if (!(overall > 0.0)) return std::nullopt;
  std::vector<char> misplaced(n, 0);
  for (int i = 0; i < n; ++i)
    if (!view_err[i].empty() && Median(view_err[i]) > kMisplacedViewFactor * overall)
      misplaced[i] = 1;
  return ReRegisterViews(r, obs, misplaced, threshold, reregistered);
}

std::vector<char> FacingAwayViews(const MetricBundleResult& r,
                                  const std::vector<Observation>& obs) {
  const size_t n = r.A.size();
  std::vector<double> behind(n, 0.0), seen(n, 0.0);
  for (const auto& o : obs) {
    seen[o.camera] += 1.0;
    if (Behind(r, o)) behind[o.camera] += 1.0;
  }
  std::vector<char> away(n, 0);
  for (size_t i = 0; i < n; ++i) away[i] = seen[i] > 0.0 && 2.0 * behind[i] > seen[i];
  return away;
}

std::optional<std::pair<Matrix34dList, Vector3dList>> ReRegisterViews(
    const MetricBundleResult& r, const std::vector<Observation>& obs,
    const std::vector<char>& misplaced, double threshold, int* reregistered) {
  const int n = static_cast<int>(r.A.size());
  STRATVIEW_CHECK(misplaced.size() == r.A.size(), "one flag per view");
  const int count = static_cast<int>(std::count(misplaced.begin(), misplaced.end(), 1));
  if (count == 0 || 2 * count >= n) return std::nullopt;
  Matrix34dList P(n);  // normalised cameras [R | t]
  for (int i = 0; i < n; ++i) P[i] << r.R[i], r.t[i];
  const auto un = NormalisedObservations(r, obs);
  std::vector<std::vector<int>> track(r.points.size()), in_view(n);
  for (size_t k = 0; k < obs.size(); ++k)
    if (un[k])
      track[obs[k].point].push_back(static_cast<int>(k)),
          in_view[obs[k].camera].push_back(static_cast<int>(k));
  std::vector<char> placed(n);
  for (int i = 0; i < n; ++i) placed[i] = !misplaced[i];
  // A point from the observations of placed views: in front of each and, when strict, within
  // the threshold of each (the points a view is registered against).
  auto triangulate = [&](int j, bool strict) -> std::optional<Eigen::Vector3d> {
    Matrix34dList Ps;
    Vector3dList xs;
    std::vector<int> cams;
    for (int k : track[j])
      if (placed[obs[k].camera])
        Ps.push_back(P[obs[k].camera]), xs.push_back(*un[k]), cams.push_back(obs[k].camera);
    const auto y = TriangulateNormalised(Ps, xs);
    if (!y) return std::nullopt;
    for (size_t v = 0; v < Ps.size(); ++v) {
      const Eigen::Vector3d q = Ps[v] * y->homogeneous();
      if (!(q(2) > 0.0)) return std::nullopt;
      const Eigen::Matrix3d& Av = r.A[cams[v]];
      if (strict && !(((Av * q).hnormalized() - (Av * xs[v]).hnormalized()).norm() <= threshold))
        return std::nullopt;
    }
    return y;
  };
  std::vector<std::optional<Eigen::Vector3d>> Y(r.points.size());
  for (size_t j = 0; j < Y.size(); ++j) Y[j] = triangulate(static_cast<int>(j), true);
  AbsolutePoseOptions po;
  po.max_error = threshold;
  *reregistered = 0;
  // A view whose registration fails keeps its pose but stays out of the triangulations: its
  // observations would pull the points later views are registered against.
  std::vector<char> tried(n, 0);
  for (int left = count; left > 0; --left) {
    // The misplaced view with the most triangulated points next.
    int best = -1;
    size_t best_n = 0;
    for (int i = 0; i < n; ++i) {
      if (placed[i] || tried[i]) continue;
      size_t m = 0;
      for (int k : in_view[i]) m += Y[obs[k].point].has_value();
      if (best < 0 || m > best_n) best = i, best_n = m;
    }
    tried[best] = 1;
    Vector3dList X;
    Vector2dList x;
    for (int k : in_view[best])
      if (Y[obs[k].point]) X.push_back(*Y[obs[k].point]), x.push_back(obs[k].x);
    if (X.size() < 6) continue;  // too few points: the view keeps its pose
    const auto pose = EstimateAbsolutePose(r.A[best], r.distortion[best], X, x, po);
    if (!pose || 2 * pose->num_inliers < static_cast<int>(X.size())) continue;
    P[best] << pose->pose.R, pose->pose.t;
    placed[best] = 1;
    ++*reregistered;
    for (int k : in_view[best])
      if (!Y[obs[k].point]) Y[obs[k].point] = triangulate(obs[k].point, true);
  }
  if (*reregistered == 0) return std::nullopt;
  // The points of the re-registered views' tracks from all views (in front of them); the others
  // keep the fit's.
  Vector3dList X = r.points;
  for (int i = 0; i < n; ++i) {
    if (!misplaced[i]) continue;
    for (int k : in_view[i])
      if (const auto y = triangulate(obs[k].point, false)) X[obs[k].point] = *y;
  }
  for (int i = 0; i < n; ++i) P[i] = r.A[i] * P[i];
  return std::make_pair(P, X);
}

namespace {

// RobustMetricFit but for the views found facing away at its end.
MetricBundleAttempt RobustMetricFitOnce(const Matrix34dList& cameras, const MetricBundleOptions& bo,
                                        double threshold, MetricProblem* p) {
  std::string failure;
  auto adjust = [&](const Matrix34dList& c, const Vector3dList& X,
                    const MetricBundleOptions& o) -> std::optional<MetricBundleResult> {
    MetricBundleAttempt a = TryBundleAdjustMetric(c, X, p->obs, o);
    if (!a.result) failure = std::move(a.failure);
    return std::move(a.result);
  };
  MetricBundleResult r;
  if (!(threshold > 0.0)) {
    std::optional<MetricBundleResult> b = adjust(cameras, p->X3, bo);
    if (!b) return {std::nullopt, failure};
    NormalizeDepthSign(&*b, p->obs);
    return {std::move(b), {}};
  }
  // A start far off (median error above the threshold, pinhole) is first adjusted by plain least
  // squares: a Huber loss that far out moves like L1 and ends in worse minima (measured on the
  // dual-quadric starts of Sacre Coeur, 58 px RMS).
  std::vector<double> e;
  for (const auto& o : p->obs)
    e.push_back(((cameras[o.camera] * p->X3[o.point].homogeneous()).hnormalized() - o.x).norm());
  // A start with every observation within the threshold (clean data, a close start — the
  // screened hypothesis carried to every track): plain least squares, which is the answer when
  // every observation ends within the threshold too — the robust fit and its least-squares
  // polish would drop nothing (10-view benchmark trials, σ 0.5 px: the two adjustments were a
  // sixth of the upgrade's time). Otherwise the robust fit goes on from there.
  const bool clean =
      !e.empty() && std::all_of(e.begin(), e.end(), [&](double d) { return d <= threshold; });
  const bool far = !e.empty() && !(Median(std::move(e)) <= threshold);
  MetricBundleOptions robust = bo;
  robust.huber_delta = 0.5 * threshold;
  // The robust fit only sorts the observations and starts the least-squares polish below: it
  // stops at a 1e-4 relative cost change (on entry-P10 the Huber cost crept down by 2 % over
  // iterations 10–100 at the default 1e-6, 6 s of the 17 s stage, for the same final fit).
  robust.function_tolerance = std::max(bo.function_tolerance, kRobustFunctionTolerance);
  double initial_rms = 0.0;
  int iterations = 0;
  // Per-observation errors of a fit (NaN — a point on a camera's principal plane — as ∞).
  std::vector<double> err(p->obs.size());
  auto errors = [&](const MetricBundleResult& b) {
    double worst = 0.0;
    for (size_t k = 0; k < p->obs.size(); ++k) {
      const Observation& o = p->obs[k];
      const double d = (b.Project(o.camera, b.points[o.point]) - o.x).norm();
      err[k] = std::isfinite(d) ? d : std::numeric_limits<double>::infinity();
      worst = std::max(worst, err[k]);
    }
    return worst;  // beyond the Huber scale: the robust optimum is not the least-squares one
  };
  {
    std::optional<MetricBundleResult> b = adjust(cameras, p->X3, far || clean ? bo : robust);
    if (!b) return {std::nullopt, failure};
    r = *std::move(b);
    initial_rms = r.initial_rms, iterations = r.iterations;
  }
  if (clean && errors(r) <= threshold) {
    NormalizeDepthSign(&r, p->obs);
    return {std::move(r), {}};
  }
  if ((far || clean) && errors(r) > robust.huber_delta) {
    robust.initial_distortion = r.distortion;
    std::optional<MetricBundleResult> b = adjust(r.Cameras(), r.points, robust);
    if (!b) return {std::nullopt, failure};
    r = *std::move(b);
    iterations += r.iterations;
  }
  errors(r);
  // Views placed wrong by the start (a projective frame bent along a weakly connected chain of
  // views: castle-P30's views 19–23) hold the fit in a local minimum that the Huber loss cannot
  // leave; with more outliers than can be dropped, they are registered again against the others.
  auto beyond = [&] {
    return std::count_if(err.begin(), err.end(), [&](double e) { return !(e <= threshold); });
  };
  if (static_cast<double>(beyond()) > kMaxOutlierFraction * static_cast<double>(p->obs.size())) {
    const auto before = beyond();
    int moved = 0;
    if (const auto start = ReRegisterMisplacedViews(r, p->obs, err, threshold, &moved)) {
      robust.initial_distortion = r.distortion;
      // Kept only if it fits more observations (a start that cannot be adjusted does not).
      if (std::optional<MetricBundleResult> again = adjust(start->first, start->second, robust)) {
        const std::vector<double> old_err = err;
        errors(*again);
        if (beyond() < before) {
          iterations += again->iterations;
          r = *std::move(again);
          p->reregistered += moved;
        } else {
          err = old_err;
        }
      }
    }
  }
  const bool huber_active =
      !err.empty() && *std::max_element(err.begin(), err.end()) > robust.huber_delta;
  std::vector<char> out(p->obs.size(), 0);
  std::vector<int> seen(p->X3.size(), 0), lost(p->X3.size(), 0);
  size_t dropped = 0;
  for (size_t k = 0; k < p->obs.size(); ++k) {
    if (!(err[k] <= threshold))
      out[k] = 1, ++dropped, lost[p->obs[k].point] = 1;
    else
      ++seen[p->obs[k].point];
  }
  // The tracks left with one observation go too (their point is no longer constrained).
  for (size_t k = 0; k < p->obs.size(); ++k)
    if (!out[k] && lost[p->obs[k].point] && seen[p->obs[k].point] < 2) out[k] = 1, ++dropped;
  const bool drop = dropped > 0 && static_cast<double>(dropped) <=
                                       kMaxOutlierFraction * static_cast<double>(p->obs.size());
  if (drop) {
    std::vector<Observation> obs;
    std::vector<int> source;
    for (size_t k = 0; k < p->obs.size(); ++k)
      if (!out[k]) obs.push_back(p->obs[k]), source.push_back(p->source[k]);
    for (size_t q = 0; q < p->map.size(); ++q)
      if (p->map[q] >= 0 && lost[p->map[q]] && seen[p->map[q]] < 2) p->map[q] = -1;
    p->outliers += static_cast<int>(p->obs.size() - obs.size());
    p->outlier_threshold = threshold;
    p->obs = std::move(obs);
    p->source = std::move(source);
  }
  if (drop || huber_active) {
    // Least squares from the robust optimum (the unobserved points of dropped tracks stay put).
    MetricBundleOptions plain = bo;
    plain.initial_distortion = r.distortion;
    std::optional<MetricBundleResult> polished = adjust(r.Cameras(), r.points, plain);
    if (!polished) return {std::nullopt, failure};
    polished->iterations += iterations;
    r = *std::move(polished);
  } else {
    r.iterations = iterations;
  }
  r.initial_rms = initial_rms;
  NormalizeDepthSign(&r, p->obs);
  return {std::move(r), {}};
}

}  // namespace

MetricBundleAttempt RobustMetricFit(const Matrix34dList& cameras, const MetricBundleOptions& bo,
                                    double threshold, MetricProblem* p) {
  MetricBundleAttempt a = RobustMetricFitOnce(cameras, bo, threshold, p);
  if (!a.result || !(threshold > 0.0)) return a;
  const double behind = BehindFraction(*a.result, p->obs);
  if (!(behind > kMaxBehindFraction)) return a;
  // Whole views facing away from their points, the others in front (castle-P30 photos 22–29:
  // the last view, 3.8 % of the observations, behind at 0.25 px RMS): a start whose plane at
  // infinity put that view's centre on the far side; reprojection error does not see it, so
  // the adjustment cannot bring the view round. Registered again against the others (P3P puts
  // the points in front) and adjusted from there; kept when fewer observations are behind.
  int moved = 0;
  const auto start =
      ReRegisterViews(*a.result, p->obs, FacingAwayViews(*a.result, p->obs), threshold, &moved);
  if (!start) return a;
  MetricProblem q = *p;
  q.X3 = start->second;
  MetricBundleOptions o = bo;
  o.initial_distortion = a.result->distortion;
  MetricBundleAttempt b = RobustMetricFitOnce(start->first, o, threshold, &q);
  if (!b.result || !(BehindFraction(*b.result, q.obs) < behind)) return a;
  q.turned += moved;
  *p = std::move(q);
  return b;
}

MetricFit RefitOn(const MetricFit& fit, const Matrix34dList& Ps, const Vector4dList& X,
                  const std::vector<Observation>& observations, double outlier_threshold) {
  MetricFit out = fit;
  out.focal_sigma = 0.0;  // a new fit: the cached 1σ was the start's
  out.pp_sigma.setConstant(-1.0);
  out.problem = CarriedProblem(fit.ba, Ps, X, observations);
  MetricBundleOptions bo = fit.options;
  bo.initial_distortion = fit.ba.distortion;
  MetricBundleAttempt a = RobustMetricFit(fit.ba.Cameras(), bo, outlier_threshold, &out.problem);
  if (!a.result) {
    out.valid = false;
    out.failure = std::move(a.failure);
    return out;
  }
  out.ba = *std::move(a.result);
  out.valid = Rejection(out.ba, out.problem.obs).empty();
  return out;
}

}  // namespace stratview::ladder_internal
