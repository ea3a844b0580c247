#include "stratview/affine/chirality.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <stdexcept>

#include "stratview/base/random.h"
#include "testing/scenes.h"

namespace stratview {
namespace {

using testing::kTrials;

// A metric scene seen by every camera, mapped by a random space homography H (cameras P H,
// points H⁻¹ X), each camera and point scaled by a random non-zero factor of random sign.
struct Scene {
  Matrix34dList Ps;
  Vector4dList X;
  std::vector<Observation> obs;
  Eigen::Matrix4d H;
};

Scene MakeScene(Random& rng, int cameras = 8, int points = 60) {
  Scene s;
  s.H = rng.SpaceHomography();
  const Eigen::Matrix4d Hi = s.H.inverse();
  auto scale = [&] { return (rng.Uniform(0, 1) < 0.5 ? -1.0 : 1.0) * rng.Uniform(0.5, 2.0); };
  for (int i = 0; i < cameras; ++i) s.Ps.push_back(scale() * rng.Camera() * s.H);
  for (int j = 0; j < points; ++j) s.X.push_back(scale() * (Hi * rng.PointNearOrigin()));
  for (int i = 0; i < cameras; ++i)
    for (int j = 0; j < points; ++j) {
      const Eigen::Vector3d x = s.Ps[i] * s.X[j];
      s.obs.push_back({i, j, x.hnormalized()});
    }
  return s;
}

TEST(Chirality, CofactorCentreIsTheSignedCentre) {
  Random rng(7);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Matrix3x4d P = rng.Camera() * rng.SpaceHomography();
    const Eigen::Vector4d C = CofactorCentre(P);
    EXPECT_LT((P * C).norm(), 1e-9 * P.norm() * C.norm());
    EXPECT_NEAR(C(3), -P.leftCols<3>().determinant(), 1e-9 * std::abs(C(3)));
  }
}

TEST(Chirality, SignsMakeEveryObservationConsistent) {
  Random rng(8);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Scene s = MakeScene(rng);
    const ChiralitySigns c = SolveChiralitySigns(s.Ps, s.X, s.obs);
    EXPECT_EQ(c.consistent, 1.0);
    for (const auto& o : s.obs)
      EXPECT_GT(c.camera[o.camera] * c.point[o.point] * s.Ps[o.camera].row(2).dot(s.X[o.point]),
                0.0);
  }
}

TEST(Chirality, TheTruePlaneIsQuasiAffineAPlaneThroughThePointsIsNot) {
  Random rng(9);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Scene s = MakeScene(rng);
    // The plane at infinity of the metric frame, in the reconstruction's: π = Hᵀ (0, 0, 0, 1).
    const Eigen::Vector4d pi = s.H.transpose() * Eigen::Vector4d::UnitW();
    const QuasiAffineCheck ok = CheckQuasiAffine(s.Ps, s.X, s.obs, pi);
    EXPECT_TRUE(ok.quasi_affine())
        << ok.point_violations << " points, " << ok.camera_violations << " cameras";
    EXPECT_EQ(ok.points, 60);
    // A plane through the middle of the cloud (metric frame: normal n through the origin).
    Eigen::Vector4d cut = Eigen::Vector4d::Zero();
    cut.head<3>() = Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
    const QuasiAffineCheck bad = CheckQuasiAffine(s.Ps, s.X, s.obs, s.H.transpose() * cut);
    EXPECT_FALSE(bad.quasi_affine());
    EXPECT_GT(bad.point_violations, 0);
    EXPECT_LT(bad.point_violations, 60);
  }
}

TEST(Chirality, AMismatchedPointIsLeftOut) {
  Random rng(10);
  Scene s = MakeScene(rng, 6, 30);
  // A point behind camera 0 (its centre pushed away from the scene), seen by every camera.
  const Eigen::Vector4d c0 = s.H * CofactorCentre(s.Ps[0]);  // metric frame (up to scale)
  const Eigen::Vector3d centre = c0.hnormalized();
  const Eigen::Vector4d behind = s.H.inverse() * (1.5 * centre).homogeneous();
  s.X.push_back(behind);
  for (int i = 0; i < 6; ++i) s.obs.push_back({i, 30, (s.Ps[i] * behind).hnormalized()});
  const ChiralitySigns c = SolveChiralitySigns(s.Ps, s.X, s.obs);
  EXPECT_LT(c.consistent, 1.0);
  EXPECT_GE(c.consistent, 1.0 - 1.0 / 186.0);  // only the point's observation by camera 0
  const QuasiAffineCheck q =
      CheckQuasiAffine(s.Ps, s.X, s.obs, s.H.transpose() * Eigen::Vector4d::UnitW());
  EXPECT_EQ(q.points, 30);
  EXPECT_TRUE(q.quasi_affine());
}

TEST(Chirality, BadInputIsAClearError) {
  Random rng(11);
  const Scene s = MakeScene(rng, 3, 10);
  std::vector<Observation> out = s.obs;
  out.push_back({3, 0, Eigen::Vector2d::Zero()});
  EXPECT_THROW(SolveChiralitySigns(s.Ps, s.X, out), std::invalid_argument);
  EXPECT_THROW(CheckQuasiAffine(s.Ps, s.X, s.obs, Eigen::Vector4d::Zero()), std::invalid_argument);
  Vector4dList X = s.X;
  X[0].setZero();
  EXPECT_THROW(SolveChiralitySigns(s.Ps, X, s.obs), std::invalid_argument);
  Matrix34dList Ps = s.Ps;
  Ps[1].setZero();
  EXPECT_THROW(SolveChiralitySigns(Ps, s.X, s.obs), std::invalid_argument);
  EXPECT_THROW(SolveChiralitySigns({}, s.X, {}), std::invalid_argument);
  EXPECT_THROW(CofactorCentre(Matrix3x4d::Zero()), std::invalid_argument);
}

}  // namespace
}  // namespace stratview
