// Shared test helpers: exact and up-to-scale (modulo sign) Eigen comparisons as gtest
// predicate-formatters, so failures print both matrices and the relative error.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <sstream>

#include "stratview/base/homogeneous.h"

namespace stratview::testing {

// Relative tolerance of the seed identities (brief: "~1e-9 relative").
inline constexpr double kIdentityTol = 1e-9;

template <typename A, typename B>
::testing::AssertionResult NearUpToScale(const char* ea, const char* eb, const char*, const A& a,
                                         const B& b, double tol) {
  const double err = RelativeErrorUpToScale(Eigen::MatrixXd(a), Eigen::MatrixXd(b));
  if (err <= tol) return ::testing::AssertionSuccess();
  std::ostringstream s;
  s << ea << " ≁ " << eb << " (relative error up to scale " << err << " > " << tol << ")\n"
    << ea << " =\n"
    << a << "\n"
    << eb << " =\n"
    << b;
  return ::testing::AssertionFailure() << s.str();
}

template <typename A, typename B>
::testing::AssertionResult NearExactly(const char* ea, const char* eb, const char*, const A& a,
                                       const B& b, double tol) {
  const double err = RelativeError(Eigen::MatrixXd(a), Eigen::MatrixXd(b));
  if (err <= tol) return ::testing::AssertionSuccess();
  std::ostringstream s;
  s << ea << " ≠ " << eb << " (relative error " << err << " > " << tol << ")\n"
    << ea << " =\n"
    << a << "\n"
    << eb << " =\n"
    << b;
  return ::testing::AssertionFailure() << s.str();
}

}  // namespace stratview::testing

#define EXPECT_UP_TO_SCALE(a, b, tol) \
  EXPECT_PRED_FORMAT3(::stratview::testing::NearUpToScale, a, b, tol)
#define EXPECT_MATRIX_NEAR(a, b, tol) \
  EXPECT_PRED_FORMAT3(::stratview::testing::NearExactly, a, b, tol)
// For quantities that must vanish: ‖x‖ ≤ tol · scale.
#define EXPECT_VANISHES(x, scale, tol) EXPECT_LE(Eigen::MatrixXd(x).norm(), (tol) * (scale))
