// One camera (seed 000 §2.2, eq. 2–7; seed 001 §2).
//
// Convention: P̃ = [P | p] (3×3 block P, 4th column p), x ∼ P̃ X. The optical centre C̃ spans the
// kernel of P̃; it is finite iff det P ≠ 0, and then C̃ = [−P⁻¹p; 1] (eq. 4).
// Unique decomposition (eq. 6): P̃ = λ_w A [R_w | T_w] with
//   A = [α_u γ u0; 0 α_v v0; 0 0 1] (positive diagonal), R_w ∈ SO(3), λ_w ≠ 0 (its sign is that of
//   det P, so that R_w is a rotation).
// Kruppa matrix K = A Aᵀ (eq. 7, dual of the image of the absolute conic) and image of the absolute
// conic B = A⁻ᵀ A⁻¹ = K⁻¹. (The OCR'd seed prints B = A⁻¹A⁻ᵀ; that is (AᵀA)⁻¹, which is not the
// inverse of AAᵀ. The form here is the one for which xᵀBx = 0 for x = P d, dᵀd = 0; see tests.)
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

#include "stratview/base/types.h"

namespace stratview {

struct CameraDecomposition {
  Eigen::Matrix3d A;       // intrinsics, upper triangular, positive diagonal, A(2,2) = 1
  Eigen::Matrix3d R;       // R_w, world → camera rotation
  Eigen::Vector3d T;       // T_w, world → camera translation
  double scale = 1.0;      // λ_w, so that P̃ = λ_w A [R_w | T_w] exactly
  Eigen::Vector3d center;  // optical centre in world coordinates, −R_wᵀ T_w = −P⁻¹p
};

// Tolerance below which |det P| / ‖P‖³ counts as zero (centre at infinity).
inline constexpr double kFiniteCameraTolerance = 1e-10;

// Throws unless P̃ is finite-valued and of rank 3.
void CheckCameraMatrix(const Matrix3x4d& P, const char* name = "P");
// Why P̃ is not a finite camera (not finite-valued, zero, rank < 3, centre at infinity — the
// tests of CheckCameraMatrix and CheckFiniteCamera), named `name`; empty if it is one.
std::string FiniteCameraDefect(const Matrix3x4d& P, const char* name = "P");

// The 3×3 block P of P̃ = [P | p].
Eigen::Matrix3d LeftBlock(const Matrix3x4d& P);
// The last column p of P̃ = [P | p].
Eigen::Vector3d LastColumn(const Matrix3x4d& P);

// Unit-norm kernel of P̃ (always defined for rank 3). For a finite camera the sign is chosen so
// that the last coordinate is positive. Use OpticalCenter for the eq. (4) scaling.
Eigen::Vector4d OpticalCenterHomogeneous(const Matrix3x4d& P);

// eq. (4): C̃ = [−P⁻¹p; 1]. Throws if the centre is at infinity.
Eigen::Vector4d OpticalCenter(const Matrix3x4d& P);

// True if det P is not negligible: |det P| / ‖P‖³ > tol, after equilibrating the rows and
// columns of P̃ (so the test does not depend on pixel or world units).
bool IsFiniteCamera(const Matrix3x4d& P, double tol = kFiniteCameraTolerance);
// The same without validating P (for callers that already did).
bool IsFiniteCameraUnchecked(const Matrix3x4d& P, double tol = kFiniteCameraTolerance);
// Unit kernel of P̃ without validation, sign: largest-magnitude entry positive.
Eigen::Vector4d CameraKernel(const Matrix3x4d& P);

// Throws (naming `name`) if P̃ has its centre at infinity.
void CheckFiniteCamera(const Matrix3x4d& P, const char* name = "P");

// eq. (6). Throws for a non-finite matrix, rank < 3, or a centre at infinity.
CameraDecomposition DecomposeCamera(const Matrix3x4d& P);

// Compose λ A [R | T] (inverse of DecomposeCamera).
Matrix3x4d ComposeCamera(const Eigen::Matrix3d& A, const Eigen::Matrix3d& R,
                         const Eigen::Vector3d& T, double scale = 1.0);

// eq. (7): K = A Aᵀ. A must be upper triangular with positive diagonal.
Eigen::Matrix3d KruppaFromIntrinsics(const Eigen::Matrix3d& A);

// Inverse of KruppaFromIntrinsics, for K given up to a positive scale: the unique upper
// triangular A with positive diagonal and A(2,2) = 1 such that K ∼ A Aᵀ. Throws if K is not
// symmetric (relative tolerance 1e-8) or not positive definite (a negative multiple of a positive
// definite K is also rejected: pass −K if your scale is negative).
Eigen::Matrix3d IntrinsicsFromKruppa(const Eigen::Matrix3d& K);
// The same for an estimated K (legal data may not be positive definite): none — and, in `why`
// if given, the reason IntrinsicsFromKruppa throws with — where it would throw.
std::optional<Eigen::Matrix3d> TryIntrinsicsFromKruppa(const Eigen::Matrix3d& K,
                                                       std::string* why = nullptr);

// Image of the absolute conic B = A⁻ᵀA⁻¹ (∼ K⁻¹).
Eigen::Matrix3d ImageOfAbsoluteConic(const Eigen::Matrix3d& A);

// seed 001 §2 hierarchy, most specific class that holds within the tolerances.
enum class CameraClass {
  kGeneralProjective,  // rank 3, centre at infinity allowed
  kFinite,             // finite centre (det P ≠ 0)
  kZeroSkew,           // finite, γ = 0
  kPinhole,            // zero skew and α_u = α_v
  kCalibrated,         // A = I (P̃ ∼ [R | −R c])
};

struct CameraClassOptions {
  double finite_tol = kFiniteCameraTolerance;  // |det P|/‖P‖³
  double skew_tol = 1e-6;                      // |γ| / α_u
  double aspect_tol = 1e-6;                    // |α_u − α_v| / α_u
  double calibrated_tol = 1e-6;                // ‖A − I‖_max
  void Check() const;
};

CameraClass ClassifyCamera(const Matrix3x4d& P, const CameraClassOptions& options = {});
std::string CameraClassName(CameraClass c);

}  // namespace stratview
