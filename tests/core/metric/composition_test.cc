#include "stratview/metric/composition.h"

#include <gtest/gtest.h>

#include "stratview/base/random.h"
#include "stratview/camera/camera.h"
#include "stratview/metric/euclidean.h"
#include "testing/matchers.h"
#include "testing/scenes.h"

namespace stratview {
namespace {

using testing::kIdentityTol;
using testing::kTrials;

TEST(EuclideanComposition, EquationsThirtyOneThirtyTwoAndFortySevenHold) {
  Random rng(91);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera(), P3 = rng.Camera();
    const RelativeMotion m12 = RelativeMotionFromProjections(P1, P2);
    const RelativeMotion m23 = RelativeMotionFromProjections(P2, P3);
    const RelativeMotion m13 = RelativeMotionFromProjections(P1, P3);
    const double alpha1 = m13.T.norm() / m12.T.norm(), alpha2 = m23.T.norm() / m12.T.norm();
    const EuclideanComposition c =
        ComposeEuclidean(m12.R, m12.T.normalized(), m23.R, m23.T.normalized(), alpha2);
    EXPECT_MATRIX_NEAR(c.R13, m13.R, kIdentityTol);                               // eq. (31)
    EXPECT_MATRIX_NEAR(c.alpha1_t13, alpha1 * m13.T.normalized(), kIdentityTol);  // eq. (32)
    const Eigen::Vector2d a =
        TranslationRatios(m23.R, m12.T.normalized(), m23.T.normalized(), m13.T.normalized());
    EXPECT_NEAR(a(0), alpha1, 1e-9 * alpha1);
    EXPECT_NEAR(a(1), alpha2, 1e-9 * alpha2);
  }
}

TEST(CanonicalEuclideanNView, ReproducesTheCamerasWithTableFourCounts) {
  Random rng(92);
  for (int n = 2; n <= 10; ++n) {
    Matrix34dList P;
    for (int i = 0; i < n; ++i) P.push_back(rng.Camera());
    const CanonicalEuclideanNView c = CanonicalEuclideanNViewFromProjections(P);
    EXPECT_EQ(c.parameters.invariant, 11 * n - 7);
    EXPECT_EQ(c.parameters.total(), 11 * n);
    for (int i = 0; i < n; ++i) EXPECT_MATRIX_NEAR(c.cameras[i] * c.T, P[i], 1e-9);
    EXPECT_NEAR(c.alpha[1], 1.0, 1e-12);
    const CanonicalDisplacementNView d = CanonicalDisplacementNViewFromProjections(P);
    EXPECT_EQ(d.parameters.invariant, 11 * n - 6);
    EXPECT_EQ(d.parameters.total(), 11 * n);
    for (int i = 0; i < n; ++i) {
      EXPECT_MATRIX_NEAR(d.cameras[i] * d.T, P[i], 1e-9);
      Matrix3x4d expected;
      expected << d.R[i], d.translation[i];
      EXPECT_MATRIX_NEAR(d.cameras[i], d.scale[i] * d.A[i] * expected, 1e-9);
    }
  }
}

TEST(TranslationRatios, RejectsCollinearCentres) {
  Random rng(93);
  const Eigen::Vector3d t(0.0, 0.6, 0.8);
  EXPECT_THROW(TranslationRatios(rng.Rotation(), t, t, -t), std::invalid_argument);
}

}  // namespace
}  // namespace stratview
