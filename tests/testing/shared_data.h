// Access to ../shared/data (real VGG sets, photos) from C++ tests: STRATVIEW_SHARED_DATA, or
// <source>/../shared/data. Skips with a message when absent; fails when absent under CI=true.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace stratview::testing {

inline std::string SharedDataDir() {
  if (const char* env = std::getenv("STRATVIEW_SHARED_DATA")) return env;
  return std::string(STRATVIEW_SOURCE_DIR) + "/../shared/data";
}

inline bool UnderCi() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::string(ci) == "true";
}

}  // namespace stratview::testing

// Use at the top of a test body: skips (or fails under CI=true) when `sub` is missing.
#define STRATVIEW_REQUIRE_SHARED_DATA(sub)                                                        \
  const std::string shared_path = ::stratview::testing::SharedDataDir() + "/" + (sub);            \
  if (!std::filesystem::exists(shared_path)) {                                                    \
    if (::stratview::testing::UnderCi())                                                          \
      FAIL() << "shared data missing under CI: " << shared_path;                                  \
    GTEST_SKIP() << "shared data not found at " << shared_path << " (set STRATVIEW_SHARED_DATA)"; \
  }
