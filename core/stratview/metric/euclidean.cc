#include "stratview/metric/euclidean.h"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>

#include "stratview/affine/infinity_homography.h"
#include "stratview/base/check.h"
#include "stratview/base/decompositions.h"
#include "stratview/base/homogeneous.h"
#include "stratview/camera/camera.h"
#include "stratview/projective/reconstruction.h"

namespace stratview {

void CheckRotation(const Eigen::Matrix3d& R, double tol, const char* name) {
  CheckFinite(R, name);
  STRATVIEW_CHECK(
      (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() <= tol && R.determinant() > 0.0,
      name << " is not a rotation matrix");
}

Eigen::Matrix3d EssentialFromMotion(const Eigen::Matrix3d& R, const Eigen::Vector3d& T) {
  CheckRotation(R);
  CheckFinite(T, "T");
  STRATVIEW_CHECK(T.norm() > 0.0, "T = 0: no translation, the essential matrix vanishes");
  return Skew(T) * R;
}

Eigen::Matrix3d FundamentalFromEssential(const Eigen::Matrix3d& E, const Eigen::Matrix3d& A1,
                                         const Eigen::Matrix3d& A2) {
  CheckFinite(E, "E");
  KruppaFromIntrinsics(A1);  // validates A1
  KruppaFromIntrinsics(A2);
  return A2.inverse().transpose() * E * A1.inverse();
}

Eigen::Matrix3d EssentialFromFundamental(const Eigen::Matrix3d& F, const Eigen::Matrix3d& A1,
                                         const Eigen::Matrix3d& A2) {
  CheckFinite(F, "F");
  KruppaFromIntrinsics(A1);
  KruppaFromIntrinsics(A2);
  return A2.transpose() * F * A1;
}

void CheckEssential(const Eigen::Matrix3d& E, double tol) {
  CheckFinite(E, "E");
  CheckPositive(tol, "tol");
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(E);
  const Eigen::Vector3d s = svd.singularValues();
  STRATVIEW_CHECK(s(0) > 0.0, "E is the zero matrix");
  STRATVIEW_CHECK(
      s(2) <= tol * s(0) && (s(0) - s(1)) <= tol * s(0),
      "E is not an essential matrix (singular values " << s.transpose() << "; expected (s, s, 0))");
}

RelativeMotion RelativeMotionFromProjections(const Matrix3x4d& P1, const Matrix3x4d& P2) {
  const CameraDecomposition d1 = DecomposeCamera(P1);
  const CameraDecomposition d2 = DecomposeCamera(P2);
  RelativeMotion m;
  m.R = d2.R * d1.R.transpose();
  m.T = d2.T - m.R * d1.T;
  return m;
}

std::array<RelativeMotion, 4> EssentialCandidates(const Eigen::Matrix3d& E) {
  CheckEssential(E);
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(E, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d U = svd.matrixU();
  Eigen::Matrix3d V = svd.matrixV();
  if (U.determinant() < 0.0) U.col(2) *= -1.0;
  if (V.determinant() < 0.0) V.col(2) *= -1.0;
  Eigen::Matrix3d W;
  W << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  const Eigen::Matrix3d Ra = U * W * V.transpose();
  const Eigen::Matrix3d Rb = U * W.transpose() * V.transpose();
  const Eigen::Vector3d t = U.col(2);
  return {RelativeMotion{Ra, t}, RelativeMotion{Ra, -t}, RelativeMotion{Rb, t},
          RelativeMotion{Rb, -t}};
}

EssentialDecomposition DecomposeEssential(const Eigen::Matrix3d& E, const Vector3dList& x1,
                                          const Vector3dList& x2) {
  STRATVIEW_CHECK(x1.size() == x2.size(), "x1 and x2 have different lengths");
  STRATVIEW_CHECK(!x1.empty(), "at least one correspondence is needed for the cheirality test");
  const auto candidates = EssentialCandidates(E);
  Matrix3x4d P1 = Matrix3x4d::Zero();
  P1.leftCols<3>().setIdentity();
  EssentialDecomposition best;
  best.num_in_front = -1;
  int second_best = -1;
  for (const RelativeMotion& c : candidates) {
    Matrix3x4d P2;
    P2.leftCols<3>() = c.R;
    P2.col(3) = c.T;
    int in_front = 0;
    const Matrix34dList Ps = {P1, P2};
    for (size_t i = 0; i < x1.size(); ++i) {
      CheckFinite(x1[i], "x1");
      CheckFinite(x2[i], "x2");
      const Eigen::Vector4d X = TriangulatePointUnchecked(Ps, {x1[i], x2[i]});
      const double d1 = X(2) * X(3);
      const double d2 = (P2 * X)(2) * X(3);
      if (d1 > 0.0 && d2 > 0.0) ++in_front;
    }
    if (in_front > best.num_in_front) {
      second_best = best.num_in_front;
      best.R = c.R;
      best.t = c.T;
      best.num_in_front = in_front;
    } else if (in_front > second_best) {
      second_best = in_front;
    }
  }
  best.num_points = static_cast<int>(x1.size());
  STRATVIEW_CHECK(best.num_in_front > 0,
                  "no (R, t) candidate puts any point in front of both cameras");
  STRATVIEW_CHECK(best.num_in_front > second_best,
                  "cheirality is ambiguous: two candidates explain the points equally well");
  return best;
}

CanonicalEuclideanPair CanonicalEuclidean(const Matrix3x4d& P1, const Matrix3x4d& P2) {
  const CameraDecomposition d1 = DecomposeCamera(P1);
  const CameraDecomposition d2 = DecomposeCamera(P2);
  CanonicalEuclideanPair c;
  c.A1 = d1.A;
  c.A2 = d2.A;
  c.R = d2.R * d1.R.transpose();
  const Eigen::Vector3d T = d2.T - c.R * d1.T;
  c.baseline = T.norm();
  STRATVIEW_CHECK(c.baseline > 1e-12 * (d1.T.norm() + d2.T.norm() + 1e-300),
                  "coincident camera centres: the direction of translation is undefined");
  c.t = T / c.baseline;
  c.scale_ratio = d2.scale / d1.scale;
  c.first.setZero();
  c.first.leftCols<3>() = c.A1;
  c.second.leftCols<3>() = c.scale_ratio * c.A2 * c.R;
  c.second.col(3) = c.scale_ratio * c.A2 * c.t;
  c.T.setZero();
  c.T.topLeftCorner<3, 3>() = d1.R;
  c.T.topRightCorner<3, 1>() = d1.T;
  c.T(3, 3) = c.baseline;
  c.T *= d1.scale;
  return c;
}

Eigen::Matrix4d ProjectiveToAffine(const Eigen::Vector3d& r_inf_N) {
  CheckFinite(r_inf_N, "r_inf_N");
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.block<1, 3>(3, 0) = r_inf_N.transpose();
  return T;
}

Eigen::Matrix4d AffineToMetric(const Eigen::Matrix3d& A1) {
  KruppaFromIntrinsics(A1);  // validates
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = A1;
  return T;
}

StratifiedFactorization FactorizeStratified(const Matrix3x4d& P1, const Matrix3x4d& P2) {
  const NormalizedAffineQuantities q = NormalizedAffine(P1, P2);
  const CameraDecomposition d1 = DecomposeCamera(P1);
  StratifiedFactorization f;
  f.scale = d1.scale;
  const double lambda = q.e_norm / d1.scale;
  f.T_P = ProjectiveToAffine(q.r_inf_N);
  f.T_A = AffineToMetric(d1.A);
  f.D = Eigen::Matrix4d::Identity();
  f.D.topLeftCorner<3, 3>() = d1.R;
  f.D.topRightCorner<3, 1>() = d1.T / lambda;
  f.Lambda = Eigen::Vector4d(1.0, 1.0, 1.0, lambda).asDiagonal();
  return f;
}

StratifiedPlane StratifyPlane(const Matrix3x4d& P1, const Matrix3x4d& P2,
                              const Eigen::Vector4d& plane) {
  StratifiedPlane s;
  s.nu = AffinePlaneVector(P1, P2, plane);
  s.r = PlaneAtInfinityVector(P1, P2) + s.nu;
  const CameraDecomposition d1 = DecomposeCamera(P1);
  s.n_over_d = d1.scale * d1.A.transpose() * s.nu;
  return s;
}

}  // namespace stratview
