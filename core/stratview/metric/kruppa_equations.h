// Metric directly from projective: the Kruppa equations (seed 001 §5; seed 000 §7.3). For a pair
// with x2ᵀ F x1 = 0, second epipole e2 (Fᵀ e2 = 0) and constant intrinsics K = A Aᵀ:
//   F K Fᵀ ∼ [e2]ₓ K [e2]ₓᵀ                                              (Kruppa)
// (both sides are the dual conic of the epipolar lines of image 2 tangent to the image of the
// absolute conic). Each F gives two independent equations on the five parameters of K, so ≥ 3
// fundamental matrices in general position determine K. The residual of one F is the
// difference of the two sides, each normalised to unit Frobenius norm; it is minimised by
// Ceres (Levenberg–Marquardt) over A = [f γ u0; 0 a·f v0; 0 0 1] (K positive definite by
// construction), with the focal length initialised by a 1-D search. Needs no projective
// reconstruction, only F's; critical when all F's come from motions about parallel axes.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace stratview {

struct KruppaOptions {
  bool zero_skew = true;
  bool square_pixels = false;
  std::optional<Eigen::Vector2d> principal_point;                     // known → held fixed
  Eigen::Vector2d initial_principal_point = Eigen::Vector2d::Zero();  // used if not known
  double initial_focal = 0.0;  // ≤ 0: 1-D search over f ∈ [0.1, 10]·(|u0| + |v0|)
  int max_iterations = 200;
  void Check() const;
};

struct KruppaResult {
  Eigen::Matrix3d A = Eigen::Matrix3d::Identity();
  double residual = 0.0;  // RMS of the normalised Kruppa residuals
  int iterations = 0;
  std::string status;  // "ok" or why not
};

// Kruppa residual of one F for a given K (the 6 upper-triangle entries of the difference of
// the two normalised sides, signs aligned): zero iff the equation holds.
Eigen::Matrix<double, 6, 1> KruppaResidual(const Eigen::Matrix3d& F, const Eigen::Matrix3d& K);

// Needs ≥ 1 F (≥ 3 for a unique K without constraints). Throws for bad input.
KruppaResult CalibrateKruppa(const std::vector<Eigen::Matrix3d>& F,
                             const KruppaOptions& options = {});

}  // namespace stratview
