// Internal (not installed): Ceres solver settings shared by the bundle adjustments — the thread
// count and the Schur linear solver chosen by problem size (dense Schur for small problems, sparse
// Schur with SuiteSparse or Eigen's sparse Cholesky above, iterative Schur with the Schur–Jacobi
// preconditioner when no sparse library is built in).
#pragma once

#include <ceres/ceres.h>

#include <thread>

namespace stratview {

// requested > 0: that many threads; 0 (automatic): one per hardware thread for problems of at
// least kParallelResiduals residual blocks, else one — small problems gain nothing from threads
// (lock contention in the Schur elimination eats it) and stay bit-for-bit reproducible.
constexpr int kParallelResiduals = 50000;
inline int CeresThreads(int requested, int num_residual_blocks) {
  if (requested > 0) return requested;
  if (num_residual_blocks < kParallelResiduals) return 1;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw > 0 ? static_cast<int>(hw) : 1;
}

inline void ChooseSchurSolver(int num_cameras, int dense_max_cameras, ceres::Solver::Options* so) {
  if (num_cameras <= dense_max_cameras) {
    so->linear_solver_type = ceres::DENSE_SCHUR;
  } else if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)) {
    so->linear_solver_type = ceres::SPARSE_SCHUR;
    so->sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  } else if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE)) {
    so->linear_solver_type = ceres::SPARSE_SCHUR;
    so->sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
  } else {
    so->linear_solver_type = ceres::ITERATIVE_SCHUR;
    so->preconditioner_type = ceres::SCHUR_JACOBI;
  }
}

// Solver options for a small dense problem (a pose, a point, a few intrinsics): dense QR, no
// log output, the iteration cap and tolerances given (Ceres' defaults for the gradient's).
inline ceres::Solver::Options SmallDenseOptions(int max_iterations, double function_tolerance,
                                                double parameter_tolerance,
                                                double gradient_tolerance = 1e-10) {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = max_iterations;
  so.function_tolerance = function_tolerance;
  so.parameter_tolerance = parameter_tolerance;
  so.gradient_tolerance = gradient_tolerance;
  so.logging_type = ceres::SILENT;
  return so;
}

}  // namespace stratview
