#include "stratview/affine/propagation.h"

#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <cmath>

#include "stratview/affine/infinity_homography.h"
#include "stratview/base/check.h"
#include "stratview/base/decompositions.h"
#include "stratview/base/homogeneous.h"
#include "stratview/camera/camera.h"

namespace stratview {

AffineComposition ComposeAffine(const Eigen::Matrix3d& H12, const Eigen::Vector3d& e21,
                                const Eigen::Matrix3d& H23, const Eigen::Vector3d& e32) {
  CheckFinite(H12, "H12");
  CheckFinite(H23, "H23");
  CheckFinite(e21, "e21");
  CheckFinite(e32, "e32");
  return {H23 * H12, H23 * e21 + e32};
}

Eigen::Vector2d AffineEpipoleRatios(const Eigen::Matrix3d& H23, const Eigen::Vector3d& e_N21,
                                    const Eigen::Vector3d& e_N31, const Eigen::Vector3d& e_N32) {
  CheckFinite(H23, "H23");
  Eigen::Matrix<double, 3, 2> A;
  A.col(0) = e_N31;
  A.col(1) = -e_N32;
  CheckFinite(A, "epipoles");
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  STRATVIEW_CHECK(svd.singularValues()(1) > 1e-9 * svd.singularValues()(0),
                  "e31 ∥ e32: collinear camera centres, the epipole ratios are not determined");
  return svd.solve(H23 * e_N21);
}

Eigen::Matrix3d Cofactor(const Eigen::Matrix3d& M) {
  CheckFinite(M, "M");
  Eigen::Matrix3d C;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      C(i, j) = M(i1, j1) * M(i2, j2) - M(i1, j2) * M(i2, j1);
    }
  return C;
}

PlaneAtInfinity PlaneAtInfinityFromHomography(const Matrix3x4d& P1, const Matrix3x4d& P2,
                                              const Eigen::Matrix3d& H_inf_12, double tol) {
  CheckFinite(H_inf_12, "H_inf_12");
  CheckPositive(tol, "tol");
  const CanonicalProjectivePair c = CanonicalProjective(P1, P2);  // P1 = [I|0] T, P2 = [M|t] T
  const Eigen::Matrix3d M = c.second.leftCols<3>();
  const Eigen::Vector3d t = c.second.col(3);
  const Eigen::Matrix3d H = H_inf_12 / H_inf_12.norm();
  // Canonical frame, plane (v; 1): H_π = M − t vᵀ. Unknowns (λ, v): λ H + t vᵀ = M.
  Eigen::Matrix<double, 9, 4> A;
  Eigen::Matrix<double, 9, 1> b;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const int r = 3 * i + j;
      A(r, 0) = H(i, j);
      A.block<1, 3>(r, 1).setZero();
      A(r, 1 + j) = t(i);
      b(r) = M(i, j);
    }
  const Eigen::Vector4d y = A.colPivHouseholderQr().solve(b);
  PlaneAtInfinity out;
  out.residual = (A * y - b).norm() / b.norm();
  STRATVIEW_CHECK(out.residual <= tol,
                  "H_inf_12 is not compatible with the pair (relative "
                  "residual "
                      << out.residual << " > " << tol << ")");
  const Eigen::Vector4d pi_canonical(y(1), y(2), y(3), 1.0);
  out.plane = (c.T.transpose() * pi_canonical).normalized();  // πᵀX = π′ᵀ(T X)
  return out;
}

Eigen::Matrix3d HomographyFromPlane(const Matrix3x4d& Pi, const Matrix3x4d& Pj,
                                    const Eigen::Vector4d& plane) {
  CheckCameraMatrix(Pi, "Pi");
  CheckCameraMatrix(Pj, "Pj");
  CheckFinite(plane, "plane");
  STRATVIEW_CHECK(plane.norm() > 0.0, "plane is the zero vector");
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(plane.transpose(), Eigen::ComputeFullV);
  const Eigen::Matrix<double, 4, 3> N = svd.matrixV().rightCols<3>();  // basis of the plane
  const Eigen::Matrix3d B = Pi * N;
  STRATVIEW_CHECK(InverseConditionNumber(B) > 1e-12,
                  "the plane contains the centre of camera i: its homography is undefined");
  return Pj * N * B.inverse();
}

namespace {
Eigen::Matrix3d NormalizeForDisplay(const Eigen::Matrix3d& H) {
  if (std::abs(H(2, 2)) > 1e-12 * H.norm()) return H / H(2, 2);
  return H / H.norm();
}
}  // namespace

PropagatedInfinityHomographies PropagateInfinityHomography(const Eigen::Matrix3d& F12,
                                                           const Eigen::Matrix3d& F23,
                                                           const Eigen::Matrix3d& F13,
                                                           const Eigen::Matrix3d& H_inf_12) {
  PropagatedInfinityHomographies out;
  out.cameras = ThreeViewFromFundamentals(F12, F13, F23);
  const PlaneAtInfinity pi =
      PlaneAtInfinityFromHomography(out.cameras.P1, out.cameras.P2, H_inf_12);
  out.plane_at_infinity = pi.plane;
  out.H23 = NormalizeForDisplay(HomographyFromPlane(out.cameras.P2, out.cameras.P3, pi.plane));
  out.H13 = NormalizeForDisplay(HomographyFromPlane(out.cameras.P1, out.cameras.P3, pi.plane));
  return out;
}

CanonicalAffineNView CanonicalAffineNViewFromProjections(const Matrix34dList& Ps) {
  STRATVIEW_CHECK(Ps.size() >= 2, "at least two cameras are needed, got " << Ps.size());
  CanonicalAffineNView c;
  c.T = CanonicalAffine(Ps[0], Ps[1]).T;
  const Eigen::Matrix4d Tinv = c.T.inverse();
  const double e21 = SecondEpipole(Ps[0], Ps[1]).norm();
  for (size_t i = 0; i < Ps.size(); ++i) {
    CheckFiniteCamera(Ps[i], "camera");
    c.cameras.push_back(Ps[i] * Tinv);
    c.H_inf.push_back(InfinityHomography(Ps[0], Ps[i]));
    if (i == 0) {
      c.e_N.push_back(Eigen::Vector3d::Zero());
      c.beta.push_back(0.0);
    } else {
      const Eigen::Vector3d e = SecondEpipole(Ps[0], Ps[i]);
      c.e_N.push_back(e.normalized());
      c.beta.push_back(e.norm() / e21);
    }
  }
  const int n = static_cast<int>(Ps.size());
  c.parameters = {11 * n - 12, 12};
  return c;
}

CanonicalUnimodularNView CanonicalUnimodularNViewFromProjections(const Matrix34dList& Ps) {
  STRATVIEW_CHECK(Ps.size() >= 2, "at least two cameras are needed, got " << Ps.size());
  CanonicalUnimodularNView c;
  c.T = Unimodular(Ps[0], Ps[1]).U;
  const Eigen::Matrix4d Tinv = c.T.inverse();
  for (size_t i = 0; i < Ps.size(); ++i) {
    CheckFiniteCamera(Ps[i], "camera");
    c.cameras.push_back(Ps[i] * Tinv);
    if (i == 0) {
      c.Q.push_back(Eigen::Matrix3d::Identity());
      c.s.push_back(Eigen::Vector3d::Zero());
      c.kappa.push_back(std::cbrt(Ps[0].leftCols<3>().determinant()));
    } else {
      const UnimodularPair u = Unimodular(Ps[0], Ps[i]);
      c.Q.push_back(u.Q);
      c.s.push_back(u.s);
      c.kappa.push_back(u.kappa2);
    }
  }
  const int n = static_cast<int>(Ps.size());
  c.parameters = {11 * n - 11, 11};
  return c;
}

CanonicalRelativeAffinePair CanonicalRelativeAffine(const Matrix3x4d& P1, const Matrix3x4d& P2,
                                                    const Eigen::Vector4d& plane) {
  const CanonicalAffinePair a = CanonicalAffine(P1, P2);
  const Eigen::Vector3d nu = AffinePlaneVector(P1, P2, plane);
  const double e_norm = SecondEpipole(P1, P2).norm();
  CanonicalRelativeAffinePair c;
  c.e_N = a.e_N;
  c.H_plane = a.H_inf + e_norm * a.e_N * nu.transpose();
  c.first = a.first;
  c.second << c.H_plane, c.e_N;
  c.T_plane = Eigen::Matrix4d::Identity();
  c.T_plane.block<1, 3>(3, 0) = -e_norm * nu.transpose();
  c.T = c.T_plane * a.T;
  return c;
}

}  // namespace stratview
