#include "stratview/metric/kruppa_equations.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>

#include "stratview/base/ceres_solver.h"
#include "stratview/base/check.h"
#include "stratview/base/quiet_ceres.h"
#include "stratview/camera/camera.h"
#include "stratview/projective/two_view.h"

namespace stratview {

namespace {

// Parameters p = (f, aspect, skew, u0, v0).
template <typename T>
void KFromParams(const T* p, T K[9]) {
  const T A[9] = {p[0], p[2], p[3], T(0), p[1] * p[0], p[4], T(0), T(0), T(1)};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      K[3 * r + c] =
          A[3 * r] * A[3 * c] + A[3 * r + 1] * A[3 * c + 1] + A[3 * r + 2] * A[3 * c + 2];
}

// The two sides for one F (row-major F, e2 the unit second epipole).
template <typename T>
void KruppaSides(const double F[9], const double e[3], const T K[9], T L[9], T R[9]) {
  // L = F K Fᵀ
  T FK[9];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      FK[3 * r + c] = F[3 * r] * K[c] + F[3 * r + 1] * K[3 + c] + F[3 * r + 2] * K[6 + c];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      L[3 * r + c] =
          FK[3 * r] * F[3 * c] + FK[3 * r + 1] * F[3 * c + 1] + FK[3 * r + 2] * F[3 * c + 2];
  // R = [e]ₓ K [e]ₓᵀ
  const double X[9] = {0, -e[2], e[1], e[2], 0, -e[0], -e[1], e[0], 0};
  T XK[9];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      XK[3 * r + c] = X[3 * r] * K[c] + X[3 * r + 1] * K[3 + c] + X[3 * r + 2] * K[6 + c];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      R[3 * r + c] =
          XK[3 * r] * X[3 * c] + XK[3 * r + 1] * X[3 * c + 1] + XK[3 * r + 2] * X[3 * c + 2];
}

template <typename T>
void NormalisedDifference(const T L[9], const T R[9], T out[6]) {
  using std::sqrt;
  T nl = T(0), nr = T(0), dot = T(0);
  for (int k = 0; k < 9; ++k) nl += L[k] * L[k], nr += R[k] * R[k], dot += L[k] * R[k];
  nl = sqrt(nl), nr = sqrt(nr);
  const T sign = dot >= T(0) ? T(1) : T(-1);
  const int idx[6] = {0, 1, 2, 4, 5, 8};
  for (int k = 0; k < 6; ++k) out[k] = L[idx[k]] / nl - sign * R[idx[k]] / nr;
}

struct KruppaCost {
  KruppaCost(const Eigen::Matrix3d& F, const Eigen::Vector3d& e) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) F_[3 * r + c] = F(r, c);
    for (int k = 0; k < 3; ++k) e_[k] = e(k);
  }
  template <typename T>
  bool operator()(const T* p, T* residual) const {
    T K[9], L[9], R[9];
    KFromParams(p, K);
    KruppaSides(F_, e_, K, L, R);
    NormalisedDifference(L, R, residual);
    return true;
  }
  double F_[9], e_[3];
};

struct Prepared {
  Eigen::Matrix3d F;
  Eigen::Vector3d e2;
};

Prepared Prepare(const Eigen::Matrix3d& F) {
  CheckFundamental(F);
  return {F / F.norm(), Epipoles(F).e2.normalized()};
}

double Cost(const std::vector<Prepared>& Fs, const double p[5]) {
  double s = 0.0;
  for (const auto& f : Fs) {
    double r[6];
    KruppaCost(f.F, f.e2)(p, r);
    for (double v : r) s += v * v;
  }
  return s;
}

}  // namespace

void KruppaOptions::Check() const {
  if (principal_point) CheckFinite(*principal_point, "principal_point");
  CheckFinite(initial_principal_point, "initial_principal_point");
  STRATVIEW_CHECK(std::isfinite(initial_focal), "initial_focal must be finite");
  STRATVIEW_CHECK(max_iterations > 0, "max_iterations must be positive");
}

Eigen::Matrix<double, 6, 1> KruppaResidual(const Eigen::Matrix3d& F, const Eigen::Matrix3d& K) {
  CheckFinite(K, "K");
  const Prepared p = Prepare(F);
  double Kr[9], L[9], R[9], out[6];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) Kr[3 * r + c] = K(r, c);
  KruppaCost cost(p.F, p.e2);
  KruppaSides(cost.F_, cost.e_, Kr, L, R);
  NormalisedDifference(L, R, out);
  return Eigen::Map<Eigen::Matrix<double, 6, 1>>(out);
}

KruppaResult CalibrateKruppa(const std::vector<Eigen::Matrix3d>& F, const KruppaOptions& options) {
  options.Check();
  STRATVIEW_CHECK(!F.empty(), "at least one fundamental matrix is needed");
  const Eigen::Vector2d pp0 =
      options.principal_point ? *options.principal_point : options.initial_principal_point;
  // Conditioning (pixel-unit F's are badly scaled): x̃ = N x with N = [1/s 0 −u/s; 0 1/s −v/s;
  // 0 0 1] centred on the (initial) principal point, F̃ = N⁻ᵀ F N⁻¹, Ã = N A. N keeps the zero
  // skew / square pixel / known principal point structure of A.
  const double base =
      options.initial_focal > 0.0 ? options.initial_focal : std::max(1.0, pp0.cwiseAbs().sum());
  Eigen::Matrix3d N;
  N << 1.0 / base, 0.0, -pp0.x() / base, 0.0, 1.0 / base, -pp0.y() / base, 0.0, 0.0, 1.0;
  const Eigen::Matrix3d Ni = N.inverse();
  std::vector<Prepared> Fs;
  for (const auto& f : F) {
    CheckFinite(f, "F");
    Fs.push_back(Prepare(Ni.transpose() * f * Ni));
  }
  // Starts: the given focal, or the local minima of a 1-D focal search (best 4), each refined.
  std::vector<double> starts;
  if (options.initial_focal > 0.0) {
    starts.push_back(1.0);
  } else {
    std::vector<std::pair<double, double>> grid;  // (cost, f)
    for (int k = 0; k <= 80; ++k) {
      double q[5] = {std::pow(10.0, -1.0 + 2.0 * k / 80.0), 1.0, 0.0, 0.0, 0.0};
      grid.push_back({Cost(Fs, q), q[0]});
    }
    std::vector<std::pair<double, double>> minima;
    for (int k = 0; k <= 80; ++k)
      if ((k == 0 || grid[k].first <= grid[k - 1].first) &&
          (k == 80 || grid[k].first <= grid[k + 1].first))
        minima.push_back(grid[k]);
    std::sort(minima.begin(), minima.end());
    for (size_t k = 0; k < minima.size() && k < 4; ++k) starts.push_back(minima[k].second);
  }
  std::vector<int> fixed;
  if (options.square_pixels) fixed.push_back(1);
  if (options.zero_skew || options.square_pixels) fixed.push_back(2);
  if (options.principal_point) fixed.push_back(3), fixed.push_back(4);
  const int free = 5 - static_cast<int>(fixed.size());
  double p[5] = {1.0, 1.0, 0.0, 0.0, 0.0};
  double best_cost = std::numeric_limits<double>::infinity();
  int iterations = 0;
  for (double f0 : starts) {
    double q[5] = {f0, 1.0, 0.0, 0.0, 0.0};
    ceres::Problem problem;
    for (const auto& f : Fs)
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<KruppaCost, 6, 5>(new KruppaCost(f.F, f.e2)), nullptr, q);
    if (fixed.size() == 5)
      problem.SetParameterBlockConstant(q);
    else if (!fixed.empty())
      problem.SetManifold(q, new ceres::SubsetManifold(5, fixed));
    const ceres::Solver::Options so =
        SmallDenseOptions(options.max_iterations, 1e-15, 1e-15, 1e-18);
    ceres::Solver::Summary summary;
    {
      const ScopedQuietCeresLog quiet;
      ceres::Solve(so, &problem, &summary);
    }
    iterations += static_cast<int>(summary.iterations.size());
    const double c = Cost(Fs, q);
    if (std::isfinite(c) && c < best_cost) {
      best_cost = c;
      std::copy(q, q + 5, p);
    }
  }
  KruppaResult r;
  r.iterations = iterations;
  r.residual = std::sqrt(Cost(Fs, p) / (6.0 * static_cast<double>(Fs.size())));
  Eigen::Matrix3d An;
  An << p[0], p[2], p[3], 0.0, p[1] * p[0], p[4], 0.0, 0.0, 1.0;
  if (An(0, 0) < 0.0) An.col(0) *= -1.0;  // A diag(±1, ±1, 1) gives the same K
  if (An(1, 1) < 0.0) An.col(1) *= -1.0;
  r.A = Ni * An;
  if (2 * static_cast<int>(Fs.size()) < free) {
    r.status = "underconstrained: " + std::to_string(Fs.size()) + " F's give " +
               std::to_string(2 * Fs.size()) + " equations for " + std::to_string(free) +
               " free intrinsic parameters";
  } else if (!std::isfinite(r.residual) || !r.A.allFinite()) {
    r.status = "diverged";
  } else {
    r.status = "ok";
  }
  return r;
}

}  // namespace stratview
