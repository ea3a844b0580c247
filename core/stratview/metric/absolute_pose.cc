#include "stratview/metric/absolute_pose.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <limits>

#include "stratview/base/ceres_solver.h"
#include "stratview/base/check.h"
#include "stratview/base/quiet_ceres.h"
#include "stratview/base/ransac.h"
#include "stratview/camera/distortion.h"

namespace stratview {

void AbsolutePoseOptions::Check() const {
  STRATVIEW_CHECK(max_error > 0.0 && std::isfinite(max_error), "max_error must be positive");
  STRATVIEW_CHECK(confidence > 0.0 && confidence < 1.0, "confidence must be in (0, 1)");
  STRATVIEW_CHECK(min_iterations >= 1 && max_iterations >= min_iterations,
                  "need 1 ≤ min_iterations ≤ max_iterations");
}

namespace {

using Poly = std::vector<double>;  // coefficients, lowest degree first

Poly Mul(const Poly& a, const Poly& b) {
  Poly c(a.size() + b.size() - 1, 0.0);
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = 0; j < b.size(); ++j) c[i + j] += a[i] * b[j];
  return c;
}

Poly Add(Poly a, const Poly& b, double s = 1.0) {
  if (a.size() < b.size()) a.resize(b.size(), 0.0);
  for (size_t i = 0; i < b.size(); ++i) a[i] += s * b[i];
  return a;
}

double Eval(const Poly& p, double x) {
  double y = 0.0;
  for (size_t i = p.size(); i-- > 0;) y = y * x + p[i];
  return y;
}

// Real roots (companion matrix eigenvalues, each polished by Newton's method).
std::vector<double> RealRoots(Poly p) {
  double scale = 0.0;
  for (double c : p) scale = std::max(scale, std::abs(c));
  if (!(scale > 0.0)) return {};
  while (p.size() > 1 && std::abs(p.back()) <= 1e-14 * scale) p.pop_back();
  const int deg = static_cast<int>(p.size()) - 1;
  if (deg < 1) return {};
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(deg, deg);
  for (int i = 0; i < deg; ++i) C(0, i) = -p[deg - 1 - i] / p[deg];
  for (int i = 1; i < deg; ++i) C(i, i - 1) = 1.0;
  Eigen::EigenSolver<Eigen::MatrixXd> es(C, false);
  Poly dp(deg);
  for (int i = 1; i <= deg; ++i) dp[i - 1] = i * p[i];
  std::vector<double> roots;
  for (int i = 0; i < deg; ++i) {
    const std::complex<double> z = es.eigenvalues()(i);
    if (std::abs(z.imag()) > 1e-6 * (1.0 + std::abs(z.real()))) continue;
    double x = z.real();
    for (int it = 0; it < 5; ++it) {
      const double d = Eval(dp, x);
      if (d == 0.0) break;
      x -= Eval(p, x) / d;
    }
    roots.push_back(x);
  }
  return roots;
}

// R, t with Y_i = R X_i + t for three point pairs (Kabsch; exact for consistent data).
AbsolutePose AlignPoints(const Vector3dList& X, const Vector3dList& Y) {
  const Eigen::Vector3d cx = (X[0] + X[1] + X[2]) / 3.0, cy = (Y[0] + Y[1] + Y[2]) / 3.0;
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (int i = 0; i < 3; ++i) H += (Y[i] - cy) * (X[i] - cx).transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0) S(2, 2) = -1.0;
  AbsolutePose p;
  p.R = svd.matrixU() * S * svd.matrixV().transpose();
  p.t = cy - p.R * cx;
  return p;
}

// Pixel residual of a pose block [ω, t] for a fixed point, intrinsics and distortion.
struct PoseCost {
  PoseCost(const Eigen::Matrix3d& A, const Eigen::Vector4d& d, const Eigen::Vector3d& X,
           const Eigen::Vector2d& x)
      : A_(A), d_(d), X_(X), x_(x) {}
  template <typename T>
  bool operator()(const T* pose, T* r) const {
    const T X[3] = {T(X_(0)), T(X_(1)), T(X_(2))};
    T p[3];
    ceres::AngleAxisRotatePoint(pose, X, p);
    for (int i = 0; i < 3; ++i) p[i] += pose[3 + i];
    const T d[4] = {T(d_(0)), T(d_(1)), T(d_(2)), T(d_(3))};
    T u, v;
    Distort(d, p[0] / p[2], p[1] / p[2], &u, &v);
    r[0] = A_(0, 0) * u + A_(0, 1) * v + A_(0, 2) - x_(0);
    r[1] = A_(1, 1) * v + A_(1, 2) - x_(1);
    return true;
  }
  Eigen::Matrix3d A_;
  Eigen::Vector4d d_;
  Eigen::Vector3d X_;
  Eigen::Vector2d x_;
};

double PixelError(const Eigen::Matrix3d& A, const Eigen::Vector4d& d, const AbsolutePose& p,
                  const Eigen::Vector3d& X, const Eigen::Vector2d& x) {
  const Eigen::Vector3d Y = p.R * X + p.t;
  if (!(Y(2) > 0.0)) return std::numeric_limits<double>::infinity();
  const double e = (ProjectWithDistortion(A, d, Y) - x).norm();
  return std::isfinite(e) ? e : std::numeric_limits<double>::infinity();
}

AbsolutePose Refine(const Eigen::Matrix3d& A, const Eigen::Vector4d& d, const AbsolutePose& start,
                    const Vector3dList& X, const Vector2dList& x, const std::vector<bool>& use) {
  double pose[6];
  ceres::RotationMatrixToAngleAxis(ceres::ColumnMajorAdapter3x3(start.R.data()), pose);
  for (int i = 0; i < 3; ++i) pose[3 + i] = start.t(i);
  ceres::Problem problem;
  for (size_t i = 0; i < X.size(); ++i)
    if (use[i])
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<PoseCost, 2, 6>(new PoseCost(A, d, X[i], x[i])), nullptr,
          pose);
  const ceres::Solver::Options so = SmallDenseOptions(50, 1e-12, 1e-12);
  ceres::Solver::Summary summary;
  {
    const ScopedQuietCeresLog quiet;
    ceres::Solve(so, &problem, &summary);
  }
  AbsolutePose p;
  ceres::AngleAxisToRotationMatrix(pose, ceres::ColumnMajorAdapter3x3(p.R.data()));
  p.t = Eigen::Vector3d(pose[3], pose[4], pose[5]);
  if (!p.R.allFinite() || !p.t.allFinite()) return start;
  return p;
}

}  // namespace

std::vector<AbsolutePose> P3P(const Vector3dList& bearings, const Vector3dList& X) {
  STRATVIEW_CHECK(bearings.size() == 3 && X.size() == 3, "P3P needs three bearings and points");
  Vector3dList f(3);
  for (int i = 0; i < 3; ++i) {
    CheckFinite(bearings[i], "bearings");
    CheckFinite(X[i], "X");
    const double n = bearings[i].norm();
    STRATVIEW_CHECK(n > 0.0, "a bearing vector is zero");
    f[i] = bearings[i] / n;
  }
  // Squared side lengths opposite each point and the cosines of the angles between the rays.
  const double a2 = (X[1] - X[2]).squaredNorm(), b2 = (X[0] - X[2]).squaredNorm(),
               c2 = (X[0] - X[1]).squaredNorm();
  const double scale = std::max({a2, b2, c2});
  const double area = (X[1] - X[0]).cross(X[2] - X[0]).norm();
  if (!(scale > 0.0) || !(area > 1e-10 * scale)) return {};  // collinear or coincident
  const double ca = f[1].dot(f[2]), cb = f[0].dot(f[2]), cg = f[0].dot(f[1]);
  // Depths s_i along f_i, s2 = u s1, s3 = v s1 (law of cosines):
  //   s1²(u² + v² − 2uv ca) = a²,  s1²(1 + v² − 2v cb) = b²,  s1²(1 + u² − 2u cg) = c².
  // Eliminating s1² and then u² gives u = N(v)/D(v) with
  //   N = (c² − a²)(1 + v² − 2v cb) − b²(1 − v²),  D = 2b²(v ca − cg),
  // and the third equation, times D², a quartic in v: b²(D² + N² − 2cg N D) − c² B D² = 0,
  // B = 1 + v² − 2v cb.
  const Poly B{1.0, -2.0 * cb, 1.0};
  const Poly N = Add(Mul({c2 - a2}, B), {-b2, 0.0, b2});
  const Poly D{-2.0 * b2 * cg, 2.0 * b2 * ca};
  const Poly D2 = Mul(D, D);
  const Poly quartic =
      Add(Mul({b2}, Add(Add(D2, Mul(N, N)), Mul(N, D), -2.0 * cg)), Mul(B, D2), -c2);
  std::vector<AbsolutePose> out;
  for (double v : RealRoots(quartic)) {
    if (!(v > 0.0)) continue;
    const double dv = Eval(D, v);
    if (std::abs(dv) <= 1e-12 * b2) continue;
    const double u = Eval(N, v) / dv;
    const double bv = Eval(B, v);
    if (!(u > 0.0) || !(bv > 0.0)) continue;
    const double s1 = std::sqrt(b2 / bv);
    const Vector3dList Y{s1 * f[0], u * s1 * f[1], v * s1 * f[2]};
    // The roots of the quartic solve all three equations unless introduced by the D² factor.
    const double r = std::abs((Y[1] - Y[2]).squaredNorm() - a2) +
                     std::abs((Y[0] - Y[2]).squaredNorm() - b2) +
                     std::abs((Y[0] - Y[1]).squaredNorm() - c2);
    if (!(r <= 1e-6 * scale)) continue;
    AbsolutePose p = AlignPoints(X, Y);
    if (p.R.allFinite() && p.t.allFinite()) out.push_back(p);
  }
  return out;
}

std::optional<AbsolutePoseResult> EstimateAbsolutePose(const Eigen::Matrix3d& A,
                                                       const Eigen::Vector4d& d,
                                                       const Vector3dList& X, const Vector2dList& x,
                                                       const AbsolutePoseOptions& options,
                                                       const std::optional<AbsolutePose>& initial) {
  options.Check();
  STRATVIEW_CHECK(X.size() == x.size(), "X and x must have the same size");
  STRATVIEW_CHECK(X.size() >= 4, "absolute pose needs at least 4 correspondences");
  CheckFinite(A, "A");
  CheckFinite(d, "distortion");
  STRATVIEW_CHECK(A(1, 0) == 0.0 && A(2, 0) == 0.0 && A(2, 1) == 0.0 && A(2, 2) == 1.0,
                  "A must be upper triangular with A(2,2) = 1");
  STRATVIEW_CHECK(std::abs(A(0, 0) * A(1, 1)) > 0.0, "A is singular");
  const int n = static_cast<int>(X.size());
  Vector3dList f(n);
  std::vector<bool> usable(n, true);
  const Eigen::Matrix3d Ai = A.inverse();
  for (int i = 0; i < n; ++i) {
    CheckFinite(X[i], "X");
    CheckFinite(x[i], "x");
    const Eigen::Vector2d ud = (Ai * x[i].homogeneous()).head<2>();
    const std::optional<Eigen::Vector2d> u = UndistortNormalized(d, ud);
    if (u)
      f[i] = u->homogeneous().normalized();
    else
      usable[i] = false, f[i] = ud.homogeneous().normalized();
  }
  auto classify = [&](const AbsolutePose& p, std::vector<bool>* in) {
    int count = 0;
    for (int i = 0; i < n; ++i) {
      (*in)[i] = PixelError(A, d, p, X[i], x[i]) <= options.max_error;
      count += (*in)[i];
    }
    return count;
  };
  AbsolutePoseResult res;
  std::vector<AbsolutePose> candidates;
  if (initial) {
    CheckFinite(initial->R, "initial R");
    CheckFinite(initial->t, "initial t");
    candidates.push_back(*initial);
  } else {
    RansacSettings s;
    s.confidence = options.confidence;
    s.min_iterations = options.min_iterations;
    s.max_iterations = options.max_iterations;
    s.msac = true;
    std::vector<AbsolutePose> models;
    // The last few best models: a planar scene has two poses that fit about as well (Schweighofer
    // & Pinz 2006); the sample's best may lie in the basin of the worse one, so each is refined.
    constexpr size_t kPool = 4;
    std::vector<AbsolutePose> pool;
    Vector3dList fb(3), Xb(3);
    const RansacOutcome ro = Ransac(
        n, 3, options.max_error, s,
        [&](const std::vector<int>& sub) {
          for (int k = 0; k < 3; ++k) {
            if (!usable[sub[k]]) return 0;
            fb[k] = f[sub[k]], Xb[k] = X[sub[k]];
          }
          models = P3P(fb, Xb);
          return static_cast<int>(models.size());
        },
        [&](int m, int i) { return PixelError(A, d, models[m], X[i], x[i]); },
        [&](int m) {
          pool.push_back(models[m]);
          if (pool.size() > kPool) pool.erase(pool.begin());
        });
    if (ro.num_inliers < 4) return std::nullopt;
    res.iterations = ro.iterations;
    candidates = pool;
  }
  const double t2 = options.max_error * options.max_error;
  auto truncated = [&](const AbsolutePose& p) {
    double c = 0.0;
    for (int i = 0; i < n; ++i) c += std::min(t2, std::pow(PixelError(A, d, p, X[i], x[i]), 2));
    return c;
  };
  double best_cost = std::numeric_limits<double>::infinity();
  for (const AbsolutePose& start : candidates) {
    AbsolutePose pose = start;
    std::vector<bool> inlier(n);
    int num = classify(pose, &inlier);
    for (int round = 0; options.refine && round < 3; ++round) {
      const AbsolutePose p = Refine(A, d, pose, X, x, inlier);
      std::vector<bool> in(n);
      const int count = classify(p, &in);
      if (count < num) break;  // the refinement did not help: keep the sample's pose
      const bool same = in == inlier;
      pose = p, inlier = std::move(in), num = count;
      if (same) break;
    }
    const double c = truncated(pose);
    if (num >= 4 && c < best_cost)
      best_cost = c, res.pose = pose, res.inlier = std::move(inlier), res.num_inliers = num;
  }
  if (res.num_inliers < 4) return std::nullopt;
  double sum = 0.0;
  for (int i = 0; i < n; ++i)
    if (res.inlier[i]) sum += std::pow(PixelError(A, d, res.pose, X[i], x[i]), 2);
  res.rms = std::sqrt(sum / std::max(1, res.num_inliers));
  return res;
}

}  // namespace stratview
