#include "stratview/metric/kruppa.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "stratview/base/check.h"
#include "stratview/base/decompositions.h"
#include "stratview/camera/camera.h"

namespace stratview {

bool IsNonSingularHomography(const Eigen::Matrix3d& H) {
  if (!H.allFinite()) return false;
  const double d = H.determinant();
  return std::abs(d) > 1e-14 * std::pow(H.norm(), 3) && d != 0.0;
}

namespace {

Eigen::Matrix3d NormalizeDet(const Eigen::Matrix3d& H) {
  CheckFinite(H, "H_inf");
  STRATVIEW_CHECK(IsNonSingularHomography(H), "H_inf is singular: not an infinity homography");
  return H / std::cbrt(H.determinant());
}

// Symmetric K ↔ 6-vector (k00, k01, k02, k11, k12, k22).
Eigen::Matrix3d FromVec(const Eigen::Matrix<double, 6, 1>& k) {
  Eigen::Matrix3d K;
  K << k(0), k(1), k(2), k(1), k(3), k(4), k(2), k(4), k(5);
  return K;
}

double Residual(const std::vector<Eigen::Matrix3d>& Hn, const Eigen::Matrix3d& K) {
  double r = 0.0;
  for (const auto& H : Hn) r = std::max(r, (H * K * H.transpose() - K).norm() / K.norm());
  return r;
}

CalibrationCandidate MakeCandidate(const std::vector<Eigen::Matrix3d>& Hn, Eigen::Matrix3d K,
                                   double constraint_residual, double max_residual) {
  CalibrationCandidate c;
  if (std::abs(K(2, 2)) > 1e-300) K /= K(2, 2);
  c.K = K;
  c.residual = Residual(Hn, K) + constraint_residual;
  if (!(c.residual <= max_residual)) {
    c.degenerate = true;
    c.reason = "inconsistent: max ‖H K Hᵀ − K‖/‖K‖ = " + std::to_string(c.residual) + " > " +
               std::to_string(max_residual) +
               " (intrinsics not constant, or wrong infinity homographies)";
    return c;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(0.5 * (K + K.transpose()));
  const Eigen::Vector3d ev = es.eigenvalues();
  if (!(ev.minCoeff() > 1e-12 * ev.cwiseAbs().maxCoeff())) {
    c.degenerate = true;
    c.reason = ev.minCoeff() < 0.0 ? "K is not positive definite" : "K is rank-deficient";
    return c;
  }
  if (const std::optional<Eigen::Matrix3d> A = TryIntrinsicsFromKruppa(K, &c.reason))
    c.A = *A;
  else
    c.degenerate = true;
  return c;
}

// Real roots t of a t² + b t + c = 0 (a may vanish).
std::vector<double> RealRoots(double a, double b, double c) {
  const double scale = std::max({std::abs(a), std::abs(b), std::abs(c)});
  if (scale == 0.0) return {};
  a /= scale, b /= scale, c /= scale;
  if (std::abs(a) < 1e-14) {
    if (std::abs(b) < 1e-14) return {};
    return {-c / b};
  }
  const double disc = b * b - 4 * a * c;
  if (disc < -1e-14) return {};
  const double sq = std::sqrt(std::max(0.0, disc));
  const double q = -0.5 * (b + (b >= 0 ? sq : -sq));
  std::vector<double> roots = {q / a};
  if (q != 0.0) roots.push_back(c / q);
  return roots;
}

// Homogeneous quadratic constraint g(K) = 0 on K = K1 + t K2, as coefficients in t.
template <typename G>
Eigen::Vector3d QuadraticCoefficients(const Eigen::Matrix3d& K1, const Eigen::Matrix3d& K2, G g) {
  // g is quadratic in K: sample at t = −1, 0, 1.
  const double gm = g(K1 - K2), g0 = g(K1), gp = g(K1 + K2);
  return Eigen::Vector3d(0.5 * (gp + gm) - g0, 0.5 * (gp - gm), g0);
}

double SkewConstraint(const Eigen::Matrix3d& K) { return K(0, 1) * K(2, 2) - K(0, 2) * K(1, 2); }
// With zero skew: fx² = K00 − K02², fy² = K11 − K12² (K22 = 1), homogenised.
double AspectConstraint(const Eigen::Matrix3d& K) {
  return (K(0, 0) * K(2, 2) - K(0, 2) * K(0, 2)) - (K(1, 1) * K(2, 2) - K(1, 2) * K(1, 2));
}

}  // namespace

Eigen::Matrix3d UpdateCalibration(const Eigen::Matrix3d& A, const Eigen::Matrix3d& H_inf) {
  const Eigen::Matrix3d K = KruppaFromIntrinsics(A);
  const Eigen::Matrix3d H = NormalizeDet(H_inf);
  return IntrinsicsFromKruppa(H * K * H.transpose());
}

void CalibrationOptions::Check() const {
  CheckPositive(null_space_tol, "null_space_tol");
  CheckPositive(max_residual, "max_residual");
  STRATVIEW_CHECK(family_dimension == 0 || family_dimension == 2,
                  "family_dimension must be 0 (auto) or 2");
  if (principal_point) CheckFinite(*principal_point, "principal_point");
}

CalibrationResult CalibrateFromInfinityHomographies(const std::vector<Eigen::Matrix3d>& H,
                                                    const CalibrationOptions& options) {
  options.Check();
  STRATVIEW_CHECK(!H.empty(), "at least one infinity homography is needed");
  std::vector<Eigen::Matrix3d> Hn;
  for (const auto& h : H) Hn.push_back(NormalizeDet(h));
  // Linear system: for each H, the 6 independent entries of H K Hᵀ − K.
  Eigen::MatrixXd M(6 * static_cast<int>(Hn.size()), 6);
  for (size_t h = 0; h < Hn.size(); ++h) {
    for (int k = 0; k < 6; ++k) {
      Eigen::Matrix<double, 6, 1> e = Eigen::Matrix<double, 6, 1>::Zero();
      e(k) = 1.0;
      const Eigen::Matrix3d E = FromVec(e);
      const Eigen::Matrix3d D = Hn[h] * E * Hn[h].transpose() - E;
      M.block<6, 1>(6 * static_cast<int>(h), k) << D(0, 0), D(0, 1), D(0, 2), D(1, 1), D(1, 2),
          D(2, 2);
    }
  }
  // Equilibrate the columns (K entries span f² … 1) before the SVD.
  Eigen::Matrix<double, 6, 1> d;
  for (int k = 0; k < 6; ++k) {
    const double n = M.col(k).norm();
    d(k) = n > 0.0 ? 1.0 / n : 1.0;
  }
  const Eigen::MatrixXd Ms = M * d.asDiagonal();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Ms, Eigen::ComputeFullV);
  const Eigen::VectorXd s = svd.singularValues();
  int null_dim = 0;
  for (int k = 0; k < 6; ++k)
    if (k >= s.size() || s(k) <= options.null_space_tol * s(0)) ++null_dim;
  if (s(0) == 0.0) null_dim = 6;
  if (options.family_dimension == 2 && null_dim < 2) null_dim = 2;  // known parallel axes (noisy)
  CalibrationResult r;
  for (int k = 6 - std::max(null_dim, 1); k < 6; ++k)
    r.family.push_back(FromVec(d.asDiagonal() * svd.matrixV().col(k)));

  auto finish = [&](const std::string& status, CalibrationOutcome outcome) {
    std::stable_sort(r.candidates.begin(), r.candidates.end(),
                     [](const CalibrationCandidate& a, const CalibrationCandidate& b) {
                       if (a.degenerate != b.degenerate) return !a.degenerate;
                       return a.residual < b.residual;
                     });
    r.best = (!r.candidates.empty() && !r.candidates[0].degenerate) ? 0 : -1;
    r.status = r.best >= 0 ? status : (r.candidates.empty() ? status : "no valid root");
    r.outcome = r.best >= 0 || r.candidates.empty() ? outcome : CalibrationOutcome::kNoValidRoot;
    return r;
  };

  if (null_dim >= 4) {
    r.outcome = CalibrationOutcome::kPureTranslation;
    r.status = "pure translation (H_inf = I): no constraint on the intrinsics";
    return r;
  }
  if (null_dim <= 1) {
    r.candidates.push_back(MakeCandidate(Hn, r.family.back(), 0.0, options.max_residual));
    return finish("ok", CalibrationOutcome::kOk);
  }
  if (null_dim == 3) {
    r.outcome = CalibrationOutcome::kUnderconstrained;
    r.status = "underconstrained: a three-dimensional family of solutions";
    return r;
  }
  // One-parameter family K = K1 + t K2 (plus K2 alone, t → ∞).
  const Eigen::Matrix3d K1 = r.family[0], K2 = r.family[1];
  const std::string family_status = "one-parameter family (one motion or parallel rotation axes)";
  const bool any_constraint = options.zero_skew || options.square_pixels || options.principal_point;
  if (!any_constraint) {
    r.outcome = CalibrationOutcome::kOneParameterFamily;
    r.status = family_status + "; add zero_skew, square_pixels or principal_point";
    return r;
  }
  std::vector<double> ts;
  if (options.principal_point) {
    // K02 − u0 K22 = 0 and K12 − v0 K22 = 0: linear in t, least squares.
    const Eigen::Vector2d pp = *options.principal_point;
    const Eigen::Vector2d a(K2(0, 2) - pp(0) * K2(2, 2), K2(1, 2) - pp(1) * K2(2, 2));
    const Eigen::Vector2d b(K1(0, 2) - pp(0) * K1(2, 2), K1(1, 2) - pp(1) * K1(2, 2));
    if (a.squaredNorm() > 0.0) ts.push_back(-a.dot(b) / a.squaredNorm());
  }
  if (options.zero_skew || options.square_pixels) {
    const Eigen::Vector3d q = QuadraticCoefficients(K1, K2, SkewConstraint);
    for (double t : RealRoots(q(0), q(1), q(2))) ts.push_back(t);
  }
  if (options.square_pixels) {
    const Eigen::Vector3d q = QuadraticCoefficients(K1, K2, AspectConstraint);
    for (double t : RealRoots(q(0), q(1), q(2))) ts.push_back(t);
  }
  for (double t : ts) {
    const Eigen::Matrix3d K = K1 + t * K2;
    const Eigen::Matrix3d Kn = std::abs(K(2, 2)) > 1e-300 ? Eigen::Matrix3d(K / K(2, 2)) : K;
    double cres = 0.0;
    const double scale = Kn.norm();
    if (options.zero_skew || options.square_pixels) cres += std::abs(SkewConstraint(Kn)) / scale;
    if (options.square_pixels) cres += std::abs(AspectConstraint(Kn)) / scale;
    if (options.principal_point) {
      cres += (Eigen::Vector2d(Kn(0, 2), Kn(1, 2)) - *options.principal_point).norm() /
              std::sqrt(scale);
    }
    r.candidates.push_back(MakeCandidate(Hn, Kn, cres, options.max_residual));
  }
  return finish(family_status + ", resolved by the constraints",
                CalibrationOutcome::kOneParameterFamily);
}

CalibrationSequence PropagateCalibration(const Eigen::Matrix3d& A0,
                                         const std::vector<Eigen::Matrix3d>& H_inf_from_first,
                                         double change_tol, double moduli_tol) {
  CheckFinite(A0, "A0");
  CheckPositive(change_tol, "change_tol");
  CheckPositive(moduli_tol, "moduli_tol");
  const Eigen::Matrix3d K0 = KruppaFromIntrinsics(A0);
  CalibrationSequence s;
  s.A.push_back(IntrinsicsFromKruppa(K0));
  s.changed.push_back(false);
  s.moduli_equal.push_back(true);
  s.segments.push_back(0);
  Eigen::Matrix3d H_prev = Eigen::Matrix3d::Identity();
  for (size_t i = 0; i < H_inf_from_first.size(); ++i) {
    const Eigen::Matrix3d H = NormalizeDet(H_inf_from_first[i]);
    s.A.push_back(IntrinsicsFromKruppa(H * K0 * H.transpose()));
    const Eigen::Matrix3d& Ap = s.A[s.A.size() - 2];
    const Eigen::Matrix3d& Ai = s.A.back();
    const bool changed = (Ai - Ap).cwiseAbs().maxCoeff() > change_tol * Ap.cwiseAbs().maxCoeff();
    s.changed.push_back(changed);
    const Eigen::Matrix3d Hstep = H * H_prev.inverse();  // H∞(i−1)i
    const Eigen::Matrix3d Hs = Hstep / std::cbrt(Hstep.determinant());
    Eigen::EigenSolver<Eigen::Matrix3d> es(Hs);
    s.moduli_equal.push_back((es.eigenvalues().cwiseAbs().array() - 1.0).abs().maxCoeff() <=
                             moduli_tol);
    if (changed) s.segments.push_back(static_cast<int>(s.A.size()) - 1);
    H_prev = H;
  }
  return s;
}

}  // namespace stratview
