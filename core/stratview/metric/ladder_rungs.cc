// The rungs of the camera-model ladder (model_ladder.h): a rung refitted from a previous fit,
// the Gauss–Newton prediction of a rung (whether holding intrinsics at given values can pass the
// RMS gate, lose or win by BIC, without fitting it) and the focal 1σ of the chosen one; the
// projective points outside a calibration subset refined on the subset's cameras.
#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <cmath>
#include <limits>

#include "stratview/camera/camera.h"
#include "stratview/metric/model_ladder.h"
#include "stratview/projective/bundle_adjustment.h"

namespace stratview::ladder_internal {

// A start for a rung: the cameras (principal points moved to `pp` when given), points and
// distortion of a previous fit.
MetricFit Refit(const MetricFit& start, const MetricBundleOptions& bo, const std::string& rung,
                const std::vector<Eigen::Vector2d>& pp) {
  MetricFit f;
  f.problem = start.problem;
  f.options = bo;
  f.options.initial_distortion = start.ba.distortion;
  f.rung = rung;
  f.hypothesis = start.hypothesis;
  Matrix34dList cams;
  for (size_t i = 0; i < start.ba.R.size(); ++i) {
    Eigen::Matrix3d A = start.ba.A[i];
    if (!pp.empty()) A.block<2, 1>(0, 2) = pp.size() == 1 ? pp[0] : pp.at(i);
    cams.push_back(ComposeCamera(A, start.ba.R[i], start.ba.t[i]));
  }
  MetricBundleAttempt a = TryBundleAdjustMetric(cams, start.ba.points, f.problem.obs, f.options);
  if (!a.result) {
    f.failure = std::move(a.failure);
    return f;  // not valid
  }
  f.ba = *std::move(a.result);
  NormalizeDepthSign(&f.ba, f.problem.obs);
  f.valid = Rejection(f.ba, f.problem.obs).empty();
  return f;
}

double FocalUncertainty(const MetricFit& fit, StageReport* stage, Eigen::Vector2d* pp_sigma) {
  double sigma = fit.focal_sigma;
  Eigen::Vector2d pp = fit.pp_sigma;
  if (sigma == 0.0) {
    sigma = -1.0, pp.setConstant(-1.0);
    if (fit.options.refine_focal || fit.options.refine_principal_point)
      if (const auto u = MetricIntrinsicsUncertainty(fit.ba, fit.problem.obs, fit.options)) {
        if (fit.options.refine_focal) sigma = u->FocalSigma();
        pp = u->PrincipalPointSigma();
      }
  }
  if (sigma > 0.0) stage->values.push_back({"focal 1σ (relative, Gauss–Newton)", sigma});
  if (pp(0) > 0.0 && pp(1) > 0.0) {
    stage->values.push_back({"principal point x 1σ (px, Gauss–Newton)", pp(0)});
    stage->values.push_back({"principal point y 1σ (px, Gauss–Newton)", pp(1)});
  }
  if (pp_sigma) *pp_sigma = pp;
  return sigma;
}

std::optional<RungPrediction> PredictHeld(const MetricFit* from,
                                          const std::optional<IntrinsicsUncertainty>& u,
                                          const std::vector<std::pair<int, double>>& held,
                                          double limit, double sigma2, double bic_from,
                                          double best_bic, double parameters_gain) {
  if (held.empty() || !u) return std::nullopt;
  const double n = static_cast<double>(from->problem.obs.size());
  if (!(n > 0.0)) return std::nullopt;
  const Eigen::Matrix3d& A = from->ba.A[0];
  const int m = static_cast<int>(held.size());
  std::vector<int> at(held.size());
  Eigen::VectorXd d(m);
  for (int k = 0; k < m; ++k) {
    const auto [c, value] = held[k];
    at[k] = u->Index(c);
    if (at[k] < 0 || !u->determined[at[k]]) return std::nullopt;
    // The fit's value of coordinate c (the intrinsics block: f, aspect, cx, cy, skew).
    const double now = c == 0   ? A(0, 0)
                       : c == 1 ? A(1, 1) / A(0, 0)
                       : c == 2 ? A(0, 2)
                       : c == 3 ? A(1, 2)
                                : A(0, 1);
    d(k) = value - now;
  }
  Eigen::MatrixXd C(m, m);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) C(i, j) = u->inverse_information(at[i], at[j]);
  const Eigen::LLT<Eigen::MatrixXd> llt(C);
  if (llt.info() != Eigen::Success) return std::nullopt;
  const double dS = d.dot(llt.solve(d));  // Σ residual² added, to first order
  const double r0 = from->ba.final_rms;
  RungPrediction p;
  p.rms = std::sqrt(r0 * r0 + dS / n);
  // It cannot pass the gate.
  const double allowed = limit * limit - r0 * r0;
  p.beyond_gate = !(allowed > 0.0) || dS / n > kRungPredictionMargin * allowed;
  // Accepted, it cannot be chosen: with ΔS = 0 it would gain parameters_gain (log 2n per
  // parameter it fixes); it loses once ΔS/σ² exceeds what it needs to beat best_bic.
  const double dS_units = dS / std::max(sigma2, 1e-300);
  const double needed = best_bic - bic_from + parameters_gain;
  p.bic = bic_from + dS_units - parameters_gain;
  p.loses =
      std::isfinite(best_bic) && (!(needed > 0.0) || dS_units > kRungPredictionMargin * needed);
  p.wins = allowed > 0.0 && kRungPredictionMargin * dS / n <= allowed && std::isfinite(best_bic) &&
           needed > 0.0 && kRungPredictionMargin * dS_units < needed &&
           kRungPredictionMargin * dS_units < parameters_gain;
  // The 1σ of f and of (cx, cy) with the held coordinates fixed: the conditional covariance
  // C_cc − C_ch C_hh⁻¹ C_hc of each coordinate c that stays refined.
  auto conditional_sigma = [&](int c) {
    const int ci = u->Index(c);
    if (ci < 0 || !u->determined[ci] ||
        std::any_of(held.begin(), held.end(), [c](const auto& h) { return h.first == c; }))
      return -1.0;
    Eigen::VectorXd cc(m);
    for (int k = 0; k < m; ++k) cc(k) = u->inverse_information(ci, at[k]);
    const double v = u->inverse_information(ci, ci) - cc.dot(llt.solve(cc));
    return v > 0.0 ? std::sqrt(u->sigma2 * v) : -1.0;
  };
  const double sf = conditional_sigma(0);
  if (sf > 0.0 && A(0, 0) != 0.0) p.focal_sigma = sf / std::abs(A(0, 0));
  p.pp_sigma = {conditional_sigma(2), conditional_sigma(3)};
  return p;
}

void RefineProjectivePoints(const Matrix34dList& P, const std::vector<Observation>& obs,
                            const std::vector<char>& refine, Vector4dList* X, int iterations) {
  std::vector<std::vector<const Observation*>> seen(X->size());
  for (const auto& o : obs)
    if (refine[static_cast<size_t>(o.point)]) seen[static_cast<size_t>(o.point)].push_back(&o);
  auto cost = [&](const Eigen::Vector4d& Y, const std::vector<const Observation*>& v) {
    double c = 0.0;
    for (const Observation* o : v) {
      const Eigen::Vector3d y = P[o->camera] * Y;
      c += (y.hnormalized() - o->x).squaredNorm();
    }
    return c;
  };
  for (size_t p = 0; p < X->size(); ++p) {
    const auto& v = seen[p];
    if (v.size() < 2) continue;
    Eigen::Vector4d Y = (*X)[p].normalized();
    double c = cost(Y, v), mu = 1e-6;
    for (int it = 0; it < iterations; ++it) {
      // Tangent basis of S³ at Y: the three columns orthogonal to it.
      const Eigen::Matrix4d Q = Eigen::HouseholderQR<Eigen::Vector4d>(Y).householderQ();
      const Eigen::Matrix<double, 4, 3> B = Q.rightCols<3>();
      Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
      Eigen::Vector3d g = Eigen::Vector3d::Zero();
      bool finite = true;
      for (const Observation* o : v) {
        const Eigen::Vector3d y = P[o->camera] * Y;
        if (!(std::abs(y(2)) > 0.0)) {
          finite = false;
          break;
        }
        Eigen::Matrix<double, 2, 3> dpi;
        dpi << 1.0 / y(2), 0.0, -y(0) / (y(2) * y(2)), 0.0, 1.0 / y(2), -y(1) / (y(2) * y(2));
        const Eigen::Matrix<double, 2, 3> J = dpi * P[o->camera] * B;
        const Eigen::Vector2d r = y.hnormalized() - o->x;
        H += J.transpose() * J;
        g += J.transpose() * r;
      }
      if (!finite) break;
      bool improved = false;
      for (int tries = 0; tries < 8 && !improved; ++tries, mu *= 10.0) {
        const Eigen::Matrix3d Hd = H + mu * Eigen::Matrix3d(H.diagonal().asDiagonal());
        const Eigen::Vector3d d = Hd.ldlt().solve(-g);
        if (!d.allFinite()) continue;
        const Eigen::Vector4d Z = (Y + B * d).normalized();
        const double cz = cost(Z, v);
        if (cz < c)
          Y = Z, improved = !(c - cz < 1e-12 * c), c = cz, mu = std::max(mu / 100.0, 1e-9);
      }
      if (!improved) break;
    }
    (*X)[p] = Y;
  }
}

StageReport ProjectiveRefinement(const SelfCalibrationOptions& options,
                                 const std::vector<int>& subset,
                                 const std::vector<Observation>& observations, Matrix34dList* Ps,
                                 Vector4dList* X, double* projective_rms) {
  StageReport s{"projective refinement",
                "bundle adjustment (Ceres, points on S³, cameras on S¹¹)",
                "ok",
                "",
                {}};
  if (!options.projective_refine) {
    *projective_rms = ReprojectionRms(*Ps, *X, observations);
    s.status = "skipped";
    s.values = {{"rms", *projective_rms}};
    return s;
  }
  // Stop at a 10⁻⁴ relative cost change: what this adjustment gives the later stages is a start
  // (the metric fits adjust it again) and the gate's reference RMS, which 10⁻⁴ of the cost moves
  // by 5·10⁻⁵ of itself. The default 10⁻¹² crept along the projective gauge on adjusted input (20
  // iterations, 64 ms, for an RMS change of 6·10⁻⁸); 10⁻⁶ still spent two of its four iterations
  // of the 1000-camera upgrade benchmark (0.7 s each) on the last 4·10⁻⁵ of the cost.
  BundleAdjustmentOptions bo;
  bo.function_tolerance = 1e-4;
  bo.initial_trust_region_radius = options.trust_region_radius;
  if (subset.size() >= X->size()) {
    const BundleAdjustmentResult b = BundleAdjustProjective(*Ps, *X, observations, bo);
    *Ps = b.cameras;
    *X = b.points;
    *projective_rms = b.final_rms;
    s.values = {{"rms_before", b.initial_rms}, {"rms_after", b.final_rms}};
    return s;
  }
  // Cameras and the subset's points adjusted on the subset; every other point then moved to its
  // optimum in those cameras (the projective RMS of all tracks: an upper bound of their joint
  // optimum's).
  Vector4dList Xs;
  std::vector<Observation> obs_s;
  Subproblem(subset, *X, observations, &Xs, &obs_s, nullptr);
  const double before = ReprojectionRms(*Ps, *X, observations);
  const BundleAdjustmentResult b = BundleAdjustProjective(*Ps, Xs, obs_s, bo);
  *Ps = b.cameras;
  std::vector<char> rest(X->size(), 1);
  for (size_t k = 0; k < subset.size(); ++k) {
    const auto p = static_cast<size_t>(subset[k]);
    (*X)[p] = b.points[k];
    rest[p] = 0;
  }
  RefineProjectivePoints(*Ps, observations, rest, X);
  *projective_rms = ReprojectionRms(*Ps, *X, observations);
  s.method += " on the calibration subset, the other points in its cameras";
  s.values = {{"rms_before", before},
              {"rms_after", *projective_rms},
              {"subset rms_after", b.final_rms},
              {"calibration subset (tracks)", static_cast<double>(subset.size())}};
  return s;
}

}  // namespace stratview::ladder_internal
