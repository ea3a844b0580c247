#include "stratview/metric/self_calibration.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>

#include "stratview/base/random.h"
#include "stratview/camera/camera.h"
#include "stratview/metric/dual_quadric.h"
#include "stratview/metric/euclidean.h"
#include "stratview/metric/kruppa_equations.h"
#include "stratview/projective/two_view.h"
#include "testing/matchers.h"
#include "testing/scale.h"

namespace stratview {
namespace {

Eigen::Matrix3d ZeroSkewSquare(Random& rng, double f) {
  Eigen::Matrix3d A;
  A << f, 0.0, 320.0 + rng.Uniform(-30, 30), 0.0, f, 240.0 + rng.Uniform(-30, 30), 0.0, 0.0, 1.0;
  return A;
}

Matrix3x4d Pose(const Eigen::Matrix3d& A, const Eigen::Matrix3d& R, const Eigen::Vector3d& C) {
  Matrix3x4d P;
  P.leftCols<3>() = A * R;
  P.col(3) = -A * R * C;
  return P;
}

// A camera at centre C looking at the origin.
Eigen::Matrix3d LookAt(const Eigen::Vector3d& C, Random& rng) {
  const Eigen::Vector3d z =
      (-C + 0.2 * Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal())).normalized();
  const Eigen::Vector3d x =
      Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).cross(z).normalized();
  Eigen::Matrix3d R;
  R.row(0) = x.transpose();
  R.row(1) = z.cross(x).transpose();
  R.row(2) = z.transpose();
  return R;
}

struct Scene {
  Matrix34dList truth, projective;
  Vector4dList X, Xp;
  std::vector<Observation> obs;
  Eigen::Matrix4d G;
};

Scene Distort(Random& rng, const Matrix34dList& P, int points, double sigma) {
  Scene s;
  s.truth = P;
  s.G = rng.SpaceHomography();
  for (const auto& Pi : P) s.projective.push_back(Pi * s.G);
  for (int p = 0; p < points; ++p) {
    s.X.push_back(rng.PointNearOrigin());
    s.Xp.push_back(s.G.inverse() * s.X.back());
  }
  for (size_t v = 0; v < P.size(); ++v)
    for (int p = 0; p < points; ++p) {
      const Eigen::Vector2d x = (P[v] * s.X[p]).hnormalized();
      s.obs.push_back(
          {static_cast<int>(v), p, x + sigma * Eigen::Vector2d(rng.Normal(), rng.Normal())});
    }
  return s;
}

TEST(KruppaEquations, HoldForTheTrueIntrinsicsAndNotForOthers) {
  Random rng(501);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Matrix3d A = rng.Intrinsics();
    const Eigen::Matrix3d F =
        FundamentalFromProjections(rng.CameraWithIntrinsics(A), rng.CameraWithIntrinsics(A));
    const double truth = KruppaResidual(F, KruppaFromIntrinsics(A)).norm();
    EXPECT_LE(truth, 1e-12);
    Eigen::Matrix3d B = A;
    B(0, 0) *= 1.3;
    // Pixel-unit K is dominated by u0² + f², so a wrong focal moves the raw residual little,
    // but it is many orders of magnitude above rounding.
    EXPECT_GT(KruppaResidual(F, KruppaFromIntrinsics(B)).norm(), 1e-7);
  }
}

TEST(KruppaEquations, RecoverConstantIntrinsicsFromFundamentalMatrices) {
  Random rng(502);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Matrix3d A = rng.Intrinsics();
    Matrix34dList P;
    for (int i = 0; i < 4; ++i) P.push_back(rng.CameraWithIntrinsics(A));
    std::vector<Eigen::Matrix3d> F;
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) F.push_back(FundamentalFromProjections(P[i], P[j]));
    KruppaOptions o;
    o.zero_skew = false;
    o.initial_principal_point = Eigen::Vector2d(320, 240);
    // A general-motion Kruppa system is non-convex: start from the 1-D focal search and
    // require the true A (the global optimum at residual 0).
    const KruppaResult r = CalibrateKruppa(F, o);
    ASSERT_EQ(r.status, "ok");
    EXPECT_LE(r.residual, 1e-9) << "trial " << trial;
    EXPECT_MATRIX_NEAR(r.A, A, 1e-6) << "trial " << trial;
  }
}

TEST(KruppaEquations, RejectBadInputAndReportUnderconstrained) {
  EXPECT_THROW(CalibrateKruppa({}), std::invalid_argument);
  EXPECT_THROW(CalibrateKruppa({Eigen::Matrix3d::Identity()}), std::invalid_argument);  // rank 3
  Random rng(503);
  const Eigen::Matrix3d A = rng.Intrinsics();
  const Eigen::Matrix3d F =
      FundamentalFromProjections(rng.CameraWithIntrinsics(A), rng.CameraWithIntrinsics(A));
  KruppaOptions o;
  o.zero_skew = false;
  EXPECT_NE(CalibrateKruppa({F}, o).status.find("underconstrained"), std::string::npos);
}

TEST(DualQuadric, RecoversVaryingFocalLengthsExactly) {
  Random rng(504);
  for (int trial = 0; trial < 20; ++trial) {
    Matrix34dList P;
    std::vector<Eigen::Matrix3d> A;
    DualQuadricOptions o;
    for (int i = 0; i < 5; ++i) {
      A.push_back(ZeroSkewSquare(rng, rng.Uniform(500, 2000)));
      const Eigen::Vector3d C =
          rng.Uniform(4, 8) *
          Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
      P.push_back(Pose(A.back(), LookAt(C, rng), C));
      o.principal_points.push_back(A.back().col(2).head<2>());
    }
    const Scene s = Distort(rng, P, 0, 0.0);
    const DualQuadricResult d = SelfCalibrateDualQuadric(s.projective, o);
    ASSERT_EQ(d.status, "ok") << "trial " << trial;
    for (int i = 0; i < 5; ++i) EXPECT_MATRIX_NEAR(d.A[i], A[i], 1e-8) << "trial " << trial;
    EXPECT_UP_TO_SCALE(d.plane_at_infinity,
                       Eigen::Vector4d(s.G.transpose() * Eigen::Vector4d::UnitW()), 1e-8);
  }
}

TEST(DualQuadric, ReportsTooFewViewsAndRejectsMissingPrincipalPoints) {
  Random rng(505);
  Matrix34dList P = {rng.Camera(), rng.Camera()};
  DualQuadricOptions o;
  EXPECT_THROW(SelfCalibrateDualQuadric(P, o), std::invalid_argument);
  o.principal_points = {Eigen::Vector2d(320, 240)};
  const DualQuadricResult few = SelfCalibrateDualQuadric(P, o);
  EXPECT_NE(few.status.find("too few views"), std::string::npos);
  EXPECT_EQ(few.outcome, DualQuadricOutcome::kTooFewViews);
  o.principal_points = {Eigen::Vector2d(320, 240), Eigen::Vector2d(320, 240),
                        Eigen::Vector2d(1, 1)};
  EXPECT_THROW(SelfCalibrateDualQuadric(P, o), std::invalid_argument);  // 3 points, 2 views
}

TEST(DualQuadric, ModelMismatchGivesAStatusNeverNaN) {
  // Cameras whose intrinsics violate the model (random aspect, skew, principal points far from
  // the assumed one): either a finite answer or a "degenerate" status, never NaN or a throw.
  Random rng(515);
  int degenerate = 0;
  for (int trial = 0; trial < 100; ++trial) {
    Matrix34dList P;
    for (int i = 0; i < 4; ++i) P.push_back(rng.Camera() * rng.SpaceHomography());
    DualQuadricOptions o;
    o.principal_points = {Eigen::Vector2d(rng.Uniform(-500, 500), rng.Uniform(-500, 500))};
    DualQuadricResult d;
    ASSERT_NO_THROW(d = SelfCalibrateDualQuadric(P, o));
    if (d.status == "ok") {
      EXPECT_EQ(d.outcome, DualQuadricOutcome::kOk);
      for (const auto& A : d.A) EXPECT_TRUE(A.allFinite());
      EXPECT_TRUE(d.H.allFinite());
    } else {
      EXPECT_EQ(d.status.rfind("degenerate", 0), 0u) << d.status;
      EXPECT_EQ(d.outcome, DualQuadricOutcome::kDegenerate);
      ++degenerate;
    }
  }
  EXPECT_GT(degenerate, 0);  // the mismatch is detected on some of them
}

TEST(PropagateCalibration, FollowsAZoomAndFlagsWhereItChanges) {
  Random rng(506);
  // Views 0–2 at f = 800, 3–4 at f = 1200: H∞0i = A_i R_i A_0⁻¹.
  const Eigen::Matrix3d A0 = ZeroSkewSquare(rng, 800);
  Eigen::Matrix3d A1 = A0;
  A1(0, 0) = A1(1, 1) = 1200;
  std::vector<Eigen::Matrix3d> H;
  std::vector<Eigen::Matrix3d> truth = {A0};
  for (int i = 1; i < 5; ++i) {
    const Eigen::Matrix3d& Ai = i < 3 ? A0 : A1;
    H.push_back(2.5 * Ai * rng.Rotation() * A0.inverse());
    truth.push_back(Ai);
  }
  const CalibrationSequence s = PropagateCalibration(A0, H);
  for (int i = 0; i < 5; ++i) EXPECT_MATRIX_NEAR(s.A[i], truth[i], 1e-9);
  EXPECT_EQ(s.segments, (std::vector<int>{0, 3}));
  EXPECT_TRUE(s.moduli_equal[1] && s.moduli_equal[2] && s.moduli_equal[4]);
  EXPECT_FALSE(s.moduli_equal[3]);
  EXPECT_FALSE(s.changed[4]);
}

// The stratification diagnostic: the metric cameras as P_i ℋ for one ℋ, the focal length's
// deviation reported (small on a well-conditioned scene).
TEST(SelfCalibrate, StratificationDiagnosticReportsTheDeviationOfOneUpgrade) {
  Random rng(4242);
  const Eigen::Matrix3d A = rng.Intrinsics();
  Matrix34dList P;
  for (int i = 0; i < 8; ++i) P.push_back(rng.CameraWithIntrinsics(A));
  const Scene s = Distort(rng, P, 60, 0.5);
  SelfCalibrationOptions o;
  o.bundle.zero_skew = false;
  const SelfCalibrationResult r = SelfCalibrate(s.projective, s.Xp, s.obs, o);
  ASSERT_EQ(r.status, SelfCalibrationStatus::kOk) << r.Report();
  double median = -1.0, max = -1.0;
  for (const auto& st : r.stages)
    for (const auto& [k, v] : st.values) {
      if (k == "focal deviation of P·ℋ (median)") median = v;
      if (k == "focal deviation of P·ℋ (max)") max = v;
    }
  EXPECT_GE(median, 0.0);
  EXPECT_LT(median, 0.01);
  EXPECT_LE(median, max);
}

TEST(SelfCalibrate, ConstantIntrinsicsNoiseFreeRecoverAOnTwentyScenes) {
  Random rng(507);
  for (int trial = 0; trial < testing::Trials(20); ++trial) {
    const Eigen::Matrix3d A = rng.Intrinsics();
    Matrix34dList P;
    for (int i = 0; i < 5; ++i) P.push_back(rng.CameraWithIntrinsics(A));
    const Scene s = Distort(rng, P, 30, 0.0);
    SelfCalibrationOptions o;
    o.bundle.zero_skew = false;  // Random::Intrinsics has a small skew: keep the calibrated one
    const SelfCalibrationResult r = SelfCalibrate(s.projective, s.Xp, s.obs, o);
    ASSERT_EQ(r.status, SelfCalibrationStatus::kOk) << "trial " << trial << "\n" << r.Report();
    for (const auto& Ai : r.A) EXPECT_MATRIX_NEAR(Ai, A, 1e-8) << "trial " << trial;
    EXPECT_LE(r.metric_rms, 1e-6);
    double seconds = 0.0;  // each stage's wall time (from the end of the previous one)
    for (const auto& st : r.stages) {
      EXPECT_GE(st.seconds, 0.0) << st.name;
      seconds += st.seconds;
    }
    EXPECT_GT(seconds, 0.0);
    // Cheirality (the reflection ambiguity resolved): every point in front of every camera.
    for (const auto& C : r.cameras) {
      const CameraDecomposition d = DecomposeCamera(C);
      for (const auto& Xm : r.points) EXPECT_GT((d.R * Xm.hnormalized() + d.T).z(), 0.0);
    }
    // Metric cameras differ from the truth by a similarity: same relative motions.
    const CanonicalEuclideanPair t = CanonicalEuclidean(P[0], P[3]);
    const CanonicalEuclideanPair m = CanonicalEuclidean(r.cameras[0], r.cameras[3]);
    EXPECT_MATRIX_NEAR(m.R, t.R, 1e-8);
    EXPECT_UP_TO_SCALE(r.plane_at_infinity,
                       Eigen::Vector4d(s.G.transpose() * Eigen::Vector4d::UnitW()), 1e-8);
  }
}

TEST(SelfCalibrate, VaryingFocalLengthsNoiseFreeRecoverEveryA) {
  Random rng(508);
  for (int trial = 0; trial < testing::Trials(20); ++trial) {
    Matrix34dList P;
    std::vector<Eigen::Matrix3d> A;
    SelfCalibrationOptions o;
    o.intrinsics = "per_image";
    const Eigen::Vector2d pp(320 + rng.Uniform(-20, 20), 240 + rng.Uniform(-20, 20));
    o.principal_points = {pp};
    for (int i = 0; i < 6; ++i) {
      A.push_back(Eigen::Matrix3d::Identity());
      A.back()(0, 0) = A.back()(1, 1) = i < 3 ? 900.0 : 1400.0;  // a zoom after view 2
      A.back().col(2).head<2>() = pp;
      const Eigen::Vector3d C =
          rng.Uniform(4, 8) *
          Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
      P.push_back(Pose(A.back(), LookAt(C, rng), C));
    }
    const Scene s = Distort(rng, P, 30, 0.0);
    const SelfCalibrationResult r = SelfCalibrate(s.projective, s.Xp, s.obs, o);
    ASSERT_EQ(r.status, SelfCalibrationStatus::kOk) << "trial " << trial << "\n" << r.Report();
    EXPECT_EQ(r.intrinsics, "per_image");
    for (int i = 0; i < 6; ++i) EXPECT_MATRIX_NEAR(r.A[i], A[i], 1e-8) << "trial " << trial;
    EXPECT_EQ(r.intrinsics_changes, (std::vector<int>{3})) << r.Report();
    // The quadric's plane passes Hartley's quasi-affine test (no point or centre beyond it).
    bool tested = false;
    for (const StageReport& st : r.stages)
      for (const auto& [name, value] : st.values)
        if (name == "points beyond the plane (quasi-affine test)" ||
            name == "centres beyond the plane") {
          tested = true;
          EXPECT_EQ(value, 0.0) << name << "\n" << r.Report();
        }
    EXPECT_TRUE(tested) << r.Report();
  }
}

// Eight views of one zero-skew, square-pixel camera (focal length about f) and `points` tracks
// with σ px noise, in a random projective frame.
std::pair<Eigen::Matrix3d, Scene> EightViews(Random& rng, double f, int points, double sigma) {
  const Eigen::Matrix3d A = ZeroSkewSquare(rng, f);
  Matrix34dList P;
  for (int i = 0; i < 8; ++i) P.push_back(rng.CameraWithIntrinsics(A));
  return {A, Distort(rng, P, points, sigma)};
}

TEST(SelfCalibrate, NoisyConstantIntrinsicsStayNearTheTruthAndTheProjectiveFit) {
  Random rng(509);
  for (int trial = 0; trial < testing::Trials(5, 1); ++trial) {
    const auto [A, s] = EightViews(rng, 1000, 100, 0.5);
    SelfCalibrationOptions o;
    o.modulus.num_starts = o.modulus.min_starts_noisy = testing::Trials(1000);
    const SelfCalibrationResult r = SelfCalibrate(s.projective, s.Xp, s.obs, o);
    ASSERT_EQ(r.status, SelfCalibrationStatus::kOk) << r.Report();
    EXPECT_LE(std::abs(r.A[0](0, 0) - 1000.0) / 1000.0, 0.02) << r.Report();
    EXPECT_LE(r.metric_rms, 1.05 * r.projective_rms) << r.Report();
  }
}

TEST(SelfCalibrate, ACalibrationSubsetThenAllTracksMatchesTheFullFit) {
  Random rng(519);
  const auto [A, s] = EightViews(rng, 1000, 150, 0.5);
  SelfCalibrationOptions o;
  o.modulus.num_starts = o.modulus.min_starts_noisy = 200;
  o.calibration_points_per_view = 0;
  const SelfCalibrationResult all = SelfCalibrate(s.projective, s.Xp, s.obs, o);
  o.calibration_points_per_view = 30;  // 30 of the 150 tracks per view for the ladder
  const SelfCalibrationResult sub = SelfCalibrate(s.projective, s.Xp, s.obs, o);
  ASSERT_EQ(all.status, SelfCalibrationStatus::kOk) << all.Report();
  ASSERT_EQ(sub.status, SelfCalibrationStatus::kOk) << sub.Report();
  bool reported = false;
  for (const auto& st : sub.stages)
    for (const auto& [name, value] : st.values)
      reported |= name == "calibration subset (tracks)" && value < 150;
  EXPECT_TRUE(reported) << sub.Report();
  // The final adjustment on every track reaches the fit of the full ladder.
  EXPECT_NEAR(sub.metric_rms, all.metric_rms, 1e-3 * all.metric_rms) << sub.Report();
  EXPECT_NEAR(sub.A[0](0, 0), all.A[0](0, 0), 1e-3 * all.A[0](0, 0));
  ASSERT_EQ(sub.points.size(), s.Xp.size());
  // The projective refinement on the subset, the other points placed in its cameras: the
  // projective RMS of all tracks bounds the joint optimum's from above, and is near it — cameras
  // fitted on a fifth of the tracks miss the optimum of all by about their 11 (n − 1) parameters'
  // share of the noise, Σr² up by ≈ σ² · 11 (n − 1) ≤ 2 · that of the 2 · 1200 residuals' σ².
  EXPECT_GE(sub.projective_rms, all.projective_rms * (1.0 - 1e-9)) << sub.Report();
  const double excess = 2.0 * 11.0 * 7.0 / (2.0 * static_cast<double>(s.obs.size()));
  EXPECT_LE(sub.projective_rms * sub.projective_rms,
            (1.0 + excess) * all.projective_rms * all.projective_rms)
      << sub.Report();
  // −1: automatic — all tracks below kAutoCalibrationSubsetViews views (the same fit as 0).
  o.calibration_points_per_view = -1;
  const SelfCalibrationResult automatic = SelfCalibrate(s.projective, s.Xp, s.obs, o);
  EXPECT_EQ(automatic.A[0], all.A[0]);
  o.calibration_points_per_view = -2;
  EXPECT_THROW(SelfCalibrate(s.projective, s.Xp, s.obs, o), std::invalid_argument);
}

// With a calibration subset (the chosen rung adjusted on every track afterwards), a rung whose
// Gauss–Newton prediction wins is not adjusted on the subset: square pixels on a zero-skew,
// square-pixel camera is chosen by its prediction, and the result on every track is the one of
// the ladder that adjusts every rung (the same model, the same optimum from another start).
// The upgrade with `fast` and with the same options but predict_rungs off; both must be ok.
std::pair<SelfCalibrationResult, SelfCalibrationResult> WithAndWithoutPrediction(
    const Scene& s, const SelfCalibrationOptions& fast) {
  SelfCalibrationOptions full = fast;
  full.predict_rungs = false;
  std::pair<SelfCalibrationResult, SelfCalibrationResult> r{
      SelfCalibrate(s.projective, s.Xp, s.obs, fast),
      SelfCalibrate(s.projective, s.Xp, s.obs, full)};
  EXPECT_EQ(r.first.status, SelfCalibrationStatus::kOk) << r.first.Report();
  EXPECT_EQ(r.second.status, SelfCalibrationStatus::kOk) << r.second.Report();
  return r;
}

TEST(SelfCalibrate, ARungPredictedToWinIsAdjustedOnlyOnEveryTrack) {
  Random rng(533);
  const auto [A, s] = EightViews(rng, 1000, 150, 0.5);
  SelfCalibrationOptions fast;
  fast.calibration_points_per_view = 30;
  const auto [a, b] = WithAndWithoutPrediction(s, fast);
  ASSERT_FALSE(a.A.empty() || b.A.empty());
  EXPECT_EQ(a.model_chosen, "square pixels") << a.Report();
  EXPECT_EQ(a.model_chosen, b.model_chosen) << a.Report() << b.Report();
  EXPECT_NE(a.Report().find("square pixels rms (predicted)"), std::string::npos) << a.Report();
  EXPECT_EQ(b.Report().find("square pixels rms (predicted)"), std::string::npos) << b.Report();
  EXPECT_DOUBLE_EQ(a.A[0](1, 1), a.A[0](0, 0));  // held, not just near
  EXPECT_LE((a.A[0] - b.A[0]).norm(), 1e-5 * b.A[0].norm()) << a.A[0] << "\n" << b.A[0];
  EXPECT_NEAR(a.metric_rms, b.metric_rms, 1e-6 * b.metric_rms);
  EXPECT_LE(std::abs(a.A[0](0, 0) - A(0, 0)) / A(0, 0), 0.01) << a.Report();
  // Its focal 1σ: the general fit's with the aspect held (first order), near the adjusted one's.
  EXPECT_GT(a.focal_uncertainty, 0.0);
  EXPECT_NEAR(a.focal_uncertainty, b.focal_uncertainty, 0.1 * b.focal_uncertainty);
}

// The principal-point-at-prior rung skipped by its Gauss–Newton prediction (predict_rungs) leaves
// every result as fitting it does: with the prior 36 px off the true principal point the rung is
// not fitted and its predicted RMS is within 5 % of the fitted one; with the prior at the truth
// the rung is fitted and chosen either way.
TEST(SelfCalibrate, TheLadderSkipsOnlyTheRungsItsPredictionRulesOut) {
  Random rng(531);
  for (int trial = 0; trial < testing::Trials(3, 1); ++trial) {
    const auto [A, s] = EightViews(rng, 900, 150, 0.5);
    const Eigen::Vector2d truth = A.col(2).head<2>();
    for (const Eigen::Vector2d& prior :
         {Eigen::Vector2d(truth + Eigen::Vector2d(30, -20)), truth}) {
      SelfCalibrationOptions fast;
      fast.principal_points = {prior};
      const auto [a, b] = WithAndWithoutPrediction(s, fast);
      ASSERT_FALSE(a.A.empty() || b.A.empty());
      EXPECT_EQ(a.model_chosen, b.model_chosen) << a.Report() << b.Report();
      EXPECT_LE((a.A[0] - b.A[0]).norm(), 1e-9 * b.A[0].norm());
      EXPECT_NEAR(a.focal_uncertainty, b.focal_uncertainty, 1e-9 * b.focal_uncertainty);
      double predicted = -1, fitted = -1;
      for (const auto& st : a.stages)
        for (const auto& [name, value] : st.values)
          if (name == "principal point at prior rms (predicted)") predicted = value;
      for (const auto& st : b.stages)
        for (const auto& [name, value] : st.values)
          if (name == "principal point at prior rms") fitted = value;
      ASSERT_GT(fitted, 0.0) << b.Report();
      if (prior == truth) {
        EXPECT_EQ(a.model_chosen, "principal point at prior") << a.Report();
        EXPECT_EQ(predicted, -1.0) << a.Report();
      } else {
        ASSERT_GT(predicted, 0.0) << a.Report();
        EXPECT_NEAR(predicted, fitted, 0.05 * fitted) << a.Report() << b.Report();
        EXPECT_NE(a.Report().find("principal point at prior: not fitted (Gauss–Newton prediction"),
                  std::string::npos)
            << a.Report();
      }
    }
  }
}

// The fast path (seeded modulus search without random starts, hypotheses screened
// on a subset and refined once per distinct minimum) against the exhaustive one (1000 random
// starts, every hypothesis adjusted to convergence on all tracks): the same fit.
TEST(SelfCalibrate, ScreenedHypothesesReachTheFitOfTheExhaustiveSearch) {
  Random rng(523);
  for (int trial = 0; trial < testing::Trials(3, 1); ++trial) {
    const auto [A, s] = EightViews(rng, 900, 120, 0.5);
    SelfCalibrationOptions fast;
    SelfCalibrationOptions full;
    full.modulus.num_starts = full.modulus.min_starts_noisy = testing::Trials(1000, 200);
    full.verified_modulus_starts = full.modulus.min_starts_noisy;
    full.hypotheses_refined = 0;
    const SelfCalibrationResult a = SelfCalibrate(s.projective, s.Xp, s.obs, fast);
    const SelfCalibrationResult b = SelfCalibrate(s.projective, s.Xp, s.obs, full);
    ASSERT_EQ(a.status, SelfCalibrationStatus::kOk) << a.Report();
    ASSERT_EQ(b.status, SelfCalibrationStatus::kOk) << b.Report();
    EXPECT_NEAR(a.metric_rms, b.metric_rms, 1e-4 * b.metric_rms) << a.Report() << b.Report();
    EXPECT_NEAR(a.A[0](0, 0), b.A[0](0, 0), 1e-4 * b.A[0](0, 0));
    EXPECT_EQ(a.model_chosen, b.model_chosen);
    double tried_fast = 0, tried_full = 0;
    for (const auto& st : a.stages)
      for (const auto& [name, value] : st.values)
        if (name == "starts_tried") tried_fast = value;
    for (const auto& st : b.stages)
      for (const auto& [name, value] : st.values)
        if (name == "starts_tried") tried_full = value;
    EXPECT_LT(tried_fast, tried_full);
  }
  SelfCalibrationOptions o;
  o.hypotheses_refined = -1;
  EXPECT_THROW(o.Check(), std::invalid_argument);
  o = {};
  o.screen_iterations = 0;
  EXPECT_THROW(o.Check(), std::invalid_argument);
  o = {};
  o.screen_points_per_view = 0;
  EXPECT_THROW(o.Check(), std::invalid_argument);
  o = {};
  o.verified_modulus_starts = -1;
  EXPECT_THROW(o.Check(), std::invalid_argument);
}

TEST(SelfCalibrate, PureRotationIsCritical) {
  Random rng(510);
  const Eigen::Matrix3d A = rng.Intrinsics();
  const Eigen::Vector3d C(1, 2, 3);
  Matrix34dList P;
  for (int i = 0; i < 4; ++i) P.push_back(Pose(A, rng.Rotation(), C));
  const Scene s = Distort(rng, P, 0, 0.0);
  const SelfCalibrationResult r = SelfCalibrate(s.projective);
  EXPECT_EQ(r.status, SelfCalibrationStatus::kCritical);
  EXPECT_EQ(r.critical_motion, "pure rotation");
  EXPECT_FALSE(r.unobservable.empty());
}

TEST(SelfCalibrate, PureTranslationIsCriticalButGivesThePlaneAtInfinity) {
  Random rng(511);
  const Eigen::Matrix3d A = rng.Intrinsics();
  const Eigen::Matrix3d R = LookAt(Eigen::Vector3d(0, 0, -6), rng);
  Matrix34dList P;
  for (int i = 0; i < 4; ++i)
    P.push_back(Pose(
        A, R,
        Eigen::Vector3d(0, 0, -6) + Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal())));
  const Scene s = Distort(rng, P, 0, 0.0);
  const SelfCalibrationResult r = SelfCalibrate(s.projective);
  EXPECT_EQ(r.status, SelfCalibrationStatus::kCritical);
  EXPECT_EQ(r.critical_motion, "pure translation");
  EXPECT_UP_TO_SCALE(r.plane_at_infinity,
                     Eigen::Vector4d(s.G.transpose() * Eigen::Vector4d::UnitW()), 1e-6);
  EXPECT_NE(r.unobservable.front().find("intrinsic"), std::string::npos);
}

TEST(SelfCalibrate, TwoViewsAreTooFewForTheModulusConstraint) {
  Random rng(512);
  const Eigen::Matrix3d A = rng.Intrinsics();
  const Scene s = Distort(rng, {rng.CameraWithIntrinsics(A), rng.CameraWithIntrinsics(A)}, 0, 0.0);
  const SelfCalibrationResult r = SelfCalibrate(s.projective);
  EXPECT_EQ(r.status, SelfCalibrationStatus::kCritical);
  EXPECT_EQ(r.critical_motion, "too few views");
  // With the plane at infinity given, two views and one motion leave a one-parameter family.
  SelfCalibrationOptions o;
  o.plane_at_infinity = s.G.transpose() * Eigen::Vector4d::UnitW();
  const SelfCalibrationResult f = SelfCalibrate(s.projective, {}, {}, o);
  EXPECT_EQ(f.status, SelfCalibrationStatus::kCritical);
  EXPECT_EQ(f.critical_motion, "parallel rotation axes");
}

// Rotations about one axis (z) through the scene: planar motion; on a circle: orbital.
Matrix34dList AboutOneAxis(Random& rng, const Eigen::Matrix3d& A, int n, bool circle) {
  Matrix34dList P;
  const Eigen::Matrix3d R0 = LookAt(Eigen::Vector3d(6, 0, 1.5), rng);
  for (int i = 0; i < n; ++i) {
    const double th = 0.5 * i + rng.Uniform(-0.1, 0.1);
    const Eigen::Matrix3d Rz = Eigen::AngleAxisd(th, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const double r = circle ? 6.0 : rng.Uniform(4.0, 8.0);
    const Eigen::Vector3d C = Rz.transpose() * Eigen::Vector3d(r, 0, 1.5);
    P.push_back(Pose(A, R0 * Rz, C));
  }
  return P;
}

TEST(SelfCalibrate, OrbitalAndPlanarMotionAreNamedAndResolvedOnlyByConstraints) {
  Random rng(513);
  for (bool circle : {true, false}) {
    const Eigen::Matrix3d A = ZeroSkewSquare(rng, 900);
    const Scene s = Distort(rng, AboutOneAxis(rng, A, 7, circle), 40, 0.0);
    SelfCalibrationOptions o;
    o.plane_at_infinity = s.G.transpose() * Eigen::Vector4d::UnitW();
    const SelfCalibrationResult r = SelfCalibrate(s.projective, s.Xp, s.obs, o);
    EXPECT_EQ(r.status, SelfCalibrationStatus::kCritical) << r.Report();
    EXPECT_EQ(r.critical_motion, "parallel rotation axes") << r.Report();
    EXPECT_FALSE(r.unobservable.empty());
    o.calibration.zero_skew = true;
    const SelfCalibrationResult z = SelfCalibrate(s.projective, s.Xp, s.obs, o);
    ASSERT_EQ(z.status, SelfCalibrationStatus::kOk) << z.Report();
    EXPECT_EQ(z.critical_motion, circle ? "orbital (turntable) motion" : "planar motion")
        << z.Report();
    EXPECT_MATRIX_NEAR(z.A[0], A, 1e-6) << z.Report();
    if (!circle) continue;
    // A plane self-calibrated from the same orbit (the incremental stage's metric frame) is no
    // independent evidence: the orbit stays critical.
    o.plane_at_infinity_self_calibrated = true;
    const SelfCalibrationResult c = SelfCalibrate(s.projective, s.Xp, s.obs, o);
    EXPECT_EQ(c.status, SelfCalibrationStatus::kCritical) << c.Report();
    EXPECT_EQ(c.critical_motion, "orbital (turntable) motion") << c.Report();
    EXPECT_FALSE(c.unobservable.empty());
  }
}

TEST(SelfCalibrate, RejectsBadInput) {
  Random rng(514);
  const Matrix34dList P = {rng.Camera(), rng.Camera(), rng.Camera()};
  EXPECT_THROW(SelfCalibrate({P[0]}), std::invalid_argument);
  SelfCalibrationOptions o;
  o.intrinsics = "zoom";
  EXPECT_THROW(SelfCalibrate(P, {}, {}, o), std::invalid_argument);
  EXPECT_THROW(SelfCalibrate(P, {Eigen::Vector4d(0, 0, 0, 1)}, {{3, 0, Eigen::Vector2d(1, 1)}}),
               std::invalid_argument);
  EXPECT_THROW(SelfCalibrate(P, {Eigen::Vector4d::Zero()}), std::invalid_argument);
  Matrix34dList bad = P;
  bad[1](0, 0) = std::nan("");
  EXPECT_THROW(SelfCalibrate(bad), std::invalid_argument);
  o = {};
  o.intrinsics = "per_image";
  const SelfCalibrationResult r = SelfCalibrate(P, {}, {}, o);  // no principal points
  EXPECT_EQ(r.status, SelfCalibrationStatus::kFailed);
  EXPECT_NE(r.reason.find("principal_points"), std::string::npos);
}

// Eight views around the origin with one camera; view 5 with a 10 % longer focal length.
Matrix34dList RingOfViews(Random& rng, const Eigen::Matrix3d& A, int changed, double factor) {
  Matrix34dList P;
  for (int i = 0; i < 8; ++i) {
    const double a = 0.35 * i;
    const Eigen::Vector3d C(4.0 * std::sin(a), 0.8 * std::cos(1.7 * a), -4.0 * std::cos(a) - 1.0);
    Eigen::Matrix3d Ai = A;
    if (i == changed) Ai(0, 0) *= factor, Ai(1, 1) *= factor;
    P.push_back(Pose(Ai, LookAt(C, rng), C));
  }
  return P;
}

// Square pixels, the principal-point prior, 100 modulus starts instead of 1000 (the focal sweep
// supplies the winning start in both tests; 4× faster, which matters under the sanitizers).
SelfCalibrationOptions LadderOptions() {
  SelfCalibrationOptions o;
  o.bundle.square_pixels = true;
  o.principal_points = {Eigen::Vector2d(320, 240)};
  o.modulus.num_starts = o.modulus.min_starts_noisy = 100;
  return o;
}

TEST(SelfCalibrationLadder, DetectsAViewWhoseIntrinsicsChanged) {
  Random rng(551);
  const Eigen::Matrix3d A = ZeroSkewSquare(rng, 700.0);
  const Scene s = Distort(rng, RingOfViews(rng, A, 5, 1.1), 150, 0.3);
  SelfCalibrationOptions o = LadderOptions();
  const SelfCalibrationResult r = SelfCalibrate(s.projective, s.Xp, s.obs, o);
  // The constant model fails the gate, so the result is near-critical (not "ok"), with the view
  // named.
  ASSERT_EQ(r.status, SelfCalibrationStatus::kNearCritical) << r.Report();
  EXPECT_NE(r.reason.find("views 5"), std::string::npos) << r.reason;
  EXPECT_EQ(r.model_chosen, "intrinsics change") << r.Report();
  EXPECT_EQ(r.intrinsics_changes, std::vector<int>({5}));
  ASSERT_EQ(r.intrinsics_groups.size(), 8u);
  EXPECT_NE(r.intrinsics_groups[5], r.intrinsics_groups[0]);
  EXPECT_NEAR(r.A[0](0, 0), A(0, 0), 0.005 * A(0, 0));
  EXPECT_NEAR(r.A[5](0, 0), 1.1 * A(0, 0), 0.02 * A(0, 0));
  EXPECT_LE(r.metric_rms, 1.1 * r.projective_rms);
  // Without the rung the constant model is the best there is, and it fits worse.
  o.detect_intrinsics_changes = false;
  const SelfCalibrationResult c = SelfCalibrate(s.projective, s.Xp, s.obs, o);
  EXPECT_GT(c.metric_rms, 1.2 * r.metric_rms) << c.Report();
  EXPECT_TRUE(c.intrinsics_changes.empty());
}

TEST(SelfCalibrationLadder, KeepsTheGeneralModelWhenNothingChanged) {
  Random rng(552);
  const Eigen::Matrix3d A = ZeroSkewSquare(rng, 700.0);
  const Scene s = Distort(rng, RingOfViews(rng, A, -1, 1.0), 150, 0.3);
  SelfCalibrationOptions o = LadderOptions();
  const SelfCalibrationResult r = SelfCalibrate(s.projective, s.Xp, s.obs, o);
  ASSERT_EQ(r.status, SelfCalibrationStatus::kOk) << r.Report();
  EXPECT_TRUE(r.intrinsics_changes.empty());
  EXPECT_TRUE(r.model_chosen == "general" || r.model_chosen == "principal point at prior")
      << r.Report();
  EXPECT_NEAR(r.A[0](0, 0), A(0, 0), 0.005 * A(0, 0));
  bool ladder_reported = false;
  for (const auto& st : r.stages) ladder_reported |= st.name == "camera model" && st.status == "ok";
  EXPECT_TRUE(ladder_reported) << r.Report();
  SelfCalibrationOptions bad = o;
  bad.change_rms_ratio = 1.0;
  EXPECT_THROW(SelfCalibrate(s.projective, s.Xp, s.obs, bad), std::invalid_argument);
  bad = o;
  bad.focal_prior_sigma = 0.0;
  EXPECT_THROW(SelfCalibrate(s.projective, s.Xp, s.obs, bad), std::invalid_argument);
}

// The lens-distortion rung: SIMPLE_RADIAL on pinhole images (0.5 px noise) — BIC drops the k1 the
// noise alone pays for, says so in `fixed`, and the distortion is zero; off, k1 is estimated.
TEST(SelfCalibrationLadder, DropsALensDistortionTheDataDoNotPayFor) {
  Random rng(553);
  const auto [A, s] = EightViews(rng, 1000, 100, 0.5);
  SelfCalibrationOptions o;
  o.camera_model = CameraModel::kSimpleRadial;
  const SelfCalibrationResult r = SelfCalibrate(s.projective, s.Xp, s.obs, o);
  ASSERT_EQ(r.status, SelfCalibrationStatus::kOk) << r.Report();
  EXPECT_NE(r.model_chosen.find(", no lens distortion"), std::string::npos) << r.Report();
  for (const Eigen::Vector4d& d : r.distortion) EXPECT_TRUE(d.isZero(0.0)) << d.transpose();
  EXPECT_TRUE(std::any_of(r.fixed.begin(), r.fixed.end(), [](const std::string& f) {
    return f.find("lens distortion 0") != std::string::npos;
  })) << r.Report();
  EXPECT_NEAR(r.A[0](0, 0), A(0, 0), 0.02 * A(0, 0));
  o.distortion_rung = false;
  const SelfCalibrationResult kept = SelfCalibrate(s.projective, s.Xp, s.obs, o);
  ASSERT_EQ(kept.status, SelfCalibrationStatus::kOk) << kept.Report();
  EXPECT_EQ(kept.model_chosen.find("no lens distortion"), std::string::npos) << kept.Report();
  EXPECT_NE(kept.distortion[0](0), 0.0);
}

// Per-view intrinsics (a zoom: focal length 800–1600 px along eight views, each view's principal
// point at its own prior, 0.5 px noise): the ladder holds every principal point at its prior
// (BIC: 16 parameters fewer at no cost) and the focal lengths come out closer to the truth than
// with each view's principal point estimated; with priors 40 px off the truth it keeps the
// general model (the held fit fails the gate).
TEST(SelfCalibrationLadder, PerViewIntrinsicsHoldThePrincipalPointsAtTheirPriors) {
  Random rng(553);
  double err_ladder = 0.0, err_general = 0.0;
  const int trials = testing::Trials(4, 2);
  for (int trial = 0; trial < trials; ++trial) {
    Matrix34dList P;
    std::vector<Eigen::Matrix3d> A;
    std::vector<Eigen::Vector2d> pp;
    for (int i = 0; i < 8; ++i) {
      A.push_back(ZeroSkewSquare(rng, 800.0 + 100.0 * i + rng.Uniform(-20, 20)));
      pp.push_back(A.back().col(2).head<2>());
      const double a = 0.4 * i;
      const Eigen::Vector3d C(4.0 * std::sin(a), 1.5 * std::cos(1.3 * a), -4.0 * std::cos(a));
      P.push_back(Pose(A.back(), LookAt(C, rng), C));
    }
    const Scene s = Distort(rng, P, 120, 0.5);
    SelfCalibrationOptions o;
    o.intrinsics = "per_image";
    o.principal_points = pp;
    const SelfCalibrationResult r = SelfCalibrate(s.projective, s.Xp, s.obs, o);
    ASSERT_EQ(r.status, SelfCalibrationStatus::kOk) << "trial " << trial << "\n" << r.Report();
    EXPECT_EQ(r.model_chosen, "principal point at prior") << r.Report();
    ASSERT_FALSE(r.fixed.empty());
    EXPECT_NE(r.fixed.back().find("every view's principal point at its prior"), std::string::npos)
        << r.Report();
    SelfCalibrationOptions general = o;
    general.model_ladder = false;
    const SelfCalibrationResult g = SelfCalibrate(s.projective, s.Xp, s.obs, general);
    ASSERT_EQ(g.status, SelfCalibrationStatus::kOk) << g.Report();
    EXPECT_EQ(g.model_chosen, "general");
    for (int i = 0; i < 8; ++i) {
      EXPECT_MATRIX_NEAR(r.A[i].col(2).head<2>(), pp[i], 1e-9);  // held
      err_ladder += std::abs(r.A[i](0, 0) / A[i](0, 0) - 1.0);
      err_general += std::abs(g.A[i](0, 0) / A[i](0, 0) - 1.0);
    }
    // Priors 40 px off: the general model.
    SelfCalibrationOptions off = o;
    for (auto& c : off.principal_points) c += Eigen::Vector2d(40.0, -30.0);
    const SelfCalibrationResult w = SelfCalibrate(s.projective, s.Xp, s.obs, off);
    ASSERT_EQ(w.status, SelfCalibrationStatus::kOk) << w.Report();
    EXPECT_EQ(w.model_chosen, "general") << w.Report();
  }
  EXPECT_LT(err_ladder, 0.7 * err_general)
      << err_ladder / (8 * trials) << " vs " << err_general / (8 * trials);
}

}  // namespace
}  // namespace stratview
