// Input validation. Bad input throws std::invalid_argument with a message that names the
// argument and the problem (pybind11 turns it into ValueError). Never abort, never a silent NaN.
#pragma once

#include <Eigen/Core>
#include <sstream>
#include <stdexcept>
#include <string>

namespace stratview {

[[noreturn]] inline void ThrowInvalid(const std::string& message) {
  throw std::invalid_argument(message);
}

#define STRATVIEW_CHECK(condition, message)                     \
  do {                                                          \
    if (!(condition)) {                                         \
      std::ostringstream stratview_check_stream_;               \
      stratview_check_stream_ << message;                       \
      ::stratview::ThrowInvalid(stratview_check_stream_.str()); \
    }                                                           \
  } while (false)

// Throws if any entry of `m` is NaN or ±Inf.
template <typename Derived>
void CheckFinite(const Eigen::MatrixBase<Derived>& m, const char* name) {
  STRATVIEW_CHECK(m.allFinite(), name << " contains NaN or Inf");
}

// Throws if `value` is not a finite positive number.
inline void CheckPositive(double value, const char* name) {
  STRATVIEW_CHECK(std::isfinite(value) && value > 0.0,
                  name << " must be a finite positive number, got " << value);
}

}  // namespace stratview
