#include "stratview/projective/two_view.h"

#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <cmath>

#include "stratview/base/check.h"
#include "stratview/base/decompositions.h"
#include "stratview/base/homogeneous.h"
#include "stratview/camera/camera.h"

namespace stratview {

void CheckFundamental(const Eigen::Matrix3d& F, double rank_tol) {
  CheckFinite(F, "F");
  CheckPositive(rank_tol, "rank_tol");
  STRATVIEW_CHECK(F.norm() > 0.0, "F is the zero matrix");
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Equilibrate(F).m);
  const Eigen::VectorXd s = svd.singularValues() / svd.singularValues()(0);
  STRATVIEW_CHECK(s(2) <= rank_tol,
                  "F has rank 3 (σ3/σ1 = " << s(2)
                                           << "); a fundamental matrix has rank 2 — call "
                                              "EnforceRank2 first if F was estimated");
  STRATVIEW_CHECK(s(1) > kFundamentalRankOneTolerance,
                  "F has rank 1 (σ2/σ1 = " << s(1) << "); a fundamental matrix has rank 2");
}

Eigen::Matrix3d EnforceRank2(const Eigen::Matrix3d& F) {
  CheckFinite(F, "F");
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(F, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Vector3d s = svd.singularValues();
  STRATVIEW_CHECK(s(0) > 0.0 && s(1) > kFundamentalRankOneTolerance * s(0),
                  "F has rank < 2; it cannot be made a fundamental matrix");
  s(2) = 0.0;
  return svd.matrixU() * s.asDiagonal() * svd.matrixV().transpose();
}

namespace {

// Bilinear (determinant) form of F (seed 001 §4.2): F(j, i) = (−1)^{i+j} det[P1 without row i;
// P2 without row j]. Needs no inverse, so it stays accurate for ill-conditioned cameras (e.g.
// projective frames in pixel units), and F(P1 H, P2 H) = det(H) F(P1, P2).
Eigen::Matrix3d FundamentalDeterminantForm(const Matrix3x4d& P1, const Matrix3x4d& P2) {
  Eigen::Matrix3d F;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      Eigen::Matrix4d M;
      int r = 0;
      for (int k = 0; k < 3; ++k)
        if (k != i) M.row(r++) = P1.row(k);
      for (int k = 0; k < 3; ++k)
        if (k != j) M.row(r++) = P2.row(k);
      F(j, i) = ((i + j) % 2 ? -1.0 : 1.0) * M.determinant();
    }
  }
  return F;
}

}  // namespace

Eigen::Vector3d SecondEpipole(const Matrix3x4d& P1, const Matrix3x4d& P2) {
  CheckFiniteCamera(P1, "P1");
  CheckCameraMatrix(P2, "P2");
  // C1 = [−P1⁻¹p1; 1] (eq. 4) from the SVD kernel of P̃1, which stays accurate when P1 is
  // ill-conditioned; e2 = P̃2 C1 = p2 − P2 P1⁻¹ p1 (eq. 12).
  const Eigen::Vector4d n = CameraKernel(P1);
  const Eigen::Vector4d C1 = n / n(3);
  const Eigen::Vector3d e2 = P2 * C1;
  // Compare with the size of the terms that cancelled.
  const double ref = (P2.cwiseAbs() * C1.cwiseAbs()).norm();
  STRATVIEW_CHECK(e2.norm() > 1e-10 * ref,
                  "coincident camera centres: the epipole is undefined (‖e2‖/scale = "
                      << e2.norm() / ref << ")");
  return e2;
}

Eigen::Matrix3d FundamentalFromProjections(const Matrix3x4d& P1, const Matrix3x4d& P2) {
  CheckCameraMatrix(P1, "P1");
  CheckCameraMatrix(P2, "P2");
  const Eigen::Vector4d C1 = CameraKernel(P1), C2 = CameraKernel(P2);  // unit centres
  // Sine of the angle between the unit centres, computed stably as ‖C1 − (C1·C2) C2‖.
  STRATVIEW_CHECK((C1 - C1.dot(C2) * C2).norm() > 1e-10,
                  "coincident camera centres: the fundamental matrix vanishes");
  const Eigen::Matrix3d Fd = FundamentalDeterminantForm(P1, P2);
  if (IsFiniteCameraUnchecked(P1)) {
    // eq. (13)'s scale: for P̃1 = [I | 0] H with H = [P1 p1; 0ᵀ 1], det H = det P1 and
    // F_det([I | 0], [H∞ | e2]) = −[e2]ₓ H∞, so F = −F_det / det P1 (checked against eq. 13 in
    // FundamentalFromProjections.KeepsTheScaleOfEquationThirteen).
    return -Fd / P1.leftCols<3>().determinant();
  }
  return Fd;
}

EpipolePair Epipoles(const Eigen::Matrix3d& F, double rank_tol) {
  CheckFundamental(F, rank_tol);
  // Kernels of the equilibrated B = D2 F D1 map back by D1 (F e1 = 0 ⇔ B D1⁻¹ e1 = 0) and D2.
  const Equilibrated b = Equilibrate(F);
  EpipolePair e;
  e.e1 = CanonicalSign((b.col_scale.asDiagonal() * NullVector(b.m)).normalized());
  e.e2 = CanonicalSign((b.row_scale.asDiagonal() * NullVector(b.m.transpose())).normalized());
  return e;
}

Eigen::Matrix3d EpipolarProjection(const Eigen::Matrix3d& F) {
  const Eigen::Vector3d e2 = Epipoles(F).e2;  // unit norm
  return -Skew(e2) * F;                       // eq. (11) with ‖e2‖ = 1
}

Eigen::Matrix3d EpipolarProjectionFromProjections(const Matrix3x4d& P1, const Matrix3x4d& P2) {
  const Eigen::Vector3d e2 = SecondEpipole(P1, P2);
  const Eigen::Matrix3d H = P2.leftCols<3>() * P1.leftCols<3>().inverse();
  const Eigen::Matrix3d Sx = Skew(e2);
  return -Sx * Sx * H / e2.squaredNorm();  // eq. (16); eq. (14) misses the minus sign
}

Eigen::Matrix3d SwappedEpipolarProjection(const Eigen::Matrix3d& F) {
  const EpipolePair e = Epipoles(F);
  const Eigen::Matrix3d S = -Skew(e.e2) * F;
  return Skew(e.e1) * S.transpose() * Skew(e.e2);
}

Eigen::Matrix3d DualFundamental(const Eigen::Matrix3d& F) {
  const EpipolePair e = Epipoles(F);
  return Skew(e.e2) * F * Skew(e.e1);  // eq. (26)
}

CanonicalProjectivePair CanonicalProjective(const Matrix3x4d& P1, const Matrix3x4d& P2) {
  const Eigen::Vector3d e2 = SecondEpipole(P1, P2);  // checks P1 finite, P2 rank 3
  CanonicalProjectivePair c;
  c.e_N = e2 / e2.norm();
  const Eigen::Matrix3d H = P2.leftCols<3>() * P1.leftCols<3>().inverse();
  const Eigen::Matrix3d Nx = Skew(c.e_N);
  c.S = -Nx * Nx * H;
  c.first.setZero();
  c.first.leftCols<3>().setIdentity();
  c.second.leftCols<3>() = c.S;
  c.second.col(3) = c.e_N;
  c.T = CanonicalFrame(P1, P2, c.e_N);
  return c;
}

Eigen::Matrix4d CanonicalFrame(const Matrix3x4d& P1, const Matrix3x4d& P2,
                               const Eigen::Vector3d& e_N) {
  Eigen::Matrix4d T;
  T.topRows<3>() = P1;
  T.block<1, 3>(3, 0) = (P2.leftCols<3>().transpose() * e_N).transpose();  // L_Nᵀ
  T(3, 3) = P2.col(3).dot(e_N);                                            // ν_N
  return T;
}

FundamentalFactorization FactorizeFundamental(const Eigen::Matrix3d& F, double alpha) {
  CheckFundamental(F);
  STRATVIEW_CHECK(std::isfinite(alpha) && alpha != 0.0, "alpha must be finite and non-zero");
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(F, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d& U = svd.matrixU();
  const Eigen::Matrix3d& V = svd.matrixV();
  const Eigen::Vector3d s = svd.singularValues();
  Eigen::Matrix3d E, Z;
  E << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  Z << 0, 1, 0, -1, 0, 0, 0, 0, 0;
  FundamentalFactorization out;
  out.M = U * E * Eigen::Vector3d(s(0), s(1), alpha).asDiagonal() * V.transpose();
  out.t = Unskew(U * Z * U.transpose());
  return out;
}

CameraPair CamerasFromFundamental(const Eigen::Matrix3d& F, const Eigen::Vector3d& a,
                                  double lambda) {
  CheckFinite(a, "a");
  STRATVIEW_CHECK(std::isfinite(lambda) && lambda != 0.0, "lambda must be finite and non-zero");
  const FundamentalFactorization f = FactorizeFundamental(F, 1.0);
  CameraPair pair;
  pair.P1.setZero();
  pair.P1.leftCols<3>().setIdentity();
  pair.P2.leftCols<3>() = f.M + f.t * a.transpose();
  pair.P2.col(3) = lambda * f.t;
  return pair;
}

PairTransform TransformBetweenCameraPairs(const Matrix3x4d& P1, const Matrix3x4d& P2,
                                          const Matrix3x4d& Q1, const Matrix3x4d& Q2) {
  CheckCameraMatrix(P1, "P1");
  CheckCameraMatrix(P2, "P2");
  CheckCameraMatrix(Q1, "Q1");
  CheckCameraMatrix(Q2, "Q2");
  const Matrix3x4d p1 = P1 / P1.norm(), p2 = P2 / P2.norm();
  const Matrix3x4d q1 = Q1 / Q1.norm(), q2 = Q2 / Q2.norm();
  // Unknowns x = [vec(G′); μ] with μ q1 = p1 G′ and q2 = p2 G′ (G′ = μ G).
  Eigen::Matrix<double, 24, 17> A = Eigen::Matrix<double, 24, 17>::Zero();
  Eigen::Matrix<double, 24, 1> b = Eigen::Matrix<double, 24, 1>::Zero();
  for (int j = 0; j < 4; ++j) {
    A.block<3, 4>(3 * j, 4 * j) = p1;
    A.block<3, 1>(3 * j, 16) = -q1.col(j);
    A.block<3, 4>(12 + 3 * j, 4 * j) = p2;
    b.segment<3>(12 + 3 * j) = q2.col(j);
  }
  const Eigen::Matrix<double, 17, 1> x = A.colPivHouseholderQr().solve(b);
  PairTransform out;
  for (int j = 0; j < 4; ++j) out.G.col(j) = x.segment<4>(4 * j);
  out.residual = (A * x - b).norm() / b.norm();
  return out;
}

}  // namespace stratview
