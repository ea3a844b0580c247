#include "stratview/metric/focal_sweep.h"

#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "stratview/base/check.h"
#include "stratview/base/decompositions.h"
#include "stratview/camera/camera.h"
#include "stratview/projective/multi_view.h"
#include "stratview/projective/two_view.h"

namespace stratview {

namespace {

// Non-orthogonality of H (in calibrated coordinates): ‖H Hᵀ/‖H Hᵀ‖ − I/√3‖.
double OrthogonalityResidual(const Eigen::Matrix3d& H) {
  const Eigen::Matrix3d G = H * H.transpose();
  const double g = G.norm();
  if (!(g > 0.0) || !std::isfinite(g)) return std::numeric_limits<double>::infinity();
  return (G / g - Eigen::Matrix3d::Identity() / std::sqrt(3.0)).norm();
}

// The calibrated canonical cameras [M_i | t_i] (each of unit norm, the first [I | 0]) and 𝒯.
struct Calibrated {
  Matrix34dList cameras;
  Eigen::Matrix4d T;
};

// CanonicalProjectiveNView of A⁻¹ P_i without its per-call checks (the sweep evaluates hundreds
// of A): the second epipole of A⁻¹ P_0, A⁻¹ P_1 is A⁻¹ e2, e2 = SecondEpipole(P_0, P_1) (checked
// once by the caller, which also checks every camera finite).
Calibrated Canonical(const Matrix34dList& Ps, const Eigen::Vector3d& e2, const Eigen::Matrix3d& A) {
  const Eigen::Matrix3d Ai = A.inverse();
  Matrix34dList Pn;
  for (const auto& P : Ps) Pn.push_back(Ai * P);
  const Eigen::Vector3d e = Ai * e2;
  Calibrated c;
  c.T = CanonicalFrame(Pn[0], Pn[1], e / e.norm());
  const Eigen::Matrix4d Tinv = c.T.inverse();
  for (const auto& P : Pn) c.cameras.push_back(P * Tinv);
  for (size_t i = 1; i < c.cameras.size(); ++i) c.cameras[i] /= c.cameras[i].norm();
  return c;
}

// Per-view orthogonality residuals of the plane v.
std::vector<double> ViewResiduals(const Calibrated& c, const Eigen::Vector3d& v) {
  std::vector<double> r;
  for (size_t i = 1; i < c.cameras.size(); ++i)
    r.push_back(
        OrthogonalityResidual(c.cameras[i].leftCols<3>() - c.cameras[i].col(3) * v.transpose()));
  return r;
}

// Weighted least squares for (a, b, λ_i) with per-view weights; nullopt when rank-deficient.
// Each λ_i enters only its own view's six equations (the three diagonal ones), so it is
// eliminated there: the view's rows projected onto the complement of λ_i's column leave a
// least-squares problem in (a, b) alone with the same minimiser (variable projection) — O(n)
// instead of the O(n³) QR of all 4 + (n − 1) unknowns (a 1000-view sweep: ~200 such solves).
std::optional<Eigen::Vector3d> SolveWeighted(const Calibrated& c,
                                             const std::vector<double>& weight) {
  const int n = static_cast<int>(c.cameras.size());
  Eigen::MatrixXd L(6 * (n - 1), 4);
  Eigen::VectorXd rhs(6 * (n - 1));
  for (int i = 1; i < n; ++i) {
    const Eigen::Matrix3d M = c.cameras[i].leftCols<3>();
    const Eigen::Vector3d t = c.cameras[i].col(3);
    const Eigen::Matrix3d MMt = M * M.transpose();
    Eigen::Matrix<double, 6, 4> R;
    Eigen::Matrix<double, 6, 1> r, lambda_col = Eigen::Matrix<double, 6, 1>::Zero();
    int row = 0;
    for (int a = 0; a < 3; ++a)
      for (int b = a; b < 3; ++b, ++row) {
        const double w = weight[i - 1] * (a == b ? 1.0 : std::sqrt(2.0));
        for (int j = 0; j < 3; ++j) R(row, j) = -w * (M(a, j) * t(b) + M(b, j) * t(a));
        R(row, 3) = w * t(a) * t(b);
        if (a == b) lambda_col(row) = -weight[i - 1];
        r(row) = -w * MMt(a, b);
      }
    const double cc = lambda_col.squaredNorm();
    if (!(cc > 0.0)) return std::nullopt;  // λ_i undetermined
    const Eigen::Matrix<double, 6, 6> proj =
        Eigen::Matrix<double, 6, 6>::Identity() - lambda_col * lambda_col.transpose() / cc;
    L.middleRows<6>(6 * (i - 1)) = proj * R;
    rhs.segment<6>(6 * (i - 1)) = proj * r;
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(L);
  if (qr.rank() < 4) return std::nullopt;
  return Eigen::Vector3d(qr.solve(rhs).head<3>());
}

// The linear solve, then iteratively reweighted (Cauchy weights on the per-view residuals, scale
// 1.4826 · median) so that a few badly reconstructed views do not move the plane; the residual
// is the RMS over the best 70 % of the views (all of them for ≤ 3 other views).
CalibratedPlane Solve(const Calibrated& c) {
  const int m = static_cast<int>(c.cameras.size()) - 1;
  std::vector<double> weight(m, 1.0);
  CalibratedPlane out;
  out.residual = std::numeric_limits<double>::infinity();
  std::optional<Eigen::Vector3d> v = SolveWeighted(c, weight);
  if (!v) return out;
  std::vector<double> r = ViewResiduals(c, *v);
  for (int it = 0; it < 5 && m > 3; ++it) {
    std::vector<double> sorted = r;
    std::nth_element(sorted.begin(), sorted.begin() + m / 2, sorted.end());
    const double scale = std::max(1.4826 * sorted[m / 2], 1e-12);
    for (int i = 0; i < m; ++i) weight[i] = 1.0 / (1.0 + std::pow(r[i] / scale, 2));
    const std::optional<Eigen::Vector3d> next = SolveWeighted(c, weight);
    if (!next) break;
    v = next;
    r = ViewResiduals(c, *v);
  }
  std::sort(r.begin(), r.end());
  const int keep = m > 3 ? std::max(3, static_cast<int>(std::ceil(0.7 * m))) : m;
  double sum = 0.0;
  for (int i = 0; i < keep; ++i) sum += r[i] * r[i];
  out.residual = std::sqrt(sum / keep);
  // The plane (vᵀ, 1)ᵀ of the canonical frame, in the input frame: π = 𝒯ᵀ π_canonical.
  out.plane = (c.T.transpose() * v->homogeneous()).normalized();
  if (!std::isfinite(out.residual) || !out.plane.allFinite())
    out.residual = std::numeric_limits<double>::infinity();
  return out;
}

Eigen::Matrix3d Calibration(double f, const Eigen::Vector2d& pp) {
  Eigen::Matrix3d A;
  A << f, 0.0, pp(0), 0.0, f, pp(1), 0.0, 0.0, 1.0;
  return A;
}

}  // namespace

CalibratedPlane PlaneAtInfinityFromCalibration(const Matrix34dList& Ps, const Eigen::Matrix3d& A) {
  STRATVIEW_CHECK(Ps.size() >= 3, "at least three cameras are needed, got " << Ps.size());
  for (const auto& P : Ps) CheckFiniteCamera(P, "camera");
  CheckFinite(A, "A");
  STRATVIEW_CHECK(std::abs(A.determinant()) > 1e-12 * std::pow(A.norm(), 3),
                  "A must be invertible");
  return Solve(Canonical(Ps, SecondEpipole(Ps[0], Ps[1]), A));
}

void FocalSweepOptions::Check() const {
  CheckFinite(principal_point, "principal_point");
  CheckPositive(scale, "scale");
  CheckPositive(min_focal, "min_focal");
  STRATVIEW_CHECK(std::isfinite(max_focal) && max_focal > min_focal,
                  "max_focal must exceed min_focal");
  STRATVIEW_CHECK(steps >= 3, "steps must be ≥ 3");
  STRATVIEW_CHECK(max_candidates >= 1, "max_candidates must be ≥ 1");
  STRATVIEW_CHECK(max_views == 0 || max_views >= 3, "max_views must be 0 or ≥ 3");
}

std::vector<FocalCandidate> FocalSweep(const Matrix34dList& Ps, const FocalSweepOptions& options) {
  options.Check();
  STRATVIEW_CHECK(Ps.size() >= 3, "at least three cameras are needed, got " << Ps.size());
  for (const auto& P : Ps) CheckFiniteCamera(P, "camera");
  const double lo = std::log(options.min_focal * options.scale);
  const double hi = std::log(options.max_focal * options.scale);
  const Eigen::Vector3d e2 = SecondEpipole(Ps[0], Ps[1]);  // throws for coincident centres
  const int n = static_cast<int>(Ps.size());
  Matrix34dList sub;  // the sweep's views: every view, or max_views spread over the sequence
  if (options.max_views > 0 && n > options.max_views) {
    sub = {Ps[0], Ps[1]};
    for (int k = 1; k < options.max_views - 1; ++k)
      sub.push_back(Ps[1 + static_cast<int>(std::lround(static_cast<double>(k) * (n - 2) /
                                                        (options.max_views - 1)))]);
  }
  const Matrix34dList& swept = sub.empty() ? Ps : sub;
  auto eval_on = [&](const Matrix34dList& views, double logf) {
    return Solve(Canonical(views, e2, Calibration(std::exp(logf), options.principal_point)));
  };
  auto eval = [&](double logf) { return eval_on(swept, logf); };
  std::vector<double> logf(options.steps), res(options.steps);
  for (int k = 0; k < options.steps; ++k) {
    logf[k] = lo + (hi - lo) * k / (options.steps - 1);
    res[k] = eval(logf[k]).residual;
  }
  std::vector<FocalCandidate> out;
  for (int k = 1; k + 1 < options.steps; ++k) {
    if (!(res[k] <= res[k - 1] && res[k] < res[k + 1]) || !std::isfinite(res[k])) continue;
    // Golden-section search on [logf[k−1], logf[k+1]] (the residual is unimodal there).
    constexpr double kG = 0.6180339887498949;
    double a = logf[k - 1], b = logf[k + 1];
    double x1 = b - kG * (b - a), x2 = a + kG * (b - a);
    double f1 = eval(x1).residual, f2 = eval(x2).residual;
    for (int it = 0; it < 40; ++it) {
      if (f1 < f2) {
        b = x2, x2 = x1, f2 = f1, x1 = b - kG * (b - a), f1 = eval(x1).residual;
      } else {
        a = x1, x1 = x2, f1 = f2, x2 = a + kG * (b - a), f2 = eval(x2).residual;
      }
    }
    const double best = f1 < f2 ? x1 : x2;
    FocalCandidate c;
    c.focal = std::exp(best);
    c.plane = eval_on(Ps, best);  // the plane (and residual) from every view
    out.push_back(c);
  }
  std::sort(out.begin(), out.end(), [](const FocalCandidate& a, const FocalCandidate& b) {
    return a.plane.residual < b.plane.residual;
  });
  if (static_cast<int>(out.size()) > options.max_candidates) out.resize(options.max_candidates);
  return out;
}

}  // namespace stratview
