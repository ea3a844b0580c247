#include "stratview/metric/bundle_adjustment.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "stratview/base/random.h"
#include "stratview/camera/camera.h"
#include "stratview/metric/model_ladder.h"
#include "stratview/metric/reprojection_costs.h"
#include "stratview/metric/upgrade.h"
#include "testing/matchers.h"

namespace stratview {
namespace {

struct Scene {
  Eigen::Matrix3d A;
  Matrix34dList P;
  Vector3dList X;
  std::vector<Observation> obs;
};

Scene MakeScene(Random& rng, int views, int points, double sigma) {
  Scene s;
  s.A = rng.Intrinsics();
  s.A(0, 1) = 0.0;
  for (int i = 0; i < views; ++i) s.P.push_back(rng.CameraWithIntrinsics(s.A));
  for (int p = 0; p < points; ++p) {
    s.X.push_back(rng.PointNearOrigin().head<3>());
    for (int i = 0; i < views; ++i) {
      Eigen::Vector2d x = (s.P[i] * s.X.back().homogeneous()).hnormalized();
      x += Eigen::Vector2d(rng.Normal(0, sigma), rng.Normal(0, sigma));
      s.obs.push_back({i, p, x});
    }
  }
  return s;
}

TEST(BundleAdjustMetric, ReachesTheNoiseLevelAndRecoversSharedIntrinsics) {
  Random rng(121);
  for (int trial = 0; trial < 5; ++trial) {
    const Scene s = MakeScene(rng, 5, 60, 0.5);
    // Start from perturbed intrinsics and points.
    Matrix34dList P0;
    Eigen::Matrix3d A0 = s.A;
    A0(0, 0) *= 1.05;
    A0(1, 1) *= 0.97;
    A0(0, 2) += 10.0;
    for (const auto& P : s.P) {
      const CameraDecomposition d = DecomposeCamera(P);
      P0.push_back(ComposeCamera(A0, d.R, d.T));
    }
    Vector3dList X0 = s.X;
    for (auto& X : X0) X += 0.01 * Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal());
    MetricBundleOptions o;
    o.huber_delta = 2.0;
    const MetricBundleResult r = BundleAdjustMetric(P0, X0, s.obs, o);
    EXPECT_LT(r.final_rms, r.initial_rms);
    // Expected optimum: σ√2 · √(1 − dof/m) with m = 2·300 residuals and dof = 60·3 points +
    // 4·6 poses + 4 intrinsics − 1 scale gauge.
    const double expected = 0.5 * std::sqrt(2.0) * std::sqrt(1.0 - 207.0 / 600.0);
    EXPECT_LT(r.final_rms, 1.1 * expected);
    EXPECT_GT(r.final_rms, 0.9 * expected);
    EXPECT_NEAR(r.A[0](0, 0), s.A(0, 0), 0.02 * s.A(0, 0));
    EXPECT_NEAR(r.A[0](0, 1), 0.0, 1e-9 * s.A(0, 0));  // skew not refined
    for (size_t i = 1; i < r.A.size(); ++i) EXPECT_MATRIX_NEAR(r.A[i], r.A[0], 0.0);
  }
}

// View 0 holds the gauge; without observations of its own (a subset of the tracks, outliers
// dropped) the first observed view does, and view 0 keeps its start. Holding view 0's pose
// regardless aborted the process inside Ceres (seen on the 1000-view loop of scale.py).
TEST(BundleAdjustMetric, AViewWithoutObservationsKeepsItsStartAndView0NeedNotHaveAny) {
  Random rng(122);
  const Scene s = MakeScene(rng, 5, 60, 0.5);
  std::vector<Observation> without0;
  for (const auto& o : s.obs)
    if (o.camera != 0) without0.push_back(o);
  Matrix34dList P0 = s.P;
  const CameraDecomposition d1 = DecomposeCamera(s.P[1]);
  Eigen::Matrix3d A0 = d1.A;
  A0(0, 0) *= 1.03;
  for (size_t i = 1; i < P0.size(); ++i) {
    const CameraDecomposition d = DecomposeCamera(s.P[i]);
    P0[i] = ComposeCamera(A0, d.R, d.T);
  }
  const MetricBundleResult r = BundleAdjustMetric(P0, s.X, without0, MetricBundleOptions{});
  EXPECT_LT(r.final_rms, r.initial_rms);
  EXPECT_LT(r.final_rms, 0.8);  // σ√2 ≈ 0.71 at the optimum
  EXPECT_NEAR(r.A[1](0, 0), d1.A(0, 0), 0.02 * d1.A(0, 0));
  // View 1 held (the first observed one), view 0 not adjusted: both at their starts.
  const CameraDecomposition s0 = DecomposeCamera(P0[0]), s1 = DecomposeCamera(P0[1]);
  EXPECT_MATRIX_NEAR(r.R[0], s0.R, 1e-12);
  EXPECT_MATRIX_NEAR(r.t[0], s0.T, 1e-9 * (1.0 + s0.T.norm()));
  EXPECT_MATRIX_NEAR(r.R[1], s1.R, 1e-12);
  EXPECT_MATRIX_NEAR(r.t[1], s1.T, 1e-9 * (1.0 + s1.T.norm()));
}

TEST(BundleAdjustMetric, AfterTheUpgradeCostsNothingOnExactData) {
  Random rng(122);
  Scene s = MakeScene(rng, 5, 30, 0.0);
  const Eigen::Matrix4d G = rng.SpaceHomography();
  Matrix34dList Q;
  for (const auto& P : s.P) Q.push_back(P * G);
  const MetricUpgrade u = UpgradeConstantIntrinsics(Q);
  ASSERT_EQ(u.status, "ok");
  Vector3dList Xm;
  for (const auto& X : s.X)
    Xm.push_back((u.H.inverse() * (G.inverse() * X.homogeneous())).hnormalized());
  const MetricBundleResult r = BundleAdjustMetric(u.cameras, Xm, s.obs);
  EXPECT_LE(r.initial_rms, 1e-6);
  EXPECT_LE(r.final_rms, 1e-6);
  EXPECT_MATRIX_NEAR(r.A[0], s.A, 1e-8);
}

// Values and every Jacobian block of two cost functions of the same shape agree (relative).
void ExpectSameCost(const ceres::CostFunction& a, const ceres::CostFunction& b,
                    const double* const* params, double tol, const std::string& what) {
  const std::vector<int32_t>& sizes = a.parameter_block_sizes();
  ASSERT_EQ(sizes, b.parameter_block_sizes());
  const int m = a.num_residuals();
  std::vector<double> ra(m), rb(m);
  std::vector<std::vector<double>> ja, jb;
  std::vector<double*> pa, pb;
  for (int32_t n : sizes) {
    ja.emplace_back(m * n), jb.emplace_back(m * n);
    pa.push_back(ja.back().data()), pb.push_back(jb.back().data());
  }
  ASSERT_TRUE(a.Evaluate(params, ra.data(), pa.data())) << what;
  ASSERT_TRUE(b.Evaluate(params, rb.data(), pb.data())) << what;
  for (int i = 0; i < m; ++i) EXPECT_NEAR(ra[i], rb[i], tol * (1 + std::abs(rb[i]))) << what;
  for (size_t k = 0; k < sizes.size(); ++k) {
    const Eigen::Map<const Eigen::VectorXd> A(ja[k].data(), m * sizes[k]),
        B(jb[k].data(), m * sizes[k]);
    EXPECT_LE((A - B).norm(), tol * B.norm()) << what << ", block " << k;
  }
  std::vector<double> only(m);
  ASSERT_TRUE(a.Evaluate(params, only.data(), nullptr));
  EXPECT_EQ(only, ra) << what;
}

// The analytic residuals against their autodiff forms, for general rotations, rotations near
// zero (the series of J_r) and exactly zero; with and without lens distortion.
TEST(ReprojectionAnalytic, MatchesAutomaticDifferentiation) {
  Random rng(406);
  for (int trial = 0; trial < 40; ++trial) {
    const Eigen::Vector2d x(rng.Uniform(0, 640), rng.Uniform(0, 480));
    double K[5] = {rng.Uniform(300, 1500), rng.Uniform(0.9, 1.1), rng.Uniform(200, 400),
                   rng.Uniform(150, 300), rng.Uniform(-2, 2)};
    double dist[4] = {rng.Uniform(-0.3, 0.3), rng.Uniform(-0.1, 0.1), rng.Uniform(-0.01, 0.01),
                      rng.Uniform(-0.01, 0.01)};
    double pose[6], X[3];
    const double scale = trial < 30 ? 1.0 : trial < 35 ? 1e-7 : 0.0;
    for (int k = 0; k < 3; ++k) pose[k] = scale * rng.Uniform(-1.5, 1.5);
    for (int k = 3; k < 6; ++k) pose[k] = rng.Uniform(-0.5, 0.5);
    pose[5] += 5.0;
    for (double& c : X) c = rng.Uniform(-1, 1);
    const std::string what = "trial " + std::to_string(trial);
    const double* pinhole[3] = {K, pose, X};
    const std::unique_ptr<ceres::CostFunction> pa(new PinholeReprojectionAnalytic(x)),
        pb(PinholeReprojectionCost::Create(x));
    ExpectSameCost(*pa, *pb, pinhole, 1e-9, "pinhole " + what);
    const double* distorted[4] = {K, dist, pose, X};
    const std::unique_ptr<ceres::CostFunction> da(new MetricReprojectionAnalytic(x)),
        db(MetricReprojectionCost::Create(x));
    ExpectSameCost(*da, *db, distorted, 1e-9, "distortion " + what);
  }
  // A point on the camera's principal plane has no projection: the evaluation fails.
  const Eigen::Vector2d x(1, 2);
  double K[5] = {800, 1, 320, 240, 0}, pose[6] = {0, 0, 0, 0, 0, 0}, X[3] = {1, 1, 0};
  double dist[4] = {0.1, 0, 0, 0};
  const double* params[3] = {K, pose, X};
  const double* with_dist[4] = {K, dist, pose, X};
  double r[2];
  EXPECT_FALSE(PinholeReprojectionAnalytic(x).Evaluate(params, r, nullptr));
  EXPECT_FALSE(MetricReprojectionAnalytic(x).Evaluate(with_dist, r, nullptr));
}

// The focal length's Gauss–Newton 1σ against (a) a profile of the cost in f — two adjustments
// with f held at f̂(1 ± 2 %), σ = 0.02 / √(Δχ²/2) — and (b) the spread of f̂ over noise draws.
TEST(MetricFocalUncertainty, AgreesWithTheProfileAndTheSpreadOverNoise) {
  Random rng(404);
  const double sigma = 0.5;
  std::vector<double> errors, predicted;
  for (int trial = 0; trial < 16; ++trial) {
    const Scene s = MakeScene(rng, 6, 80, sigma);
    MetricBundleOptions o;
    o.zero_skew = true;
    const MetricBundleResult fit = BundleAdjustMetric(s.P, s.X, s.obs, o);
    const double u = MetricFocalUncertainty(fit, s.obs, o);
    ASSERT_GT(u, 0.0);
    errors.push_back(fit.A[0](0, 0) / s.A(0, 0) - 1.0);
    predicted.push_back(u);
    if (trial >= 3) continue;
    const double n_res = 2.0 * static_cast<double>(s.obs.size());
    const double dof = n_res - (3.0 * 80 + 6.0 * 5 - 1.0 + 4.0);
    const double S = fit.final_rms * fit.final_rms * static_cast<double>(s.obs.size());
    double dchi2 = 0.0;
    for (double delta : {-0.02, 0.02}) {
      Matrix34dList P;
      for (size_t i = 0; i < fit.A.size(); ++i) {
        Eigen::Matrix3d A = fit.A[i];
        A(0, 0) *= 1.0 + delta;
        A(1, 1) *= 1.0 + delta;
        P.push_back(ComposeCamera(A, fit.R[i], fit.t[i]));
      }
      MetricBundleOptions held = o;
      held.refine_focal = held.refine_aspect = false;
      const MetricBundleResult b = BundleAdjustMetric(P, fit.points, s.obs, held);
      dchi2 += (b.final_rms * b.final_rms * static_cast<double>(s.obs.size()) - S) / (S / dof);
    }
    const double profile = 0.02 / std::sqrt(dchi2 / 2.0);
    EXPECT_NEAR(u / profile, 1.0, 0.05) << "trial " << trial;
  }
  double mse = 0.0, mean_var = 0.0;
  for (size_t k = 0; k < errors.size(); ++k)
    mse += errors[k] * errors[k], mean_var += predicted[k] * predicted[k];
  // 16 draws: the ratio of the empirical to the predicted variance is χ²₁₆/16 (5–95 %: 0.50–1.64).
  EXPECT_GT(mse / mean_var, 0.4);
  EXPECT_LT(mse / mean_var, 1.9);
}

// Large reduced camera systems are solved sparse with the scale gauge held (one translation
// coordinate); the intrinsics are gauge-invariant, so that path must give the pseudo-inverse's
// covariance of the eigendecomposition path: forced on small problems, zero or refined skew,
// with radial distortion, with two views held (no scale gauge left) — and a pure
// translation (every view's rotation the same: the intrinsics are not determined at all).
TEST(MetricIntrinsicsUncertainty, TheSparseGaugeHeldSolveAgreesWithThePseudoInverse) {
  Random rng(406);
  for (int config = 0; config < 5; ++config) {
    Scene s = MakeScene(rng, 8, 60, 0.5);
    if (config == 4) {  // the same views translated, not rotated
      const CameraDecomposition d0 = DecomposeCamera(s.P[0]);
      for (auto& P : s.P) {
        const CameraDecomposition d = DecomposeCamera(P);
        P = ComposeCamera(s.A, d0.R, d0.R * (d0.R.transpose() * d0.T - d.R.transpose() * d.T));
      }
      for (auto& o : s.obs)
        o.x = (s.P[o.camera] * s.X[o.point].homogeneous()).hnormalized() +
              Eigen::Vector2d(rng.Normal(0, 0.5), rng.Normal(0, 0.5));
    }
    MetricBundleOptions o;
    o.zero_skew = config != 1;
    o.refine_skew = config == 1;
    if (config == 2) o.radial_coefficients = 1;
    if (config == 3) o.constant_views = {0, 5};
    const MetricBundleResult fit = BundleAdjustMetric(s.P, s.X, s.obs, o);
    const auto dense = ladder_internal::MetricIntrinsicsUncertainty(fit, s.obs, o);
    const auto sparse = ladder_internal::MetricIntrinsicsUncertainty(fit, s.obs, o, 0);
    ASSERT_TRUE(dense && sparse) << "config " << config;
    ASSERT_EQ(dense->coords, sparse->coords);
    EXPECT_EQ(dense->coords.size(), config == 1 ? 5u : 4u);  // f, aspect, cx, cy (, skew)
    EXPECT_EQ(dense->determined, sparse->determined) << "config " << config;
    for (bool d : dense->determined) EXPECT_EQ(d, config != 4) << "config " << config;
    if (config == 4) continue;
    const double scale = dense->inverse_information.cwiseAbs().maxCoeff();
    EXPECT_LT((dense->inverse_information - sparse->inverse_information).cwiseAbs().maxCoeff(),
              1e-7 * scale)
        << "config " << config << "\n"
        << dense->inverse_information << "\n\n"
        << sparse->inverse_information;
    // The same degrees of freedom: one null direction (the scale) unless two views are held.
    EXPECT_NEAR(sparse->sigma2, dense->sigma2, 1e-12 * dense->sigma2) << "config " << config;
    EXPECT_NEAR(sparse->FocalSigma(), dense->FocalSigma(), 1e-7 * dense->FocalSigma());
  }
}

// Photographs: f ≈ 3000 px and thousands of points put the rotations' information ≈ 10¹² above
// the focal length's (castle-P30 photos 14–21: 1.1·10¹² against 0.18); an eigenvalue threshold
// relative to the unscaled top one took f for undetermined. The dense path must agree with the
// sparse one there too.
TEST(MetricIntrinsicsUncertainty, ThePathsAgreeWhenTheRotationsDominateTheInformation) {
  Random rng(408);
  Scene s;
  s.A << 3000.0, 0.0, 1500.0, 0.0, 3000.0, 1000.0, 0.0, 0.0, 1.0;
  // A façade sequence: centres along a line 10 units from a shallow slab of points, rotations of
  // a few degrees (f weakly fixed, as on castle-P30's short stretches).
  for (int i = 0; i < 8; ++i) {
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(0.04 * (i - 3.5), Eigen::Vector3d::UnitY()).toRotationMatrix();
    const Eigen::Vector3d C(0.6 * (i - 3.5), 0.05 * i, -10.0);
    s.P.push_back(ComposeCamera(s.A, R, -R * C));
  }
  for (int p = 0; p < 4000; ++p) {
    s.X.push_back(Eigen::Vector3d(rng.Uniform(-4, 4), rng.Uniform(-3, 3), rng.Uniform(-0.5, 0.5)));
    for (int i = 0; i < 8; ++i)
      s.obs.push_back({i, p,
                       (s.P[i] * s.X.back().homogeneous()).hnormalized() +
                           Eigen::Vector2d(rng.Normal(0, 0.3), rng.Normal(0, 0.3))});
  }
  MetricBundleOptions o;
  o.zero_skew = true;
  o.square_pixels = true;
  o.radial_coefficients = 1;
  const MetricBundleResult fit = BundleAdjustMetric(s.P, s.X, s.obs, o);
  const auto dense = ladder_internal::MetricIntrinsicsUncertainty(fit, s.obs, o);
  const auto sparse = ladder_internal::MetricIntrinsicsUncertainty(fit, s.obs, o, 0);
  ASSERT_TRUE(dense && sparse);
  for (bool d : dense->determined) EXPECT_TRUE(d);
  EXPECT_EQ(dense->determined, sparse->determined);
  EXPECT_GT(dense->FocalSigma(), 0.0);
  EXPECT_NEAR(dense->FocalSigma(), sparse->FocalSigma(), 1e-6 * sparse->FocalSigma());
  EXPECT_NEAR(dense->Sigma(2), sparse->Sigma(2), 1e-6 * sparse->Sigma(2));
}

// A far point (rays parallel to rounding: castle-P30 photos 20–27 hold 35 at 10⁴–10⁷ units) made
// the whole analysis undefined (its 3×3 information not positive definite); it is left out, and
// the covariance is that of the same fit without its observations, on both solve paths.
TEST(MetricIntrinsicsUncertainty, AFarPointIsLeftOutInsteadOfUndefiningTheFit) {
  Random rng(407);
  Scene s = MakeScene(rng, 8, 60, 0.5);
  MetricBundleOptions o;
  o.zero_skew = true;
  const MetricBundleResult fit = BundleAdjustMetric(s.P, s.X, s.obs, o);
  // Two far points along view 0's optical axis, observed exactly by every view.
  MetricBundleResult with = fit;
  std::vector<Observation> obs = s.obs;
  const CameraDecomposition d0 = DecomposeCamera(fit.Cameras()[0]);
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector3d X = -d0.R.transpose() * d0.T +
                              1e9 * (d0.R.row(2).transpose() + 0.01 * k * d0.R.row(0).transpose());
    with.points.push_back(X);
    for (int i = 0; i < 8; ++i)
      obs.push_back({i, static_cast<int>(with.points.size()) - 1,
                     (fit.Cameras()[i] * X.homogeneous()).hnormalized()});
  }
  for (int dense_max : {ladder_internal::kDenseIntrinsicsColumns, 0}) {
    const auto ref = ladder_internal::MetricIntrinsicsUncertainty(fit, s.obs, o, dense_max);
    const auto u = ladder_internal::MetricIntrinsicsUncertainty(with, obs, o, dense_max);
    ASSERT_TRUE(ref && u) << dense_max;
    EXPECT_EQ(ref->undetermined_points, 0);
    EXPECT_EQ(u->undetermined_points, 2);
    EXPECT_EQ(u->determined, ref->determined);
    EXPECT_LT((u->inverse_information - ref->inverse_information).cwiseAbs().maxCoeff(),
              1e-9 * ref->inverse_information.cwiseAbs().maxCoeff());
    EXPECT_NEAR(u->sigma2, ref->sigma2, 1e-9 * ref->sigma2);  // its rows are not counted
    EXPECT_NEAR(u->FocalSigma(), ref->FocalSigma(), 1e-8 * ref->FocalSigma());
  }
}

// The screening of metric hypotheses in two halves: a start far from any metric frame (cameras
// whose intrinsics differ wildly) is still beyond kScreenHopelessRatio × the lowest RMS after
// half the screening iterations and is not adjusted further; the true frame's fit is the same as
// with the screening of that start alone.
TEST(FitHypotheses, AHopelessStartIsScreenedOutAfterHalfTheScreening) {
  Random rng(411);
  const Scene s = MakeScene(rng, 8, 80, 0.5);
  const Eigen::Matrix4d G = rng.SpaceHomography();  // projective frame: Ps = P G, Xs = G⁻¹ X
  Matrix34dList Ps;
  for (const auto& P : s.P) Ps.push_back(P * G);
  Vector4dList Xs;
  for (const auto& X : s.X) Xs.push_back(G.inverse() * X.homogeneous());
  auto start = [&](const Eigen::Matrix4d& H, const std::string& label) {
    ladder_internal::HypothesisStart h{H, {}, label};
    for (const auto& P : Ps) h.cameras.push_back(P * H);
    return h;
  };
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();  // moves the plane at infinity far off
  M.row(3) << 3.0, -2.0, 1.5, 1.0;
  const auto good = start(G.inverse(), "truth"), bad = start(G.inverse() * M, "far");
  SelfCalibrationOptions o;
  o.hypotheses_refined = 1;  // two starts: screened
  MetricBundleOptions general;
  general.zero_skew = true;
  std::vector<std::string> notes, notes_alone;
  const std::vector<ladder_internal::MetricFit> fits =
      ladder_internal::FitHypotheses(o, general, {good, bad}, Ps, Xs, s.obs, 8, 2.0, &notes);
  ASSERT_EQ(fits.size(), 2u);
  EXPECT_TRUE(fits[0].valid) << notes[0];
  EXPECT_FALSE(fits[1].valid) << notes[1];
  EXPECT_NE(notes[1].find("screened out: beyond 100× the lowest"), std::string::npos) << notes[1];
  o.hypotheses_refined = 0;  // the true frame alone, to convergence
  const std::vector<ladder_internal::MetricFit> alone =
      ladder_internal::FitHypotheses(o, general, {good}, Ps, Xs, s.obs, 8, 2.0, &notes_alone);
  ASSERT_TRUE(alone[0].valid) << notes_alone[0];
  EXPECT_NEAR(fits[0].ba.final_rms, alone[0].ba.final_rms, 1e-6 * alone[0].ba.final_rms);
  EXPECT_NEAR(fits[0].ba.A[0](0, 0), s.A(0, 0), 0.02 * s.A(0, 0));
}

TEST(MetricFocalUncertainty, NotComputedForAHeldFocalLengthAndRejectsAForeignFit) {
  Random rng(405);
  const Scene s = MakeScene(rng, 4, 30, 0.5);
  MetricBundleOptions o;
  const MetricBundleResult fit = BundleAdjustMetric(s.P, s.X, s.obs, o);
  MetricBundleOptions held = o;
  held.refine_focal = false;
  EXPECT_EQ(MetricFocalUncertainty(fit, s.obs, held), -1.0);
  MetricBundleResult broken = fit;
  broken.distortion.pop_back();
  EXPECT_THROW(MetricFocalUncertainty(broken, s.obs, o), std::invalid_argument);
  std::vector<Observation> bad = s.obs;
  bad[0].point = 1000;
  EXPECT_THROW(MetricFocalUncertainty(fit, bad, o), std::invalid_argument);
}

TEST(BundleAdjustMetric, RejectsBadInput) {
  Random rng(123);
  const Scene s = MakeScene(rng, 2, 5, 0.0);
  std::vector<Observation> bad = s.obs;
  bad[0].camera = 7;
  EXPECT_THROW(BundleAdjustMetric(s.P, s.X, bad), std::invalid_argument);
  MetricBundleOptions o;
  o.huber_delta = -1.0;
  EXPECT_THROW(BundleAdjustMetric(s.P, s.X, s.obs, o), std::invalid_argument);
  o = MetricBundleOptions();
  for (const double tol : {0.0, -1e-6, std::nan("")}) {
    o.function_tolerance = tol;
    EXPECT_THROW(BundleAdjustMetric(s.P, s.X, s.obs, o), std::invalid_argument) << tol;
  }
}

TEST(TryBundleAdjustMetric, ReportsAnUnusableStartAndThrowsOnlyForBadInput) {
  Random rng(124);
  const Scene s = MakeScene(rng, 3, 20, 0.3);
  // A usable start: the same fit as BundleAdjustMetric.
  const MetricBundleAttempt ok = TryBundleAdjustMetric(s.P, s.X, s.obs);
  ASSERT_TRUE(ok.result.has_value()) << ok.failure;
  EXPECT_TRUE(ok.failure.empty());
  EXPECT_EQ(ok.result->final_rms, BundleAdjustMetric(s.P, s.X, s.obs).final_rms);
  // A camera with its centre at infinity, a point not finite: legal data, a reason, no result.
  Matrix34dList at_infinity = s.P;
  at_infinity[1].leftCols<3>().col(2) = at_infinity[1].leftCols<3>().col(0);
  const MetricBundleAttempt a = TryBundleAdjustMetric(at_infinity, s.X, s.obs);
  EXPECT_FALSE(a.result.has_value());
  EXPECT_NE(a.failure.find("camera 1"), std::string::npos) << a.failure;
  EXPECT_THROW(BundleAdjustMetric(at_infinity, s.X, s.obs), std::invalid_argument);
  Vector3dList nan_point = s.X;
  nan_point[4].x() = std::nan("");
  const MetricBundleAttempt b = TryBundleAdjustMetric(s.P, nan_point, s.obs);
  EXPECT_FALSE(b.result.has_value());
  EXPECT_NE(b.failure.find("NaN"), std::string::npos) << b.failure;
  // Contract violations still throw.
  std::vector<Observation> bad = s.obs;
  bad[0].point = 99;
  EXPECT_THROW(TryBundleAdjustMetric(s.P, s.X, bad), std::invalid_argument);
  MetricBundleOptions o;
  o.max_iterations = 0;
  EXPECT_THROW(TryBundleAdjustMetric(at_infinity, s.X, s.obs, o), std::invalid_argument);
}

}  // namespace
}  // namespace stratview
