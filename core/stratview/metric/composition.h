// Three and N views at the Euclidean level (seed 000 §5.1, §5.4, Tables 3–4; eq. 31–32, 46–47).
//
// Relative motions M_j = R_ij M_i + T_ij between normalised camera frames (euclidean.h).
//   eq. (31): R13 = R23 R12 (the OCR prints "T23 R12").
//   eq. (32): α1 t13 = R23 t12 + α2 t23 with unit t's, α1 = ‖T13‖/‖T12‖, α2 = ‖T23‖/‖T12‖.
//   eq. (47): (α1, α2) from t12, t23, t13 and R23 by least squares (the vector division of §5.4).
#pragma once

#include <Eigen/Core>

#include "stratview/base/types.h"
#include "stratview/projective/multi_view.h"

namespace stratview {

struct EuclideanComposition {
  Eigen::Matrix3d R13;
  Eigen::Vector3d alpha1_t13;  // α1 t13 = R23 t12 + α2 t23
};
EuclideanComposition ComposeEuclidean(const Eigen::Matrix3d& R12, const Eigen::Vector3d& t12,
                                      const Eigen::Matrix3d& R23, const Eigen::Vector3d& t23,
                                      double alpha2);

// (α1, α2) of eq. (47) in least squares. Throws if t13 ∥ t23 (collinear centres).
Eigen::Vector2d TranslationRatios(const Eigen::Matrix3d& R23, const Eigen::Vector3d& t12,
                                  const Eigen::Vector3d& t23, const Eigen::Vector3d& t13);

// Table 4, Euclidean (similarity) level: 𝓘_i = P̃_i 𝒮⁻¹ with 𝒮 the Euclidean 𝒯 of the pair
// (1, 2); 𝓘_i = ρ_i A_i [R_1i | α_i t_1i]. Counts: 11N − 7 + 7.
struct CanonicalEuclideanNView {
  Matrix34dList cameras;
  Eigen::Matrix4d T;
  std::vector<Eigen::Matrix3d> A, R;  // A_i and R_1i
  Vector3dList t;                     // unit t_1i (zero for i = 1)
  std::vector<double> alpha;          // ‖T_1i‖/‖T_12‖
  ParameterCount parameters;
};
CanonicalEuclideanNView CanonicalEuclideanNViewFromProjections(const Matrix34dList& Ps);

// Table 4, displacement level (absolute scale kept): 𝓘_i = P̃_i 𝒟⁻¹ = ρ_i A_i [R_1i | T_1i] with
// 𝒟 = λ_w [R_w T_w; 0ᵀ 1] of the first camera. Counts: 11N − 6 + 6.
struct CanonicalDisplacementNView {
  Matrix34dList cameras;
  Eigen::Matrix4d T;
  std::vector<Eigen::Matrix3d> A, R;
  Vector3dList translation;   // T_1i (zero for i = 1)
  std::vector<double> scale;  // ρ_i = λ_wi / λ_w1
  ParameterCount parameters;
};
CanonicalDisplacementNView CanonicalDisplacementNViewFromProjections(const Matrix34dList& Ps);

}  // namespace stratview
