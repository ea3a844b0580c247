#include "stratview/affine/infinity_homography.h"

#include <Eigen/LU>
#include <cmath>

#include "stratview/base/check.h"
#include "stratview/base/homogeneous.h"
#include "stratview/camera/camera.h"

namespace stratview {

Eigen::Matrix3d InfinityHomography(const Matrix3x4d& P1, const Matrix3x4d& P2) {
  CheckFiniteCamera(P1, "P1");
  CheckFiniteCamera(P2, "P2");
  return P2.leftCols<3>() * P1.leftCols<3>().inverse();
}

Eigen::Vector3d FirstEpipole(const Matrix3x4d& P1, const Matrix3x4d& P2) {
  CheckFiniteCamera(P1, "P1");
  return SecondEpipole(P2, P1);
}

Eigen::Vector3d PlaneAtInfinityVector(const Matrix3x4d& P1, const Matrix3x4d& P2) {
  const Eigen::Matrix3d H = InfinityHomography(P1, P2);
  const Eigen::Vector3d e2 = SecondEpipole(P1, P2);
  return H.transpose() * e2 / e2.squaredNorm();
}

Eigen::Matrix3d InfinityHomographyFromPlaneVector(const Eigen::Matrix3d& F,
                                                  const Eigen::Vector3d& r_inf) {
  CheckFinite(r_inf, "r_inf");
  const Eigen::Vector3d e2 = Epipoles(F).e2;
  return EpipolarProjection(F) + e2 * r_inf.transpose();
}

NormalizedAffineQuantities NormalizedAffine(const Matrix3x4d& P1, const Matrix3x4d& P2) {
  const Eigen::Matrix3d H = InfinityHomography(P1, P2);
  const Eigen::Vector3d e2 = SecondEpipole(P1, P2);
  NormalizedAffineQuantities q;
  q.e_norm = e2.norm();
  q.e_N = e2 / q.e_norm;
  q.r_inf_N = H.transpose() * q.e_N;
  q.L_N = P2.leftCols<3>().transpose() * q.e_N;
  q.nu_N = P2.col(3).dot(q.e_N);
  return q;
}

Eigen::Matrix3d SwappedFundamental(const Matrix3x4d& P1, const Matrix3x4d& P2) {
  const Eigen::Matrix3d H = InfinityHomography(P1, P2);
  return Skew(FirstEpipole(P1, P2)) * H.inverse();
}

CanonicalAffinePair CanonicalAffine(const Matrix3x4d& P1, const Matrix3x4d& P2) {
  CanonicalAffinePair c;
  c.H_inf = InfinityHomography(P1, P2);
  const Eigen::Vector3d e2 = SecondEpipole(P1, P2);
  c.e_N = e2 / e2.norm();
  c.first.setZero();
  c.first.leftCols<3>().setIdentity();
  c.second.leftCols<3>() = c.H_inf;
  c.second.col(3) = c.e_N;
  c.T.setZero();
  c.T.topRows<3>() = P1;
  c.T(3, 3) = e2.norm();
  return c;
}

UnimodularPair Unimodular(const Matrix3x4d& P1, const Matrix3x4d& P2,
                          UnimodularNormalization normalization) {
  const Eigen::Matrix3d H = InfinityHomography(P1, P2);
  const Eigen::Vector3d e2 = SecondEpipole(P1, P2);
  UnimodularPair u;
  u.kappa1 = std::cbrt(P1.leftCols<3>().determinant());
  u.kappa2 = normalization == UnimodularNormalization::kUnitDeterminant
                 ? std::cbrt(P2.leftCols<3>().determinant())
                 : e2.norm();
  u.Q = (u.kappa1 / u.kappa2) * H;
  u.s = e2 / u.kappa2;
  u.U.setZero();
  u.U.topRows<3>() = P1 / u.kappa1;
  u.U(3, 3) = 1.0;
  return u;
}

Eigen::Vector3d AffinePlaneVector(const Matrix3x4d& P1, const Matrix3x4d& P2,
                                  const Eigen::Vector4d& plane) {
  CheckFiniteCamera(P1, "P1");
  CheckFiniteCamera(P2, "P2");
  CheckFinite(plane, "plane");
  const Eigen::Vector3d n = plane.head<3>();
  STRATVIEW_CHECK(n.norm() > 0.0, "the plane at infinity has no finite homography vector here");
  const Eigen::Matrix3d Pinv = P1.leftCols<3>().inverse();
  const double denom = n.dot(Pinv * P1.col(3)) - plane(3);
  STRATVIEW_CHECK(std::abs(denom) > 1e-12 * plane.norm() * (1.0 + (Pinv * P1.col(3)).norm()),
                  "the plane passes through the first optical centre: H_Π is undefined");
  return Pinv.transpose() * n / denom;
}

Eigen::Matrix3d PlaneHomographyFromProjections(const Matrix3x4d& P1, const Matrix3x4d& P2,
                                               const Eigen::Vector4d& plane) {
  const Eigen::Vector3d nu = AffinePlaneVector(P1, P2, plane);
  return InfinityHomography(P1, P2) + SecondEpipole(P1, P2) * nu.transpose();
}

}  // namespace stratview
