// Homogeneous-coordinate helpers.
// Skew(v) is the matrix [v]ₓ with [v]ₓ x = v × x (seed 000, after eq. 10).
// Up-to-scale comparison: RelativeErrorUpToScale(A, B) = min over s of ‖A − sB‖ / ‖A‖, which is
// also invariant to sign, so it implements the seed's "∼".
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <optional>
#include <vector>

#include "stratview/base/types.h"

namespace stratview {

Eigen::Matrix3d Skew(const Eigen::Vector3d& v);

// Inverse of Skew for an (approximately) antisymmetric matrix: the v with [v]ₓ ≈ (M − Mᵀ)/2.
Eigen::Vector3d Unskew(const Eigen::Matrix3d& m);

// Unit vector spanning the (right) null space of m: the right singular vector of the smallest
// singular value. Sign fixed so that its largest-magnitude entry is positive (deterministic).
Eigen::VectorXd NullVector(const Eigen::MatrixXd& m);

// Fixes the sign of v so that its largest-magnitude entry is positive.
Eigen::VectorXd CanonicalSign(const Eigen::VectorXd& v);

// min_s ‖a − s b‖_F / ‖a‖_F (0 when a ∼ b). Both must be non-zero.
double RelativeErrorUpToScale(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);

// ‖a − b‖_F / max(‖a‖_F, ‖b‖_F) (exact comparison, scale kept).
double RelativeError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);

// Ratio of the smallest to the largest singular value (0 for a rank-deficient matrix).
double InverseConditionNumber(const Eigen::MatrixXd& m);

// D_r m D_c with diagonal power-of-two scalings (exact) that equilibrate the row and column
// norms. Rank is unchanged; geometric matrices in pixel units (F, cameras of a projective frame)
// have entries spanning many orders of magnitude, and their rank is judged on this form.
template <int R, int C>
struct EquilibratedFixed {
  Eigen::Matrix<double, R, C> m;
  Eigen::Matrix<double, R, 1> row_scale;  // m = diag(row_scale) · input · diag(col_scale)
  Eigen::Matrix<double, C, 1> col_scale;
};
using Equilibrated = EquilibratedFixed<Eigen::Dynamic, Eigen::Dynamic>;

template <int R, int C>
EquilibratedFixed<R, C> EquilibrateFixed(const Eigen::Matrix<double, R, C>& in) {
  EquilibratedFixed<R, C> e{in, Eigen::Matrix<double, R, 1>::Ones(in.rows()),
                            Eigen::Matrix<double, C, 1>::Ones(in.cols())};
  for (int iter = 0; iter < 8; ++iter) {
    for (Eigen::Index i = 0; i < in.rows(); ++i) {
      const double n = e.m.row(i).norm();
      if (n > 0.0) {
        const double s = std::exp2(-std::round(std::log2(n)));
        e.m.row(i) *= s;
        e.row_scale(i) *= s;
      }
    }
    for (Eigen::Index j = 0; j < in.cols(); ++j) {
      const double n = e.m.col(j).norm();
      if (n > 0.0) {
        const double s = std::exp2(-std::round(std::log2(n)));
        e.m.col(j) *= s;
        e.col_scale(j) *= s;
      }
    }
  }
  return e;
}
Equilibrated Equilibrate(const Eigen::MatrixXd& m);

// InverseConditionNumber of Equilibrate(m).m.
double BalancedInverseConditionNumber(const Eigen::MatrixXd& m);

// x ↦ Hx for a 4×4 space homography acting on points, and P ↦ P H⁻¹ on cameras, so that the
// images P X are unchanged (seed 001 §4.2, "projective transform of a reconstruction").
Matrix3x4d TransformCamera(const Matrix3x4d& P, const Eigen::Matrix4d& H);
Eigen::Vector4d TransformPoint(const Eigen::Vector4d& X, const Eigen::Matrix4d& H);

// Hartley's normalising similarity of image points: centroid to the origin, mean distance √2.
// Throws for a point at (or numerically at, |w| ≤ 1e-12‖x‖) infinity, or if all points coincide.
Eigen::Matrix3d HartleyNormalization(const Vector3dList& x);
// The same for pixel points (x, y) that may be degenerate: none when there are none or all
// coincide.
std::optional<Eigen::Matrix3d> TryHartleyNormalization(const std::vector<Eigen::Vector2d>& x);

// (x, y) → (x, y, 1) and back (throws for a point at infinity).
Eigen::Vector3d Homogenize(const Eigen::Vector2d& x);
Eigen::Vector2d Dehomogenize(const Eigen::Vector3d& x);

}  // namespace stratview
