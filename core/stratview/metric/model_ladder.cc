// The camera-model ladder of the metric stage (see SelfCalibrationOptions::model_ladder): one
// metric fit per rung, the RMS gate, BIC, the intrinsics-change rung and the focal length's 1σ;
// the hypotheses' general fits and the calibration subset (the robust fit itself:
// robust_metric_fit.cc).
#include "stratview/metric/model_ladder.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "stratview/base/check.h"
#include "stratview/base/decompositions.h"
#include "stratview/camera/camera.h"

namespace stratview::ladder_internal {

std::string Num(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

// Euclidean points ℋ⁻¹X (w = 1); points on the plane at infinity become zero and are reported.
Vector4dList MetricPoints(const Eigen::Matrix4d& H, const Vector4dList& X, int* at_infinity) {
  const Eigen::Matrix4d Hi = H.inverse();
  Vector4dList out;
  *at_infinity = 0;
  for (const auto& x : X) {
    Eigen::Vector4d y = Hi * x;
    if (std::abs(y(3)) <= 1e-12 * y.head<3>().norm()) {
      out.push_back(Eigen::Vector4d::Zero());
      ++*at_infinity;
    } else {
      out.push_back(y / y(3));
    }
  }
  return out;
}

// The metric BA options of the general model: the user's bundle options with the camera model's
// focal lengths and distortion; one shared intrinsics block for constant intrinsics.
MetricBundleOptions GeneralBundleOptions(const SelfCalibrationOptions& options,
                                         const std::string& model) {
  MetricBundleOptions bo = options.bundle;
  bo.initial_trust_region_radius = options.trust_region_radius;
  bo.shared_intrinsics = model == "constant";
  if (model == "per_image") bo.square_pixels = true, bo.refine_skew = false;
  if (HasSquarePixels(options.camera_model)) bo.square_pixels = true;
  bo.radial_coefficients = RadialCoefficients(options.camera_model);
  bo.tangential = HasTangential(options.camera_model);
  return bo;
}

MetricProblem CompactProblem(const Eigen::Matrix4d& H, const Vector4dList& X,
                             const std::vector<Observation>& observations) {
  int at_inf = 0;
  const Vector4dList Xm = MetricPoints(H, X, &at_inf);
  MetricProblem p;
  p.map.assign(X.size(), -1);
  for (size_t k = 0; k < X.size(); ++k)
    if (Xm[k](3) != 0.0) p.map[k] = static_cast<int>(p.X3.size()), p.X3.push_back(Xm[k].head<3>());
  for (size_t k = 0; k < observations.size(); ++k) {
    const Observation& o = observations[k];
    if (p.map[o.point] >= 0)
      p.obs.push_back({o.camera, p.map[o.point], o.x}), p.source.push_back(static_cast<int>(k));
  }
  return p;
}

// The calibration subset (SelfCalibrationOptions::calibration_points_per_view): per view, its
// points ordered by track length (longest first) and dealt round-robin over a 4 × 4 grid of the
// view's observation bounding box, the first `per_view` kept; the union over views. Returns the
// sorted point indices (all of them when per_view is 0 or nothing would be left out).
std::vector<int> CalibrationSubset(int num_views, int num_points,
                                   const std::vector<Observation>& obs, int per_view) {
  std::vector<int> all(num_points);
  for (int p = 0; p < num_points; ++p) all[p] = p;
  if (per_view <= 0) return all;
  std::vector<int> length(num_points, 0);
  std::vector<std::vector<const Observation*>> by_view(num_views);
  for (const auto& o : obs) ++length[o.point], by_view[o.camera].push_back(&o);
  std::vector<char> keep(num_points, 0);
  for (const auto& v : by_view) {
    if (static_cast<int>(v.size()) <= per_view) {
      for (const Observation* o : v) keep[o->point] = 1;
      continue;
    }
    Eigen::Vector2d lo = v[0]->x, hi = v[0]->x;
    for (const Observation* o : v) lo = lo.cwiseMin(o->x), hi = hi.cwiseMax(o->x);
    const Eigen::Vector2d size = (hi - lo).cwiseMax(Eigen::Vector2d::Constant(1e-9));
    std::vector<std::vector<const Observation*>> cell(16);
    for (const Observation* o : v) {
      const Eigen::Vector2d u = (o->x - lo).cwiseQuotient(size) * 4.0;
      const int cx = std::min(3, std::max(0, static_cast<int>(u.x())));
      const int cy = std::min(3, std::max(0, static_cast<int>(u.y())));
      cell[4 * cy + cx].push_back(o);
    }
    for (auto& c : cell)
      std::stable_sort(c.begin(), c.end(), [&](const Observation* a, const Observation* b) {
        return length[a->point] != length[b->point] ? length[a->point] > length[b->point]
                                                    : a->point < b->point;
      });
    int taken = 0;
    for (size_t rank = 0; taken < per_view; ++rank) {
      bool any = false;
      for (auto& c : cell) {
        if (rank >= c.size() || taken >= per_view) continue;
        any = true;
        keep[c[rank]->point] = 1;
        ++taken;
      }
      if (!any) break;
    }
  }
  std::vector<int> out;
  for (int p = 0; p < num_points; ++p)
    if (keep[p]) out.push_back(p);
  return out;
}

// ℋ′ with P_i ℋ′ ∼ Q_i over all views, least squares on the unit-norm 12-vectors with the per-view
// scales eliminated: h minimises Σ ‖(I − q_i q_iᵀ) vec(P_i ℋ′)‖², ‖h‖ = 1.
Eigen::Matrix4d HomographyToCameras(const Matrix34dList& P, const Matrix34dList& Q) {
  Eigen::Matrix<double, 16, 16> N = Eigen::Matrix<double, 16, 16>::Zero();
  for (size_t i = 0; i < P.size(); ++i) {
    const Matrix3x4d Pi = P[i] / P[i].norm();
    Eigen::Matrix<double, 12, 1> q;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) q(4 * r + c) = Q[i](r, c);
    q.normalize();
    Eigen::Matrix<double, 12, 16> A = Eigen::Matrix<double, 12, 16>::Zero();  // vec(P_i ℋ′) = A h
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c)
        for (int k = 0; k < 4; ++k) A(4 * r + c, 4 * k + c) = Pi(r, k);
    const Eigen::Matrix<double, 12, 16> B = A - q * (q.transpose() * A);
    N += B.transpose() * B;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 16, 16>> es(N);
  Eigen::Matrix4d H;
  for (int k = 0; k < 4; ++k)
    for (int c = 0; c < 4; ++c) H(k, c) = es.eigenvectors()(4 * k + c, 0);
  return H;
}

bool ValidIntrinsics(const MetricBundleResult& b) {
  bool valid = std::isfinite(b.final_rms);
  for (const auto& Ai : b.A) valid = valid && Ai.allFinite() && Ai(0, 0) > 0.0 && Ai(1, 1) > 0.0;
  for (const auto& d : b.distortion) valid = valid && d.allFinite();
  return valid;
}

bool Behind(const MetricBundleResult& b, const Observation& o) {
  return (b.R[o.camera] * b.points[o.point] + b.t[o.camera])(2) <= 0.0;
}

double BehindFraction(const MetricBundleResult& b, const std::vector<Observation>& obs) {
  if (obs.empty()) return 0.0;
  size_t behind = 0;
  for (const auto& o : obs)
    if (Behind(b, o)) ++behind;
  return static_cast<double>(behind) / static_cast<double>(obs.size());
}

std::string Rejection(const MetricBundleResult& b, const std::vector<Observation>& obs) {
  if (!ValidIntrinsics(b)) return "degenerate intrinsics";
  const double behind = BehindFraction(b, obs);
  if (behind > kMaxBehindFraction)
    return Num(100.0 * behind) +
           " % of the observations behind their cameras (the plane at infinity is not "
           "quasi-affine: it cuts the point cloud or separates the cameras)";
  return "";
}

double ReprojectionRms(const Matrix34dList& P, const Vector4dList& X,
                       const std::vector<Observation>& obs) {
  double s = 0.0;
  for (const auto& o : obs) s += ((P[o.camera] * X[o.point]).hnormalized() - o.x).squaredNorm();
  return std::sqrt(s / static_cast<double>(obs.size()));
}

namespace {

// Per view, the RMS of squared_error(o) over its observations (0 for a view without any).
template <typename SquaredError>
std::vector<double> PerViewRms(size_t views, const std::vector<Observation>& obs,
                               SquaredError squared_error) {
  std::vector<double> sum(views, 0.0), count(views, 0.0);
  for (const auto& o : obs) sum[o.camera] += squared_error(o), count[o.camera] += 1.0;
  for (size_t i = 0; i < views; ++i) sum[i] = count[i] > 0 ? std::sqrt(sum[i] / count[i]) : 0.0;
  return sum;
}

}  // namespace

std::vector<double> ProjectiveViewRms(const Matrix34dList& P, const Vector4dList& X,
                                      const std::vector<Observation>& obs) {
  return PerViewRms(P.size(), obs, [&](const Observation& o) {
    return ((P[o.camera] * X[o.point]).hnormalized() - o.x).squaredNorm();
  });
}

// Free intrinsic and distortion parameters of a fit (the poses and points are common to all).
int FreeIntrinsics(const MetricBundleOptions& bo, int views) {
  const int per = (bo.refine_focal ? 1 : 0) + (bo.refine_aspect && !bo.square_pixels ? 1 : 0) +
                  (bo.refine_principal_point ? 2 : 0) + (bo.refine_skew && !bo.zero_skew ? 1 : 0) +
                  bo.radial_coefficients + (bo.tangential ? 2 : 0);
  int blocks = bo.shared_intrinsics ? 1 : views;
  if (!bo.intrinsics_groups.empty())
    blocks = 1 + *std::max_element(bo.intrinsics_groups.begin(), bo.intrinsics_groups.end());
  return per * blocks;
}

// Per-view RMS of a metric fit.
std::vector<double> ViewRms(const MetricFit& f, int views) {
  return PerViewRms(static_cast<size_t>(views), f.problem.obs, [&](const Observation& o) {
    return (f.ba.Project(o.camera, f.ba.points[o.point]) - o.x).squaredNorm();
  });
}

std::vector<Observation> KeptObservations(const MetricProblem& p,
                                          const std::vector<Observation>& obs) {
  std::vector<Observation> kept;
  for (int k : p.source) kept.push_back(obs[k]);
  return kept;
}

double TruncatedRms(const MetricFit& f) {
  const double kept = static_cast<double>(f.problem.obs.size());
  const double out = static_cast<double>(f.problem.outliers);
  if (out == 0.0) return f.ba.final_rms;
  const double t = f.problem.outlier_threshold;
  return std::sqrt((f.ba.final_rms * f.ba.final_rms * kept + t * t * out) / (kept + out));
}

// " (N outliers)" when a fit dropped any, for the stage report.
std::string OutlierNote(const MetricProblem& p) {
  std::string note = p.outliers ? " (" + std::to_string(p.outliers) + " outliers)" : "";
  if (p.reregistered) note += " (" + std::to_string(p.reregistered) + " views registered again)";
  if (p.turned)
    note +=
        " (" + std::to_string(p.turned) + " views facing away from their points registered again)";
  return note;
}

void Subproblem(const std::vector<int>& subset, const Vector4dList& X,
                const std::vector<Observation>& obs, Vector4dList* Xs,
                std::vector<Observation>* obs_s, std::vector<int>* source) {
  std::vector<int> at(X.size(), -1);
  for (int p : subset) at[p] = static_cast<int>(Xs->size()), Xs->push_back(X[p]);
  for (size_t k = 0; k < obs.size(); ++k)
    if (at[obs[k].point] >= 0) {
      obs_s->push_back({obs[k].camera, at[obs[k].point], obs[k].x});
      if (source) source->push_back(static_cast<int>(k));
    }
}

std::vector<MetricFit> FitHypotheses(const SelfCalibrationOptions& options,
                                     const MetricBundleOptions& general,
                                     const std::vector<HypothesisStart>& starts,
                                     const Matrix34dList& Ps, const Vector4dList& Xs,
                                     const std::vector<Observation>& obs_s, int n,
                                     double outlier_threshold, std::vector<std::string>* notes) {
  std::vector<MetricFit> fits(starts.size());
  notes->assign(starts.size(), "");
  // Screening (more hypotheses than hypotheses_refined): each hypothesis adjusted for at most
  // screen_iterations on at most screen_points_per_view tracks per view; the hypotheses_refined
  // lowest screened RMS (distinct minima within twice the lowest) are then adjusted to
  // convergence on the working set, the others are not fitted.
  const bool screen = options.hypotheses_refined > 0 &&
                      static_cast<int>(starts.size()) > options.hypotheses_refined;
  MetricBundleOptions first = general;
  Vector4dList Xss;  // the screening set: at most screen_points_per_view tracks per view
  std::vector<Observation> obs_ss;
  if (screen) {
    Subproblem(
        CalibrationSubset(n, static_cast<int>(Xs.size()), obs_s, options.screen_points_per_view),
        Xs, obs_s, &Xss, &obs_ss);
  }
  // The screening in two halves: after the first, a fit still beyond kScreenHopelessRatio × the
  // lowest RMS is not adjusted further (the other half could not bring it within the 2× that
  // screened fits must reach below); the others go on from where they stopped.
  const int half = screen ? (options.screen_iterations + 1) / 2 : 0;
  if (screen) first.max_iterations = half;
  std::vector<char> stopped(starts.size(), 0);  // at the first half's iteration cap
  for (size_t h = 0; h < starts.size(); ++h) {
    MetricFit& f = fits[h];
    f.problem =
        screen ? CompactProblem(starts[h].H, Xss, obs_ss) : CompactProblem(starts[h].H, Xs, obs_s);
    f.options = general;
    f.rung = "general";
    if (f.problem.obs.empty()) continue;
    MetricBundleAttempt a =
        RobustMetricFit(starts[h].cameras, first, screen ? 0.0 : outlier_threshold, &f.problem);
    if (!a.result) {
      f.failure = (*notes)[h] = a.failure;
      continue;
    }
    f.ba = *std::move(a.result);
    stopped[h] = screen && f.ba.iterations > half;
    f.valid = true;
  }
  if (screen) {
    double lowest = std::numeric_limits<double>::infinity();
    for (const MetricFit& f : fits)
      if (f.valid) lowest = std::min(lowest, f.ba.final_rms);
    MetricBundleOptions rest = first;
    rest.max_iterations = options.screen_iterations - half;
    for (size_t h = 0; h < starts.size(); ++h) {
      MetricFit& f = fits[h];
      if (!f.valid || !stopped[h] || rest.max_iterations <= 0) continue;
      if (f.ba.final_rms > kScreenHopelessRatio * lowest) {
        f.valid = false;
        (*notes)[h] = "rms " + Num(f.ba.initial_rms) + " → " + Num(f.ba.final_rms) + " in " +
                      std::to_string(half) + " iterations (screened out: beyond " +
                      Num(kScreenHopelessRatio) + "× the lowest, " + Num(lowest) + ")";
        continue;
      }
      MetricProblem p = f.problem;
      p.X3 = f.ba.points;
      rest.initial_distortion = f.ba.distortion;
      MetricBundleAttempt a = RobustMetricFit(f.ba.Cameras(), rest, 0.0, &p);
      if (!a.result) {
        f.valid = false;
        f.failure = (*notes)[h] = a.failure;
        continue;
      }
      a.result->initial_rms = f.ba.initial_rms;
      a.result->iterations += f.ba.iterations;
      f.ba = *std::move(a.result);
    }
  }
  for (size_t h = 0; h < starts.size(); ++h) {
    MetricFit& f = fits[h];
    if (!f.valid) continue;
    (*notes)[h] =
        "rms " + Num(f.ba.initial_rms) + " → " + Num(f.ba.final_rms) + OutlierNote(f.problem);
    const std::string why = Rejection(f.ba, f.problem.obs);
    if (!why.empty()) {
      (*notes)[h] += " (rejected: " + why + ")";
      f.valid = false;
    }
  }
  if (screen) {
    std::vector<size_t> order;
    for (size_t h = 0; h < starts.size(); ++h)
      if (fits[h].valid) order.push_back(h);
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
      return fits[a].ba.final_rms < fits[b].ba.final_rms;
    });
    const std::vector<MetricFit> screened = fits;
    // Screened fits at one minimum (RMS within 1e-4, focal length within 1e-3, relative) are
    // refined once.
    std::vector<size_t> refined;
    auto same_minimum = [&](const MetricFit& a, const MetricFit& b) {
      return std::abs(a.ba.final_rms - b.ba.final_rms) <= 1e-4 * a.ba.final_rms &&
             std::abs(a.ba.A[0](0, 0) - b.ba.A[0](0, 0)) <= 1e-3 * std::abs(a.ba.A[0](0, 0));
    };
    for (size_t k = 0; k < order.size(); ++k) {
      MetricFit& f = fits[order[k]];
      const auto twin = std::find_if(refined.begin(), refined.end(),
                                     [&](size_t j) { return same_minimum(screened[j], f); });
      // Beyond twice the lowest screened RMS: another basin, which does not win.
      const bool far = f.ba.final_rms > 2.0 * screened[order[0]].ba.final_rms;
      if (twin != refined.end() || far ||
          static_cast<int>(refined.size()) >= options.hypotheses_refined) {
        f.valid = false;
        (*notes)[order[k]] += twin != refined.end()
                                  ? " (screened: the minimum of " + starts[*twin].label + ")"
                                  : " (screened out)";
        continue;
      }
      refined.push_back(order[k]);
      const int done = f.ba.iterations;
      (*notes)[order[k]] =
          "screened " + (*notes)[order[k]] + " in " + std::to_string(done) + " iterations";
      // A screened fit still beyond the outlier threshold goes to convergence on the screening
      // set first: carried from there, the other tracks land far off (castle-P30: 35.7 px after
      // the screening iterations, then 10⁹ px). Not when it is already close: converged on the
      // screening set alone, close fits of the 10-view benchmark trials then carried to a state
      // with half the observations behind (2 of 100 trials).
      if (outlier_threshold > 0.0 && f.ba.final_rms > outlier_threshold) {
        MetricBundleOptions to_convergence = general;
        to_convergence.initial_distortion = f.ba.distortion;
        MetricProblem p = f.problem;
        MetricBundleAttempt b = RobustMetricFit(f.ba.Cameras(), to_convergence, 0.0, &p);
        if (!b.result) {
          f.valid = false;
          f.failure = b.failure;
          (*notes)[order[k]] += ", then " + b.failure;
          continue;
        }
        if (Rejection(*b.result, p.obs).empty()) f.ba = *std::move(b.result);
      }
      f = RefitOn(f, Ps, Xs, obs_s, outlier_threshold);
      if (!f.failure.empty()) {
        (*notes)[order[k]] += ", then " + f.failure;
        continue;
      }
      (*notes)[order[k]] += ", then rms " + Num(f.ba.initial_rms) + " → " + Num(f.ba.final_rms) +
                            OutlierNote(f.problem) +
                            (f.valid ? "" : " (rejected: " + Rejection(f.ba, f.problem.obs) + ")");
    }
  }
  return fits;
}

// The model ladder of the metric stage (see SelfCalibrationOptions::model_ladder).
LadderChoice FitModelLadder(const SelfCalibrationOptions& options, std::vector<MetricFit>& fits,
                            const std::vector<Eigen::Vector2d>& pp_guess, double projective_rms,
                            const std::vector<double>& projective_view_rms, double limit,
                            int num_points, int views, StageReport* stage, bool refit_follows) {
  LadderChoice out;
  std::vector<int> order;
  for (size_t h = 0; h < fits.size(); ++h)
    if (fits[h].valid)
      fits[h].hypothesis = static_cast<int>(h), order.push_back(static_cast<int>(h));
  if (order.empty()) return out;
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return TruncatedRms(fits[a]) < TruncatedRms(fits[b]); });
  const MetricFit& general = fits[order[0]];
  // Over the working set: the observations kept plus the outliers (at their threshold).
  const double n_obs = static_cast<double>(general.problem.obs.size() + general.problem.outliers);
  const double dof_p = 2.0 * n_obs - (11.0 * views - 15.0 + 3.0 * num_points);
  const double sigma2 = dof_p > 0.0 ? projective_rms * projective_rms * n_obs / dof_p
                                    : projective_rms * projective_rms;
  auto bic = [&](const MetricFit& f) {
    const double S = TruncatedRms(f) * TruncatedRms(f) *
                     static_cast<double>(f.problem.obs.size() + f.problem.outliers);
    return S / std::max(sigma2, 1e-300) + FreeIntrinsics(f.options, views) * std::log(2.0 * n_obs);
  };
  std::vector<MetricFit> rungs{general};
  out.general_accepted = general.ba.final_rms <= limit;
  // Intrinsics changes (eq. 63 along the sequence): views whose metric RMS exceeds
  // change_rms_ratio × their projective RMS get intrinsics of their own, for as long as views are
  // flagged, worst first, at most a fifth of the views (the views sharing the first view's
  // intrinsics stay a majority, ≥ 3). Only when the constant model itself fails the gate: a
  // constant model that fits is what the user asserted, and on real photographs freeing the
  // worst-fitting views always lowers the cost a little (the residual lens and aspect mismatch),
  // which BIC over 10⁵ observations would take for a change of camera (castle-P30: view 23 split
  // off at RMS 0.349 vs 0.355 px, one camera throughout).
  const bool shared = general.options.shared_intrinsics;
  if (shared && options.detect_intrinsics_changes && views >= 4 && !out.general_accepted) {
    MetricFit cur = general;
    bool changed = false;
    std::vector<int> groups(views, 0);
    int next_group = 1;
    // Greedy: the worst view first (one view's change spreads over the others' residuals).
    const int max_changes = std::max(1, views / 5);
    for (int main_group = views;
         views - main_group < max_changes && main_group - 1 >= std::max(3, (views + 1) / 2);
         --main_group) {
      const std::vector<double> vr = ViewRms(cur, views);
      int worst = -1;
      double worst_ratio = options.change_rms_ratio;
      for (int i = 1; i < views; ++i) {
        const double ratio = vr[i] / (projective_view_rms[i] + 1e-3);
        if (groups[i] == 0 && ratio > worst_ratio) worst_ratio = ratio, worst = i;
      }
      if (worst < 0) break;
      groups[worst] = next_group++;
      MetricBundleOptions bo = cur.options;
      bo.intrinsics_groups = groups;
      MetricFit f = Refit(cur, bo, "intrinsics change", {});
      if (!f.valid) break;
      cur = std::move(f);
      changed = true;
    }
    if (changed) {
      rungs.push_back(cur);
      // Not a reason for "ok" by itself: freeing views can also absorb a distorted projective
      // reconstruction, so only a constant model that already fitted keeps the status "ok".
    }
  }
  // The constrained rungs, each from the previous rung's fit (and, when the general model was
  // not accepted, also from the best three hypotheses' general fits).
  MetricBundleOptions bo = rungs.back().options;
  const bool square_rung = !bo.square_pixels;
  const std::optional<Eigen::Vector2d> pp =
      pp_guess.empty() ? std::nullopt : std::optional<Eigen::Vector2d>(pp_guess[0]);
  // The principal points a rung holds: the one prior of a shared block; per view, each view's.
  std::vector<Eigen::Vector2d> held_pp;
  if (pp) {
    const bool per_view = !shared && pp_guess.size() == static_cast<size_t>(views);
    held_pp = per_view ? pp_guess : std::vector<Eigen::Vector2d>{*pp};
  }
  struct Step {
    std::string name;
    MetricBundleOptions bo;
    bool move_pp;
  };
  std::vector<Step> steps;
  if (square_rung) bo.square_pixels = true, steps.push_back({"square pixels", bo, false});
  if (pp)
    bo.refine_principal_point = false, steps.push_back({"principal point at prior", bo, true});
  const double f0 = options.focal_prior > 0.0 || pp
                        ? FocalGuess(options, pp ? *pp : Eigen::Vector2d::Zero())
                        : 0.0;
  if (f0 > 0.0) {
    bo.focal_prior = f0;
    bo.focal_prior_sigma = options.focal_prior_sigma * f0;
    bo.prior_noise = std::max(projective_rms, 1e-3);
    steps.push_back({"focal prior", bo, true});
  }
  std::string skipped;
  // The Gauss–Newton analysis of the rung predictions start from (computed once per rung).
  std::optional<IntrinsicsUncertainty> base_u;
  size_t base_u_of = std::numeric_limits<size_t>::max();
  for (const Step& st : steps) {
    // The focal-prior rung can be chosen only when no rung without it was accepted (below): once
    // one was, its adjustment would be work without a use.
    if (st.bo.focal_prior > 0.0 && std::any_of(rungs.begin(), rungs.end(), [&](const MetricFit& r) {
          return r.ba.final_rms <= limit;
        })) {
      skipped += "; " + st.name + ": not fitted (a rung without it was accepted)";
      continue;
    }
    // Once the general model passed the gate (one shared block), a rung that holds the aspect
    // or the principal point is predicted from the last adjusted rung before it is fitted: the
    // principal-point rung is not fitted when it cannot pass the gate or win by BIC (castle-P30:
    // 7 s of the final ladder); with refit_follows, a rung predicted to win is not adjusted here
    // (the adjustment on every track fits it; 1000-camera upgrade: two fits of 1.6 s).
    size_t b = 0;  // the last adjusted rung (rungs[0], the general fit, always is)
    for (size_t k = 0; k < rungs.size(); ++k)
      if (!rungs[k].predicted) b = k;
    MetricFit& from = rungs[b];
    const MetricBundleOptions& fo = from.options;
    const bool one_block = fo.shared_intrinsics &&
                           std::all_of(fo.intrinsics_groups.begin(), fo.intrinsics_groups.end(),
                                       [](int g) { return g == 0; });
    std::vector<std::pair<int, double>> held;
    if (fo.refine_aspect && !fo.square_pixels && st.bo.square_pixels) held.emplace_back(1, 1.0);
    if (pp && fo.refine_principal_point && !st.bo.refine_principal_point)
      held.emplace_back(2, (*pp)(0)), held.emplace_back(3, (*pp)(1));
    if (options.predict_rungs && out.general_accepted && one_block && !held.empty() &&
        st.bo.focal_prior <= 0.0 && (st.move_pp || refit_follows)) {
      double best_bic = std::numeric_limits<double>::infinity();
      for (const MetricFit& r : rungs)
        if (r.ba.final_rms <= limit) best_bic = std::min(best_bic, bic(r));
      const double gain =
          (FreeIntrinsics(fo, views) - FreeIntrinsics(st.bo, views)) * std::log(2.0 * n_obs);
      if (base_u_of != b) {
        base_u = MetricIntrinsicsUncertainty(from.ba, from.problem.obs, from.options);
        base_u_of = b;
        if (base_u)
          from.focal_sigma = base_u->FocalSigma(), from.pp_sigma = base_u->PrincipalPointSigma();
      }
      const std::optional<RungPrediction> pr =
          PredictHeld(&from, base_u, held, limit, sigma2, bic(from), best_bic, gain);
      if (pr && st.move_pp && (pr->beyond_gate || pr->loses)) {
        skipped +=
            "; " + st.name + ": not fitted (Gauss–Newton prediction: rms " + Num(pr->rms) + " px" +
            (pr->beyond_gate ? " > " + Num(limit)
                             : ", BIC " + Num(pr->bic) + " > best accepted " + Num(best_bic)) +
            ")";
        stage->values.push_back({st.name + " rms (predicted)", pr->rms});
        continue;
      }
      if (pr && refit_follows && pr->wins) {
        MetricFit f = from;
        f.options = st.bo;
        f.options.initial_distortion = from.ba.distortion;
        f.rung = st.name;
        f.predicted = true;
        f.focal_sigma = pr->focal_sigma > 0.0 ? pr->focal_sigma : 0.0;
        f.pp_sigma = pr->pp_sigma;
        for (Eigen::Matrix3d& A : f.ba.A) {
          if (st.bo.square_pixels) A(1, 1) = A(0, 0);
          if (!st.bo.refine_principal_point && pp) A.block<2, 1>(0, 2) = *pp;
        }
        f.ba.final_rms = pr->rms;
        rungs.push_back(std::move(f));
        continue;
      }
    }
    std::vector<const MetricFit*> starts{&rungs.back()};
    if (!out.general_accepted)
      for (size_t k = 0; k < order.size() && k < 3; ++k) starts.push_back(&fits[order[k]]);
    MetricFit best;
    for (const MetricFit* s : starts) {
      if (!s->valid) continue;
      MetricFit f =
          Refit(*s, st.bo, st.name, st.move_pp ? held_pp : std::vector<Eigen::Vector2d>{});
      if (f.valid && (!best.valid || TruncatedRms(f) < TruncatedRms(best))) best = std::move(f);
    }
    if (!best.valid) break;
    rungs.push_back(std::move(best));
  }
  // The rule of the choice: accepted by the gate, then the lowest BIC (the soft focal prior frees
  // nothing — f stays free, tied to a guess —, so BIC could prefer it over the rung it starts
  // from only by the solver's last digits: it is chosen only when no rung without it was
  // accepted).
  auto choose = [&] {
    int pick = -1;
    for (size_t k = 0; k < rungs.size(); ++k) {
      const bool fallback = rungs[k].options.focal_prior > 0.0;
      if (rungs[k].ba.final_rms <= limit &&
          (pick < 0 || (!fallback && bic(rungs[k]) < bic(rungs[pick]))))
        pick = static_cast<int>(k);
    }
    return pick;
  };
  // The lens-distortion rung (SelfCalibrationOptions::distortion_rung): the chosen model without
  // its distortion terms, from its fit; BIC keeps the distortion only when the data pay for it.
  if (options.distortion_rung) {
    const int provisional = choose();
    if (provisional >= 0) {
      const MetricFit& from = rungs[static_cast<size_t>(provisional)];
      if (from.options.radial_coefficients > 0 || from.options.tangential) {
        MetricBundleOptions nd = from.options;
        nd.radial_coefficients = 0;
        nd.tangential = false;
        MetricFit f = Refit(from, nd, from.rung + ", no lens distortion", {});
        if (f.valid) rungs.push_back(std::move(f));
      }
    }
  }
  std::ostringstream os;
  const int pick = choose();
  for (size_t k = 0; k < rungs.size(); ++k) {
    const bool ok = rungs[k].ba.final_rms <= limit;
    const double b = bic(rungs[k]);
    const char* predicted = rungs[k].predicted ? " (Gauss–Newton prediction, not adjusted)" : "";
    os << (k ? "; " : "") << rungs[k].rung << ": rms " << Num(rungs[k].ba.final_rms) << " px"
       << predicted << ", BIC " << Num(b)
       << (ok ? " (accepted)" : " (rejected: rms > " + Num(limit) + ")");
    stage->values.push_back({rungs[k].rung + (rungs[k].predicted ? " rms (predicted)" : " rms"),
                             rungs[k].ba.final_rms});
  }
  os << skipped;
  if (pick < 0) {
    stage->status = "failed";
    stage->detail = "no camera model accepted: " + os.str();
    return out;
  }
  out.index = pick;
  out.fit = rungs[pick];
  out.hypothesis = rungs[pick].hypothesis;
  stage->status = out.general_accepted ? "ok" : "constrained";
  stage->detail = "chosen: " + rungs[pick].rung + "; " + os.str();
  const std::string why = out.general_accepted ? "BIC prefers it"
                                               : "the general model failed the gate (rms " +
                                                     Num(general.ba.final_rms) + " px)";
  const MetricBundleOptions& c = out.fit.options;
  if (HasSquarePixels(options.camera_model))
    out.fixed.push_back(std::string("aspect ratio 1 (camera model ") +
                        CameraModelName(options.camera_model) + ")");
  else if (c.square_pixels)
    out.fixed.push_back("aspect ratio 1 (" + why + ")");
  if (c.zero_skew) out.fixed.push_back("skew 0 (assumed)");
  if (HasDistortion(options.camera_model) && c.radial_coefficients == 0 && !c.tangential)
    out.fixed.push_back(std::string("lens distortion 0 (camera model ") +
                        CameraModelName(options.camera_model) + ": BIC prefers no distortion)");
  const std::string each = shared ? "" : "every view's ";
  if (!c.refine_principal_point && pp)
    out.fixed.push_back(held_pp.size() > 1
                            ? "every view's principal point at its prior (" + why + ")"
                            : each + "principal point at (" + Num((*pp)(0)) + ", " + Num((*pp)(1)) +
                                  ") (" + why + ")");
  if (c.focal_prior > 0.0)
    out.fixed.push_back(each + "focal length tied to " + Num(c.focal_prior) +
                        " px by a soft prior (σ " + Num(100.0 * options.focal_prior_sigma) +
                        " %) (" + why + ")");
  return out;
}

}  // namespace stratview::ladder_internal
