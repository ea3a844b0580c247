// Internal (not installed): the numbers of the text files stratview reads (the VGG sets, COLMAP's
// .txt models): a token is a number as a whole or not at all — locale-independent
// (std::from_chars), no exceptions; the caller names the file and line in its error.
#pragma once

#include <charconv>
#include <cstdlib>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>

namespace stratview {

// A decimal floating-point token, with an optional leading '+' (as strtod takes it); none if it
// is malformed. A magnitude too large for a double is none, or ±∞ with overflow_to_infinity; one
// too small is its nearest double (0 or subnormal).
inline std::optional<double> ParseDouble(std::string_view s, bool overflow_to_infinity = false) {
  if (s.size() > 1 && s[0] == '+' && s[1] != '-' && s[1] != '+') s.remove_prefix(1);
  const char* last = s.data() + s.size();
  double v = 0.0;
  const std::from_chars_result r = std::from_chars(s.data(), last, v);
  if (r.ptr != last || s.empty()) return std::nullopt;
  if (r.ec == std::errc()) return v;
  if (r.ec != std::errc::result_out_of_range) return std::nullopt;
  // Out of range: strtod tells overflow (±HUGE_VAL) from underflow on the same, well-formed token.
  const double w = std::strtod(std::string(s).c_str(), nullptr);
  if (std::abs(w) < 1.0) return w;
  if (!overflow_to_infinity) return std::nullopt;
  return s[0] == '-' ? -std::numeric_limits<double>::infinity()
                     : std::numeric_limits<double>::infinity();
}

// A decimal unsigned integer token (digits only) no larger than `max`; none otherwise.
inline std::optional<unsigned long long> ParseUnsigned(
    std::string_view s, unsigned long long max = std::numeric_limits<unsigned long long>::max()) {
  const char* last = s.data() + s.size();
  unsigned long long v = 0;
  const std::from_chars_result r = std::from_chars(s.data(), last, v);
  if (s.empty() || r.ptr != last || r.ec != std::errc() || v > max) return std::nullopt;
  return v;
}

}  // namespace stratview
