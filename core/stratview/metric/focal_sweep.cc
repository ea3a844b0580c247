#include "stratview/metric/focal_sweep.h"

#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>

#include "stratview/base/check.h"
#include "stratview/camera/camera.h"
#include "stratview/projective/multi_view.h"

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

Calibrated Canonical(const Matrix34dList& Ps, const Eigen::Matrix3d& A) {
  const Eigen::Matrix3d Ai = A.inverse();
  Matrix34dList Pn;
  for (const auto& P : Ps) Pn.push_back(Ai * P);
  const CanonicalNView can = CanonicalProjectiveNView(Pn);
  Calibrated c{can.cameras, can.T};
  for (size_t i = 1; i < c.cameras.size(); ++i) c.cameras[i] /= c.cameras[i].norm();
  return c;
}

CalibratedPlane Solve(const Calibrated& c) {
  const int n = static_cast<int>(c.cameras.size());
  const int unknowns = 4 + (n - 1);
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(6 * (n - 1), unknowns);
  Eigen::VectorXd rhs(6 * (n - 1));
  const double w_off = std::sqrt(2.0);
  int row = 0;
  for (int i = 1; i < n; ++i) {
    const Eigen::Matrix3d M = c.cameras[i].leftCols<3>();
    const Eigen::Vector3d t = c.cameras[i].col(3);
    const Eigen::Matrix3d MMt = M * M.transpose();
    for (int r = 0; r < 3; ++r)
      for (int s = r; s < 3; ++s, ++row) {
        const double w = r == s ? 1.0 : w_off;
        for (int j = 0; j < 3; ++j) L(row, j) = -w * (M(r, j) * t(s) + M(s, j) * t(r));
        L(row, 3) = w * t(r) * t(s);
        if (r == s) L(row, 4 + (i - 1)) = -1.0;
        rhs(row) = -w * MMt(r, s);
      }
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(L);
  CalibratedPlane out;
  if (qr.rank() < unknowns) {
    out.residual = std::numeric_limits<double>::infinity();
    return out;
  }
  const Eigen::VectorXd z = qr.solve(rhs);
  const Eigen::Vector3d v = z.head<3>();
  double sum = 0.0;
  for (int i = 1; i < n; ++i) {
    const Eigen::Matrix3d H = c.cameras[i].leftCols<3>() - c.cameras[i].col(3) * v.transpose();
    const double r = OrthogonalityResidual(H);
    sum += r * r;
  }
  out.residual = std::sqrt(sum / (n - 1));
  // The plane (vᵀ, 1)ᵀ of the canonical frame, in the input frame: π = 𝒯ᵀ π_canonical.
  out.plane = (c.T.transpose() * v.homogeneous()).normalized();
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
  STRATVIEW_CHECK(std::abs(A.determinant()) > 1e-12 * std::pow(A.norm(), 3), "A must be invertible");
  return Solve(Canonical(Ps, A));
}

void FocalSweepOptions::Check() const {
  CheckFinite(principal_point, "principal_point");
  CheckPositive(scale, "scale");
  CheckPositive(min_focal, "min_focal");
  STRATVIEW_CHECK(std::isfinite(max_focal) && max_focal > min_focal, "max_focal must exceed min_focal");
  STRATVIEW_CHECK(steps >= 3, "steps must be ≥ 3");
  STRATVIEW_CHECK(max_candidates >= 1, "max_candidates must be ≥ 1");
}

std::vector<FocalCandidate> FocalSweep(const Matrix34dList& Ps, const FocalSweepOptions& options) {
  options.Check();
  STRATVIEW_CHECK(Ps.size() >= 3, "at least three cameras are needed, got " << Ps.size());
  for (const auto& P : Ps) CheckFiniteCamera(P, "camera");
  const double lo = std::log(options.min_focal * options.scale);
  const double hi = std::log(options.max_focal * options.scale);
  auto eval = [&](double logf) {
    return Solve(Canonical(Ps, Calibration(std::exp(logf), options.principal_point)));
  };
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
    c.plane = eval(best);
    out.push_back(c);
  }
  std::sort(out.begin(), out.end(),
            [](const FocalCandidate& a, const FocalCandidate& b) { return a.plane.residual < b.plane.residual; });
  if (static_cast<int>(out.size()) > options.max_candidates) out.resize(options.max_candidates);
  return out;
}

}  // namespace stratview
