#include "stratview/camera/camera.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <cmath>
#include <sstream>

#include "stratview/base/check.h"
#include "stratview/base/decompositions.h"
#include "stratview/base/homogeneous.h"

namespace stratview {

namespace {

// Why P̃ is not finite-valued of rank 3; empty if it is.
std::string CameraMatrixDefect(const Matrix3x4d& P, const char* name) {
  std::ostringstream why;
  if (!P.allFinite()) {
    why << name << " contains NaN or Inf";
  } else if (!(P.norm() > 0.0)) {
    why << name << " is the zero matrix";
  } else {
    const Eigen::JacobiSVD<Matrix3x4d> svd(EquilibrateFixed<3, 4>(P).m);
    const Eigen::Vector3d s = svd.singularValues();
    const double c = s(0) > 0.0 ? s(2) / s(0) : 0.0;
    if (!(c > 1e-12))
      why << name << " has rank < 3 (σ3/σ1 = " << c << " after equilibration): not a camera matrix";
  }
  return why.str();
}

}  // namespace

void CheckCameraMatrix(const Matrix3x4d& P, const char* name) {
  const std::string defect = CameraMatrixDefect(P, name);
  STRATVIEW_CHECK(defect.empty(), defect);
}

std::string FiniteCameraDefect(const Matrix3x4d& P, const char* name) {
  std::string defect = CameraMatrixDefect(P, name);
  if (defect.empty() && !IsFiniteCameraUnchecked(P, kFiniteCameraTolerance))
    defect = std::string(name) +
             " has its optical centre at infinity (det P ≈ 0); a finite camera is needed here";
  return defect;
}

Eigen::Matrix3d LeftBlock(const Matrix3x4d& P) { return P.leftCols<3>(); }
Eigen::Vector3d LastColumn(const Matrix3x4d& P) { return P.col(3); }

Eigen::Vector4d CameraKernel(const Matrix3x4d& P) {
  Eigen::Matrix4d a = Eigen::Matrix4d::Zero();
  a.topRows<3>() = P;
  const Eigen::JacobiSVD<Eigen::Matrix4d> svd(a, Eigen::ComputeFullV);
  Eigen::Vector4d c = svd.matrixV().col(3);
  Eigen::Index i = 0;
  c.cwiseAbs().maxCoeff(&i);
  return c(i) < 0.0 ? Eigen::Vector4d(-c) : c;
}

Eigen::Vector4d OpticalCenterHomogeneous(const Matrix3x4d& P) {
  CheckCameraMatrix(P);
  Eigen::Vector4d c = CameraKernel(P);
  if (c(3) < 0.0) c = -c;
  return c;
}

bool IsFiniteCameraUnchecked(const Matrix3x4d& P, double tol) {
  // Scale-free: equilibrate rows (image coordinates) and the columns of the whole camera (space
  // coordinates) before comparing |det P| with ‖P‖³.
  const Eigen::Matrix3d M = EquilibrateFixed<3, 4>(P).m.leftCols<3>();
  const double n = M.norm();
  if (n == 0.0) return false;
  return std::abs(M.determinant()) / (n * n * n) > tol;
}

bool IsFiniteCamera(const Matrix3x4d& P, double tol) {
  CheckCameraMatrix(P);
  return IsFiniteCameraUnchecked(P, tol);
}

void CheckFiniteCamera(const Matrix3x4d& P, const char* name) {
  const std::string defect = FiniteCameraDefect(P, name);
  STRATVIEW_CHECK(defect.empty(), defect);
}

Eigen::Vector4d OpticalCenter(const Matrix3x4d& P) {
  CheckFiniteCamera(P);
  Eigen::Vector4d c;
  c.head<3>() = -P.leftCols<3>().partialPivLu().solve(P.col(3));
  c(3) = 1.0;
  return c;
}

CameraDecomposition DecomposeCamera(const Matrix3x4d& P) {
  CheckFiniteCamera(P);
  const Eigen::Matrix3d M = P.leftCols<3>();
  // RQ via QR of the flipped transpose: with J the reversal permutation, M̃ = Mᵀ J = Q̃ R̃ gives
  // M = (J R̃ᵀ J)(J Q̃ᵀ), an upper-triangular times an orthogonal matrix.
  Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
  J(0, 2) = J(1, 1) = J(2, 0) = 1.0;
  Eigen::HouseholderQR<Eigen::Matrix3d> qr(M.transpose() * J);
  const Eigen::Matrix3d Rt = qr.matrixQR().triangularView<Eigen::Upper>();
  const Eigen::Matrix3d Qt = qr.householderQ();
  Eigen::Matrix3d U = J * Rt.transpose() * J;
  Eigen::Matrix3d Q = J * Qt.transpose();
  // Positive diagonal of U.
  for (int i = 0; i < 3; ++i) {
    if (U(i, i) < 0.0) {
      U.col(i) *= -1.0;
      Q.row(i) *= -1.0;
    }
  }
  double lambda = U(2, 2);
  if (Q.determinant() < 0.0) {  // M = (−U)(−Q): keep U's diagonal positive, move the sign to λ
    Q = -Q;
    lambda = -lambda;
  }
  CameraDecomposition d;
  d.A = U / U(2, 2);
  d.A(1, 0) = d.A(2, 0) = d.A(2, 1) = 0.0;
  d.A(2, 2) = 1.0;
  d.R = Q;
  d.scale = lambda;
  d.T = d.A.triangularView<Eigen::Upper>().solve(P.col(3)) / lambda;
  d.center = -d.R.transpose() * d.T;
  return d;
}

Matrix3x4d ComposeCamera(const Eigen::Matrix3d& A, const Eigen::Matrix3d& R,
                         const Eigen::Vector3d& T, double scale) {
  CheckFinite(A, "A");
  CheckFinite(R, "R");
  CheckFinite(T, "T");
  STRATVIEW_CHECK(std::isfinite(scale) && scale != 0.0, "scale must be finite and non-zero");
  Matrix3x4d P;
  P.leftCols<3>() = A * R;
  P.col(3) = A * T;
  return scale * P;
}

namespace {
void CheckIntrinsics(const Eigen::Matrix3d& A) {
  CheckFinite(A, "A");
  const double n = A.norm();
  STRATVIEW_CHECK(n > 0.0, "A is the zero matrix");  // NOLINT
  STRATVIEW_CHECK(std::abs(A(1, 0)) + std::abs(A(2, 0)) + std::abs(A(2, 1)) <= 1e-12 * n,
                  "A must be upper triangular");
  STRATVIEW_CHECK(A(0, 0) > 0.0 && A(1, 1) > 0.0 && A(2, 2) > 0.0,
                  "A must have a positive diagonal");
}
}  // namespace

Eigen::Matrix3d KruppaFromIntrinsics(const Eigen::Matrix3d& A) {
  CheckIntrinsics(A);
  return A * A.transpose();
}

std::optional<Eigen::Matrix3d> TryIntrinsicsFromKruppa(const Eigen::Matrix3d& K, std::string* why) {
  std::ostringstream reason;
  auto fail = [&]() -> std::optional<Eigen::Matrix3d> {
    if (why) *why = reason.str();
    return std::nullopt;
  };
  if (!K.allFinite()) return reason << "K contains NaN or Inf", fail();
  const double n = K.norm();
  if (!(n > 0.0)) return reason << "K is the zero matrix", fail();
  if (!((K - K.transpose()).norm() <= 1e-8 * n)) return reason << "K is not symmetric", fail();
  const Eigen::Matrix3d Ks = 0.5 * (K + K.transpose()) / n;
  // K = A Aᵀ with A upper triangular ⇔ J K J = (J A J)(J A J)ᵀ with J A J lower triangular.
  Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
  J(0, 2) = J(1, 1) = J(2, 0) = 1.0;
  const Eigen::Matrix3d Kf = J * Ks * J;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(Kf);
  if (!(eig.eigenvalues().minCoeff() > 1e-14 * eig.eigenvalues().cwiseAbs().maxCoeff()))
    return reason << "K is not positive definite (eigenvalues " << eig.eigenvalues().transpose()
                  << " after normalisation)",
           fail();
  Eigen::LLT<Eigen::Matrix3d> llt(Kf);
  if (llt.info() != Eigen::Success) return reason << "K is not positive definite", fail();
  const Eigen::Matrix3d L = llt.matrixL();
  Eigen::Matrix3d A = J * L * J;
  A /= A(2, 2);
  A(1, 0) = A(2, 0) = A(2, 1) = 0.0;
  return A;
}

Eigen::Matrix3d IntrinsicsFromKruppa(const Eigen::Matrix3d& K) {
  std::string why;
  const std::optional<Eigen::Matrix3d> A = TryIntrinsicsFromKruppa(K, &why);
  STRATVIEW_CHECK(A.has_value(), why);
  return *A;
}

Eigen::Matrix3d ImageOfAbsoluteConic(const Eigen::Matrix3d& A) {
  CheckIntrinsics(A);
  const Eigen::Matrix3d Ainv = A.inverse();
  return Ainv.transpose() * Ainv;
}

void CameraClassOptions::Check() const {
  CheckPositive(finite_tol, "finite_tol");
  CheckPositive(skew_tol, "skew_tol");
  CheckPositive(aspect_tol, "aspect_tol");
  CheckPositive(calibrated_tol, "calibrated_tol");
}

CameraClass ClassifyCamera(const Matrix3x4d& P, const CameraClassOptions& options) {
  options.Check();
  CheckCameraMatrix(P);
  if (!IsFiniteCamera(P, options.finite_tol)) return CameraClass::kGeneralProjective;
  const CameraDecomposition d = DecomposeCamera(P);
  const Eigen::Matrix3d& A = d.A;
  if ((A - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <= options.calibrated_tol)
    return CameraClass::kCalibrated;
  if (std::abs(A(0, 1)) > options.skew_tol * A(0, 0)) return CameraClass::kFinite;
  if (std::abs(A(0, 0) - A(1, 1)) > options.aspect_tol * A(0, 0)) return CameraClass::kZeroSkew;
  return CameraClass::kPinhole;
}

std::string CameraClassName(CameraClass c) {
  switch (c) {
    case CameraClass::kGeneralProjective:
      return "general_projective";
    case CameraClass::kFinite:
      return "finite";
    case CameraClass::kZeroSkew:
      return "zero_skew";
    case CameraClass::kPinhole:
      return "pinhole";
    case CameraClass::kCalibrated:
      return "calibrated";
  }
  return "unknown";
}

}  // namespace stratview
