#include "stratview/base/text_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace stratview {
namespace {

TEST(ParseDouble, ReadsWholeTokensOnly) {
  EXPECT_EQ(ParseDouble("1.5"), 1.5);
  EXPECT_EQ(ParseDouble("+1.5"), 1.5);
  EXPECT_EQ(ParseDouble("-2e-3"), -2e-3);
  EXPECT_EQ(ParseDouble("7"), 7.0);
  EXPECT_TRUE(std::isinf(*ParseDouble("inf")));
  EXPECT_TRUE(std::isnan(*ParseDouble("nan")));
  for (const std::string bad : {"", "+", "-", "1.5x", " 1", "1 ", "+-1", "++1", "--2", "0x1p3"})
    EXPECT_FALSE(ParseDouble(bad).has_value()) << "'" << bad << "'";
  // Too large: none, or ±∞ when asked; too small: the nearest double.
  EXPECT_FALSE(ParseDouble("1e999").has_value());
  EXPECT_EQ(ParseDouble("1e999", true), std::numeric_limits<double>::infinity());
  EXPECT_EQ(ParseDouble("-1e999", true), -std::numeric_limits<double>::infinity());
  const std::optional<double> tiny = ParseDouble("1e-999");
  ASSERT_TRUE(tiny.has_value());
  EXPECT_EQ(*tiny, 0.0);
}

TEST(ParseUnsigned, ReadsDigitsUpToTheLimit) {
  EXPECT_EQ(ParseUnsigned("0"), 0u);
  EXPECT_EQ(ParseUnsigned("4294967295", 4294967295ull), 4294967295ull);
  EXPECT_FALSE(ParseUnsigned("4294967296", 4294967295ull).has_value());
  EXPECT_FALSE(ParseUnsigned("99999999999999999999999").has_value());  // beyond 64 bits
  for (const std::string bad : {"", "-1", "+1", "1.0", "12a", " 3"})
    EXPECT_FALSE(ParseUnsigned(bad).has_value()) << "'" << bad << "'";
}

}  // namespace
}  // namespace stratview
