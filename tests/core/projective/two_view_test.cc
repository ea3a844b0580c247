#include "stratview/projective/two_view.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <limits>

#include "stratview/base/decompositions.h"
#include "stratview/base/homogeneous.h"
#include "stratview/base/random.h"
#include "stratview/camera/camera.h"
#include "testing/matchers.h"
#include "testing/scenes.h"

namespace stratview {
namespace {

using testing::kIdentityTol;
using testing::kTrials;

double EpipolarResidual(const Eigen::Matrix3d& F, const Eigen::Vector3d& x1,
                        const Eigen::Vector3d& x2) {
  return std::abs(x2.normalized().dot(F.normalized() * x1.normalized()));
}

TEST(FundamentalFromProjections, SatisfiesTheEpipolarConstraint) {
  Random rng(11);
  for (int trial = 0; trial < kTrials; ++trial) {
    const auto s = testing::MakeTwoViewScene(rng);
    const Eigen::Matrix3d F = FundamentalFromProjections(s.P1, s.P2);
    for (size_t i = 0; i < s.X.size(); ++i) EXPECT_LE(EpipolarResidual(F, s.x1[i], s.x2[i]), 1e-12);
    // seed 001 Prop. 4.4: P2ᵀ F P1 is antisymmetric.
    const Eigen::Matrix4d M = s.P2.transpose() * F * s.P1;
    EXPECT_VANISHES(M + M.transpose(), M.norm(), 1e-12);
  }
}

TEST(FundamentalFromProjections, IsInvariantUpToScaleUnderSpaceHomography) {
  Random rng(12);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera();
    const Eigen::Matrix4d H = rng.SpaceHomography();
    EXPECT_UP_TO_SCALE(FundamentalFromProjections(P1 * H, P2 * H),
                       FundamentalFromProjections(P1, P2), kIdentityTol);
  }
}

TEST(FundamentalFromProjections, HandlesAFirstCameraAtInfinity) {
  Random rng(13);
  Matrix3x4d P1 = rng.Camera();
  const Matrix3x4d P2 = rng.Camera();
  P1.col(2) = 0.5 * P1.col(0) + 0.25 * P1.col(1);  // det P1 = 0, rank 3
  ASSERT_FALSE(IsFiniteCamera(P1));
  const Eigen::Matrix3d F = FundamentalFromProjections(P1, P2);
  for (int k = 0; k < 10; ++k) {
    const Eigen::Vector4d X = rng.PointNearOrigin();
    EXPECT_LE(EpipolarResidual(F, P1 * X, P2 * X), 1e-12);
  }
}

TEST(FundamentalFromProjections, KeepsTheScaleOfEquationThirteen) {
  Random rng(14);
  const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera();
  const Eigen::Matrix3d H = P2.leftCols<3>() * P1.leftCols<3>().inverse();
  const Eigen::Vector3d e2 = P2.col(3) - H * P1.col(3);
  EXPECT_MATRIX_NEAR(FundamentalFromProjections(P1, P2), Skew(e2) * H, kIdentityTol);
  // Scaling the cameras scales F accordingly: F(aP1, bP2) = (b²/a) F.
  EXPECT_MATRIX_NEAR(FundamentalFromProjections(2.0 * P1, 3.0 * P2),
                     (9.0 / 2.0) * FundamentalFromProjections(P1, P2), kIdentityTol);
}

TEST(Epipoles, AreTheKernelsOfFAndItsTranspose) {
  Random rng(15);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera();
    const Eigen::Matrix3d F = FundamentalFromProjections(P1, P2);
    const EpipolePair e = Epipoles(F);
    EXPECT_NEAR(e.e1.norm(), 1.0, 1e-14);
    EXPECT_VANISHES(F * e.e1, F.norm(), 1e-12);
    EXPECT_VANISHES(F.transpose() * e.e2, F.norm(), 1e-12);
    // They are the images of the other optical centre (eq. 12).
    EXPECT_UP_TO_SCALE(e.e2, P2 * OpticalCenter(P1), kIdentityTol);
    EXPECT_UP_TO_SCALE(e.e1, P1 * OpticalCenter(P2), kIdentityTol);
    EXPECT_UP_TO_SCALE(e.e2, SecondEpipole(P1, P2), kIdentityTol);
  }
}

TEST(EpipolarProjection, SatisfiesEquationTwentyFour) {
  Random rng(16);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera();
    const Eigen::Matrix3d F = FundamentalFromProjections(P1, P2);
    const Eigen::Matrix3d S = EpipolarProjection(F);
    const Eigen::Vector3d e2 = Epipoles(F).e2;
    EXPECT_MATRIX_NEAR(Skew(e2) * S, F, kIdentityTol);     // F = [e2]ₓ S
    EXPECT_VANISHES(S.transpose() * e2, S.norm(), 1e-12);  // Sᵀ e2 = 0
    // eq. (16) form from the cameras: scale-consistent with e2 = SecondEpipole (eq. 12).
    const Eigen::Vector3d e2s = SecondEpipole(P1, P2);
    const Eigen::Matrix3d Sp = EpipolarProjectionFromProjections(P1, P2);
    EXPECT_MATRIX_NEAR(Skew(e2s) * Sp, F, kIdentityTol);
    // S flips with the sign chosen for the unit e2.
    const double sign = e2s.dot(e2) > 0 ? 1.0 : -1.0;
    EXPECT_MATRIX_NEAR(Sp, sign * S / e2s.norm(), kIdentityTol);
    // S x1 lies on the epipolar line of x1 and on the line ⟨e2⟩ (§3.4).
    const Eigen::Vector3d x1(rng.Normal(), rng.Normal(), 1.0);
    EXPECT_LE(std::abs((F * x1).normalized().dot((S * x1).normalized())), 1e-12);
    EXPECT_LE(std::abs(e2.dot((S * x1).normalized())), 1e-12);
  }
}

TEST(EpipolarProjection, TheUnsignedFormPrintedInTheSeedDoesNotFactorF) {
  // Documents the misprint: S = +[e2]ₓF/‖e2‖² gives [e2]ₓS = −F.
  Random rng(17);
  const Eigen::Matrix3d F = FundamentalFromProjections(rng.Camera(), rng.Camera());
  const Eigen::Vector3d e2 = Epipoles(F).e2;
  const Eigen::Matrix3d S_misprint = Skew(e2) * F;
  EXPECT_MATRIX_NEAR(Skew(e2) * S_misprint, -F, kIdentityTol);
}

TEST(SwappedEpipolarProjection, IsTheEpipolarProjectionOfTheSwappedPair) {
  Random rng(18);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Eigen::Matrix3d F = FundamentalFromProjections(rng.Camera(), rng.Camera());
    EXPECT_UP_TO_SCALE(SwappedEpipolarProjection(F), EpipolarProjection(F.transpose()),
                       kIdentityTol);
  }
}

TEST(DualFundamental, FactorsFBackAndKillsTheEpipoles) {
  Random rng(19);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Eigen::Matrix3d F = FundamentalFromProjections(rng.Camera(), rng.Camera());
    const Eigen::Matrix3d G = DualFundamental(F);
    const EpipolePair e = Epipoles(F);
    EXPECT_MATRIX_NEAR(Skew(e.e2) * G * Skew(e.e1), F, kIdentityTol);  // F = [e2]ₓ G [e1]ₓ
    EXPECT_VANISHES(G * e.e1, G.norm(), 1e-12);
    EXPECT_VANISHES(G.transpose() * e.e2, G.norm(), 1e-12);
    // G l = S m for the epipolar line l = e1 × m (§3.4).
    const Eigen::Vector3d m(rng.Normal(), rng.Normal(), 1.0);
    EXPECT_UP_TO_SCALE(G * e.e1.cross(m), EpipolarProjection(F) * m, kIdentityTol);
  }
}

TEST(CanonicalProjective, ReproducesTheCamerasExactly) {
  Random rng(20);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera();
    const CanonicalProjectivePair c = CanonicalProjective(P1, P2);
    EXPECT_MATRIX_NEAR(c.first * c.T, P1, kIdentityTol);
    EXPECT_MATRIX_NEAR(c.second * c.T, P2, kIdentityTol);
    EXPECT_NEAR(c.e_N.norm(), 1.0, 1e-14);
    EXPECT_VANISHES(c.S.transpose() * c.e_N, c.S.norm(), 1e-12);
    EXPECT_UP_TO_SCALE(Skew(c.e_N) * c.S, FundamentalFromProjections(P1, P2), kIdentityTol);
  }
}

TEST(CanonicalProjective, InvariantDescriptionIsUnchangedBySpaceHomography) {
  Random rng(21);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera();
    const Eigen::Matrix4d H = rng.SpaceHomography();
    const CanonicalProjectivePair a = CanonicalProjective(P1, P2);
    const CanonicalProjectivePair b = CanonicalProjective(P1 * H, P2 * H);
    // Projective invariants are defined up to scale (seed 000 §4.2): S up to scale, the unit
    // e_N up to sign.
    EXPECT_UP_TO_SCALE(b.S, a.S, kIdentityTol);
    EXPECT_UP_TO_SCALE(b.e_N, a.e_N, kIdentityTol);
    EXPECT_NEAR(b.e_N.norm(), 1.0, 1e-14);
  }
}

// Numerical rank of the Jacobian of a map ℝ²⁴ → ℝᵐ at (P1, P2) by central differences.
template <typename Fn>
int JacobianRank(const Matrix3x4d& P1, const Matrix3x4d& P2, Fn fn) {
  const Eigen::VectorXd f0 = fn(P1, P2);
  Eigen::MatrixXd J(f0.size(), 24);
  const double h = 1e-6;
  for (int k = 0; k < 24; ++k) {
    Matrix3x4d A1 = P1, A2 = P2, B1 = P1, B2 = P2;
    const double s1 = k < 12 ? P1.norm() : P2.norm();
    if (k < 12) {
      A1(k % 3, k / 3) += h * s1;
      B1(k % 3, k / 3) -= h * s1;
    } else {
      A2((k - 12) % 3, (k - 12) / 3) += h * s1;
      B2((k - 12) % 3, (k - 12) / 3) -= h * s1;
    }
    J.col(k) = (fn(A1, A2) - fn(B1, B2)) / (2.0 * h);
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(J);
  const auto& s = svd.singularValues();
  int rank = 0;
  for (int i = 0; i < s.size(); ++i) rank += s(i) > 1e-5 * s(0);
  return rank;
}

Eigen::VectorXd Flatten(const Eigen::MatrixXd& m) {
  return Eigen::Map<const Eigen::VectorXd>(m.data(), m.size());
}

TEST(CanonicalProjective, HasSevenInvariantAndFifteenTransformParameters) {
  EXPECT_EQ(CanonicalProjectivePair::Parameters().invariant, 7);
  EXPECT_EQ(CanonicalProjectivePair::Parameters().transform, 15);
  EXPECT_EQ(CanonicalProjectivePair::Parameters().total(), 22);
  Random rng(22);
  const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera();
  // Invariant description up to its global scale: F/‖F‖ with a fixed sign.
  const int rank = JacobianRank(P1, P2, [](const Matrix3x4d& a, const Matrix3x4d& b) {
    const CanonicalProjectivePair c = CanonicalProjective(a, b);
    Eigen::Matrix3d F = Skew(c.e_N) * c.S;
    F /= F.norm();
    if (F(0, 0) < 0) F = -F;
    return Flatten(F);
  });
  EXPECT_EQ(rank, 7);
  // The transformations: the map G ↦ ([I|0]G, [S|e_N]G) on 4×4 G, modulo scale.
  const CanonicalProjectivePair c = CanonicalProjective(P1, P2);
  Eigen::MatrixXd M(24, 16);
  for (int k = 0; k < 16; ++k) {
    Eigen::Matrix4d G = Eigen::Matrix4d::Zero();
    G(k % 4, k / 4) = 1.0;
    Eigen::VectorXd v(24);
    v << Flatten(c.first * G), Flatten(c.second * G);
    M.col(k) = v;
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(M);
  int group_rank = 0;
  for (int i = 0; i < 16; ++i) group_rank += svd.singularValues()(i) > 1e-9;
  EXPECT_EQ(group_rank - 1, 15);  // one dimension is the common projective scale
}

TEST(CamerasFromFundamental, RealizesF) {
  Random rng(23);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Eigen::Matrix3d F = FundamentalFromProjections(rng.Camera(), rng.Camera());
    const Eigen::Vector3d a(rng.Normal(), rng.Normal(), rng.Normal());
    const CameraPair p = CamerasFromFundamental(F, a, rng.Uniform(0.5, 2.0));
    EXPECT_MATRIX_NEAR(p.P1.leftCols<3>(), Eigen::Matrix3d::Identity(), 0.0);
    EXPECT_VANISHES(p.P1.col(3), 1.0, 0.0);
    EXPECT_UP_TO_SCALE(FundamentalFromProjections(p.P1, p.P2), F, kIdentityTol);
    const FundamentalFactorization f = FactorizeFundamental(F, rng.Uniform(0.1, 3.0));
    EXPECT_MATRIX_NEAR(Skew(f.t) * f.M, F, kIdentityTol);  // Prop. 4.6, F = [t]ₓ M exactly
  }
}

TEST(CamerasFromFundamental, AllRealizationsDifferByASpaceHomography) {
  // seed 001 Theorem 4.8.
  Random rng(24);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera();
    const Eigen::Matrix3d F = FundamentalFromProjections(P1, P2);
    const CameraPair q = CamerasFromFundamental(
        F, Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()), rng.Uniform(0.5, 2.0));
    const PairTransform g = TransformBetweenCameraPairs(P1, P2, q.P1, q.P2);
    EXPECT_LE(g.residual, 1e-10);
    EXPECT_UP_TO_SCALE(P1 * g.G, q.P1, 1e-8);
    EXPECT_UP_TO_SCALE(P2 * g.G, q.P2, 1e-8);
    // ... whereas a pair with another F is not reachable.
    const PairTransform bad = TransformBetweenCameraPairs(P1, P2, q.P1, rng.Camera());
    EXPECT_GT(bad.residual, 1e-3);
  }
}

TEST(TwoViewInput, RejectsBadFundamentalMatrices) {
  Random rng(25);
  const Eigen::Matrix3d F = FundamentalFromProjections(rng.Camera(), rng.Camera());
  Eigen::Matrix3d F3 = F;
  F3(0, 0) += 0.1 * F.norm();  // rank 3
  EXPECT_THROW(Epipoles(F3), std::invalid_argument);
  EXPECT_THROW(EpipolarProjection(F3), std::invalid_argument);
  EXPECT_THROW(CamerasFromFundamental(F3), std::invalid_argument);
  const Eigen::Matrix3d F1 = Eigen::Vector3d(1, 2, 3) * Eigen::RowVector3d(4, 5, 6);  // rank 1
  EXPECT_THROW(Epipoles(F1), std::invalid_argument);
  EXPECT_THROW(EnforceRank2(F1), std::invalid_argument);
  EXPECT_THROW(Epipoles(Eigen::Matrix3d::Zero()), std::invalid_argument);
  Eigen::Matrix3d Fnan = F;
  Fnan(2, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(Epipoles(Fnan), std::invalid_argument);
  // EnforceRank2 repairs a noisy F.
  EXPECT_NO_THROW(Epipoles(EnforceRank2(F3)));
  try {
    Epipoles(F3);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rank 3"), std::string::npos) << e.what();
  }
}

TEST(TwoViewInput, RejectsCoincidentCentresAndCentresAtInfinity) {
  Random rng(26);
  const Matrix3x4d P1 = rng.Camera();
  // Same centre, different rotation and intrinsics: P2 = A2 R2 [I | −C].
  const Eigen::Vector3d C = OpticalCenter(P1).head<3>();
  Matrix3x4d P2;
  const Eigen::Matrix3d M2 = rng.Intrinsics() * rng.Rotation();
  P2.leftCols<3>() = M2;
  P2.col(3) = -M2 * C;
  EXPECT_THROW(FundamentalFromProjections(P1, P2), std::invalid_argument);
  EXPECT_THROW(SecondEpipole(P1, P2), std::invalid_argument);
  EXPECT_THROW(CanonicalProjective(P1, P2), std::invalid_argument);
  try {
    FundamentalFromProjections(P1, P2);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("coincident"), std::string::npos) << e.what();
  }
  Matrix3x4d Pinf = rng.Camera();
  Pinf.col(2) = Pinf.col(0) - Pinf.col(1);
  EXPECT_THROW(CanonicalProjective(Pinf, rng.Camera()), std::invalid_argument);
  Matrix3x4d Pnan = rng.Camera();
  Pnan(0, 3) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(FundamentalFromProjections(Pnan, rng.Camera()), std::invalid_argument);
}

}  // namespace
}  // namespace stratview
