#include "stratview/metric/upgrade.h"

#include <ceres/ceres.h>

#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "stratview/affine/affine_calibration.h"
#include "stratview/base/ceres_solver.h"
#include "stratview/base/check.h"
#include "stratview/base/quiet_ceres.h"
#include "stratview/camera/camera.h"
#include "stratview/projective/multi_view.h"
#include "stratview/projective/two_view.h"

namespace stratview {

namespace {

template <typename T>
T ModulusResidualT(const T H[9]) {  // row-major
  const T c2 = H[0] + H[4] + H[8];
  const T c1 = H[0] * H[4] - H[1] * H[3] + H[0] * H[8] - H[2] * H[6] + H[4] * H[8] - H[5] * H[7];
  const T c0 = H[0] * (H[4] * H[8] - H[5] * H[7]) - H[1] * (H[3] * H[8] - H[5] * H[6]) +
               H[2] * (H[3] * H[7] - H[4] * H[6]);
  T n2 = T(0);
  for (int k = 0; k < 9; ++k) n2 += H[k] * H[k];
  using std::abs;
  using std::sqrt;
  return (c2 * c2 * c2 * c0 - c1 * c1 * c1) / (abs(c0) * n2 * sqrt(n2) + T(1e-300));
}

// H∞0j(v) = M_j − t_j vᵀ, row-major.
template <typename T>
void H0j(const Matrix3x4d& C, const T* v, T out[9]) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out[3 * r + c] = T(C(r, c)) - T(C(r, 3)) * v[c];
}

template <typename T>
void Adjugate(const T a[9], T out[9]) {
  out[0] = a[4] * a[8] - a[5] * a[7];
  out[1] = a[2] * a[7] - a[1] * a[8];
  out[2] = a[1] * a[5] - a[2] * a[4];
  out[3] = a[5] * a[6] - a[3] * a[8];
  out[4] = a[0] * a[8] - a[2] * a[6];
  out[5] = a[2] * a[3] - a[0] * a[5];
  out[6] = a[3] * a[7] - a[4] * a[6];
  out[7] = a[1] * a[6] - a[0] * a[7];
  out[8] = a[0] * a[4] - a[1] * a[3];
}

struct ModulusCost {
  ModulusCost(const Matrix3x4d& Ci, const Matrix3x4d& Cj, bool from_first)
      : Ci_(Ci), Cj_(Cj), from_first_(from_first) {}
  template <typename T>
  bool operator()(const T* v, T* residual) const {
    T Hj[9];
    H0j(Cj_, v, Hj);
    if (from_first_) {
      residual[0] = ModulusResidualT(Hj);
      return true;
    }
    T Hi[9], adj[9], H[9];
    H0j(Ci_, v, Hi);
    Adjugate(Hi, adj);  // H_ij ∼ H_0j H_0i⁻¹ ∼ H_0j adj(H_0i)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        H[3 * r + c] = Hj[3 * r] * adj[c] + Hj[3 * r + 1] * adj[3 + c] + Hj[3 * r + 2] * adj[6 + c];
    residual[0] = ModulusResidualT(H);
    return true;
  }
  Matrix3x4d Ci_, Cj_;
  bool from_first_;
};

}  // namespace

std::vector<Eigen::Matrix3d> InfinityHomographiesFromFirst(const CanonicalNView& c,
                                                           const Eigen::Vector3d& v) {
  std::vector<Eigen::Matrix3d> H;
  for (size_t j = 1; j < c.cameras.size(); ++j)
    H.push_back(c.cameras[j].leftCols<3>() - c.cameras[j].col(3) * v.transpose());
  return H;
}

std::optional<CalibrationResult> TryCalibrateFromPlane(const CanonicalNView& c,
                                                       const Eigen::Vector3d& v,
                                                       const CalibrationOptions& options) {
  const std::vector<Eigen::Matrix3d> H = InfinityHomographiesFromFirst(c, v);
  for (const auto& h : H)
    if (!IsNonSingularHomography(h)) return std::nullopt;
  return CalibrateFromInfinityHomographies(H, options);
}

Eigen::Matrix4d UpgradeHomography(const CanonicalNView& c, const Eigen::Vector3d& v,
                                  const Eigen::Matrix3d& A) {
  Eigen::Matrix4d TP = Eigen::Matrix4d::Identity();
  TP.block<1, 3>(3, 0) = -v.transpose();
  Eigen::Matrix4d TA = Eigen::Matrix4d::Identity();
  TA.topLeftCorner<3, 3>() = A;
  return c.T.inverse() * TP * TA;
}

double ModulusResidual(const Eigen::Matrix3d& H) {
  CheckFinite(H, "H");
  STRATVIEW_CHECK(H.norm() > 0.0, "H is the zero matrix");
  double h[9];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) h[3 * r + c] = H(r, c);
  const double r = ModulusResidualT(h);
  return H.determinant() == 0.0 ? std::numeric_limits<double>::infinity() : r;
}

void PlaneAtInfinityOptions::Check() const {
  STRATVIEW_CHECK(num_starts > 0, "num_starts must be positive");
  STRATVIEW_CHECK(stop_after_solutions > 0, "stop_after_solutions must be positive");
  CheckPositive(accept_residual, "accept_residual");
  STRATVIEW_CHECK(min_starts_noisy >= 0, "min_starts_noisy must be ≥ 0");
  STRATVIEW_CHECK(max_starts_without_plane >= 0, "max_starts_without_plane must be ≥ 0");
  STRATVIEW_CHECK(max_candidates > 0, "max_candidates must be positive");
  STRATVIEW_CHECK(max_search_views == 0 || max_search_views >= 3,
                  "max_search_views must be 0 or ≥ 3");
  STRATVIEW_CHECK(max_moduli_ratio == 0.0 || max_moduli_ratio >= 1.0,
                  "max_moduli_ratio must be 0 or ≥ 1, got " << max_moduli_ratio);
}

ModulusSolution LocatePlaneAtInfinityModulus(const Matrix34dList& Ps,
                                             const PlaneAtInfinityOptions& options) {
  options.Check();
  STRATVIEW_CHECK(Ps.size() >= 3,
                  "the modulus constraint needs at least 3 views (constant "
                  "intrinsics), got "
                      << Ps.size());
  for (const auto& P : Ps) CheckFiniteCamera(P, "camera");
  const CanonicalNView can0 = CanonicalProjectiveNView(Ps);
  const int n = static_cast<int>(Ps.size());
  // Common diagonal similarity D (Osborne balancing over all M_j): conjugating every H∞ by D
  // keeps its eigenvalues, so the modulus constraint is unchanged, while pixel-unit H∞'s (entries
  // spanning ~6 orders of magnitude) become well scaled. C′_j = D C_j diag(D⁻¹, 1), v = D v′.
  Eigen::Vector3d dbal = Eigen::Vector3d::Ones();
  for (int iter = 0; iter < 20; ++iter) {
    for (int k = 0; k < 3; ++k) {
      double row = 0.0, col = 0.0;
      for (int j = 1; j < n; ++j) {
        Eigen::Matrix3d M =
            dbal.asDiagonal() * can0.cameras[j].leftCols<3>() * dbal.cwiseInverse().asDiagonal();
        row += M.row(k).squaredNorm() - M(k, k) * M(k, k);
        col += M.col(k).squaredNorm() - M(k, k) * M(k, k);
      }
      if (row > 0.0 && col > 0.0) dbal(k) *= std::pow(col / row, 0.25);
    }
  }
  CanonicalNView can = can0;
  for (auto& C : can.cameras) {
    Matrix3x4d Cb;
    Cb.leftCols<3>() = dbal.asDiagonal() * C.leftCols<3>() * dbal.cwiseInverse().asDiagonal();
    Cb.col(3) = dbal.asDiagonal() * C.col(3);
    C = Cb / Cb.norm();
  }
  std::mt19937_64 rng(options.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  // Scale of plausible v: r∞N-like, of the size of ‖M‖/‖t‖ of the second canonical camera.
  const double base = can.cameras[1].leftCols<3>().norm() / can.cameras[1].col(3).norm();
  ModulusSolution best;
  best.residual = std::numeric_limits<double>::infinity();
  best.status = "no start converged to a plane giving a positive definite K";
  struct Local {
    Eigen::Vector3d v;  // balanced canonical frame
    double residual;
    int hits;
  };
  std::vector<Local> found;  // sorted by residual
  const ScopedQuietCeresLog quiet;
  std::vector<Eigen::Vector3d> seeds;  // balanced canonical frame
  for (const auto& plane : options.initial_planes) {
    CheckFinite(plane, "initial plane");
    const Eigen::Vector4d pc = can0.T.inverse().transpose() * plane;
    if (!(std::abs(pc(3)) > 1e-12 * pc.norm())) continue;  // through the first centre
    seeds.push_back(dbal.cwiseInverse().asDiagonal() * Eigen::Vector3d(pc.head<3>() / pc(3)));
  }
  // LM on the modulus residuals of every pair of `views` (view 0 first), from *v; the RMS. With
  // `chain`, only the pairs (0, j) and (j−1, j) of consecutive views: O(n) pairs, not O(n²) — the
  // polish of a long sequence (1000 views: 499 500 pairs, 1.7 s of the 1.9 s stage).
  auto solve = [&](const std::vector<int>& views, Eigen::Vector3d* v, int iterations = 200,
                   bool chain = false) {
    ceres::Problem problem;
    int residuals = 0;
    for (size_t b = 1; b < views.size(); ++b) {
      const int j = views[b];
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<ModulusCost, 1, 3>(
                                   new ModulusCost(can.cameras[0], can.cameras[j], true)),
                               nullptr, v->data());
      ++residuals;
      for (size_t a = chain && b > 1 ? b - 1 : 1; a < b; ++a) {
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<ModulusCost, 1, 3>(
                                     new ModulusCost(can.cameras[views[a]], can.cameras[j], false)),
                                 nullptr, v->data());
        ++residuals;
      }
    }
    const ceres::Solver::Options so = SmallDenseOptions(iterations, 1e-16, 1e-16, 1e-20);
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    return std::sqrt(2.0 * summary.final_cost / residuals);
  };
  // The multi-start runs on the pairs of at most max_search_views views spread evenly over the
  // sequence (O(n²) pairs per start otherwise); its local minima are then polished on all pairs.
  std::vector<int> all(n), screen;
  for (int j = 0; j < n; ++j) all[j] = j;
  if (options.max_search_views <= 0 || n <= options.max_search_views) {
    screen = all;
  } else {
    for (int k = 0; k < options.max_search_views; ++k)
      screen.push_back(static_cast<int>(
          std::lround(static_cast<double>(k) * (n - 1) / (options.max_search_views - 1))));
  }
  const bool polish = screen.size() < all.size();
  // Whether the moduli of every H∞0j(v), j in `views`, are within max_moduli_ratio.
  auto equal_moduli = [&](const Eigen::Vector3d& v, const std::vector<int>& views) {
    if (options.max_moduli_ratio <= 0.0) return true;
    const std::vector<Eigen::Matrix3d> H = InfinityHomographiesFromFirst(can, v);
    for (int j : views)
      if (j > 0 && !(InfinityHomographyModuliSpread(H[j - 1]) <= options.max_moduli_ratio))
        return false;
    return true;
  };
  const int total_starts = options.num_starts + static_cast<int>(seeds.size());
  for (int s = 0; s < total_starts; ++s) {
    const int r = s - static_cast<int>(seeds.size());  // index among the random starts
    // Exact data: the best plane reached repeatedly. Noisy data: min_starts_noisy random starts
    // after the seeds once one reached an admissible plane (whether or not the starts since did),
    // the local minima found so far kept; none reached: max_starts_without_plane, if set.
    if (!found.empty()) {
      const Local& top = found.front();
      if ((top.hits >= options.stop_after_solutions && top.residual < options.accept_residual) ||
          (top.residual >= options.accept_residual && r >= options.min_starts_noisy))
        break;
    } else if (options.max_starts_without_plane > 0 && r >= options.max_starts_without_plane) {
      break;
    }
    ++best.starts_tried;
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    if (r < 0) {
      v = seeds[s];
    } else if (r > 0) {
      // Log-uniform scales over six decades around the size of the canonical cameras.
      const double scale =
          base * std::pow(10.0, std::uniform_real_distribution<double>(-3.0, 3.0)(rng));
      v = scale * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    }
    const double rms = solve(screen, &v);
    if (!std::isfinite(rms) || !v.allFinite()) continue;
    // Keep only planes that give a positive definite K (the consistency gate is left to the
    // caller for noisy data: a 1e-3 relative residual is a noise-free criterion).
    CalibrationOptions copt;
    copt.max_residual = 1e6;
    // None: a singular H∞ — v is a plane through a centre, not the plane at infinity.
    const std::optional<CalibrationResult> cal = TryCalibrateFromPlane(can, v, copt);
    if (!cal || cal->best < 0) continue;
    if (!equal_moduli(v, screen)) {
      ++best.starts_unequal_moduli;
      continue;
    }
    ++best.starts_converged;
    bool merged = false;
    for (auto& l : found)
      if ((l.v - v).norm() <= 1e-4 * std::max(l.v.norm(), v.norm())) {
        ++l.hits;
        if (rms < l.residual) l.residual = rms, l.v = v;
        merged = true;
        break;
      }
    if (!merged) found.push_back({v, rms, 1});
    // A seeded start (e.g. the dual quadric's plane) that converges to an exact solution is
    // trusted as if it had been reached repeatedly.
    if (options.trust_initial_planes && r < 0 && rms < options.accept_residual)
      for (auto& l : found)
        if ((l.v - v).norm() <= 1e-4 * std::max(l.v.norm(), v.norm()))
          l.hits = std::max(l.hits, options.stop_after_solutions);
    std::stable_sort(found.begin(), found.end(),
                     [](const Local& a, const Local& b) { return a.residual < b.residual; });
  }
  if (polish) {
    // Each local minimum of the screening pairs, refined on all pairs (still with a PD K).
    std::vector<Local> refined;
    auto admissible = [&](const Eigen::Vector3d& v) {
      CalibrationOptions copt;
      copt.max_residual = 1e6;
      const std::optional<CalibrationResult> cal = TryCalibrateFromPlane(can, v, copt);
      return cal && cal->best >= 0 && equal_moduli(v, all);
    };
    for (Local l : found) {
      if (static_cast<int>(refined.size()) >= 4 * options.max_candidates) break;
      // The polished minimum, or the screening one (all-pairs residual, no iterations) when
      // polishing leaves the region of positive definite K.
      Eigen::Vector3d v = l.v;
      const double polished = solve(all, &v, 200, true);
      if (std::isfinite(polished) && v.allFinite() && admissible(v)) {
        l.v = v, l.residual = polished;
      } else {
        l.residual = solve(all, &l.v, 0, true);
        if (!std::isfinite(l.residual)) continue;
      }
      bool merged = false;
      for (auto& q : refined)
        if ((q.v - l.v).norm() <= 1e-4 * std::max(q.v.norm(), l.v.norm())) {
          q.hits += l.hits, merged = true;
          if (l.residual < q.residual) q.residual = l.residual, q.v = l.v;
          break;
        }
      if (!merged) refined.push_back(l);
    }
    std::stable_sort(refined.begin(), refined.end(),
                     [](const Local& a, const Local& b) { return a.residual < b.residual; });
    found = refined;
  }
  for (const auto& l : found) {
    if (static_cast<int>(best.candidates.size()) >= options.max_candidates) break;
    const Eigen::Vector3d v0 = dbal.asDiagonal() * l.v;  // back to the unbalanced canonical frame
    PlaneCandidate c;
    c.plane = (can.T.transpose() * Eigen::Vector4d(v0.x(), v0.y(), v0.z(), 1.0)).normalized();
    c.residual = l.residual;
    c.hits = l.hits;
    best.candidates.push_back(c);
  }
  if (best.candidates.empty() && best.starts_unequal_moduli > 0) {
    std::ostringstream os;
    os << "no start converged to a plane at infinity: " << best.starts_unequal_moduli
       << " reached minima whose H∞ eigenvalue moduli differ by more than max_moduli_ratio "
       << options.max_moduli_ratio << " (spurious roots of the modulus polynomial)";
    best.status = os.str();
  }
  if (best.candidates.empty() && options.max_starts_without_plane > 0 &&
      best.starts_tried < total_starts)
    best.status += "; gave up after " + std::to_string(options.max_starts_without_plane) +
                   " random starts (max_starts_without_plane)";
  if (!best.candidates.empty()) {
    best.plane = best.candidates[0].plane;
    best.residual = best.candidates[0].residual;
    if (best.residual < options.accept_residual) {
      best.status = "ok";
    } else {
      std::ostringstream os;
      os << "approximate: best modulus residual " << best.residual << " ≥ accept_residual "
         << options.accept_residual << " (noisy data; verify by metric bundle adjustment)";
      best.status = os.str();
    }
  }
  return best;
}

MetricUpgrade UpgradeWithPlaneAtInfinity(const Matrix34dList& Ps, const Eigen::Vector4d& plane,
                                         const CalibrationOptions& options) {
  STRATVIEW_CHECK(Ps.size() >= 2, "at least two cameras are needed");
  CheckFinite(plane, "plane");
  for (const auto& P : Ps) CheckFiniteCamera(P, "camera");
  const CanonicalNView can = CanonicalProjectiveNView(Ps);
  const Eigen::Vector4d pc = can.T.inverse().transpose() * plane;  // plane in the canonical frame
  STRATVIEW_CHECK(std::abs(pc(3)) > 1e-12 * pc.norm(),
                  "the plane passes through the first optical centre: it cannot be at infinity");
  const Eigen::Vector3d v = pc.head<3>() / pc(3);
  MetricUpgrade u;
  u.plane_at_infinity = plane.normalized();
  u.calibration = CalibrateFromInfinityHomographies(InfinityHomographiesFromFirst(can, v), options);
  if (u.calibration.best < 0) {
    u.status = "calibration failed: " + u.calibration.status;
    return u;
  }
  const Eigen::Matrix3d A = u.calibration.candidates[u.calibration.best].A;
  u.H = UpgradeHomography(can, v, A);
  for (const auto& P : Ps) {
    u.cameras.push_back(P * u.H);
    u.A.push_back(DecomposeCamera(u.cameras.back()).A);
  }
  u.status = "ok";
  return u;
}

MetricUpgrade UpgradeConstantIntrinsics(const Matrix34dList& Ps,
                                        const PlaneAtInfinityOptions& options) {
  const ModulusSolution m = LocatePlaneAtInfinityModulus(Ps, options);
  if (m.status != "ok") {
    MetricUpgrade u;
    u.status = "plane at infinity not found: " + m.status;
    return u;
  }
  return UpgradeWithPlaneAtInfinity(Ps, m.plane);
}

}  // namespace stratview
