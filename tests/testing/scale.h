// Test sizes: the sanitizer build (-O0, ASan/UBSan) checks memory safety, not statistics, so the
// seeded property loops that take minutes there run fewer trials / starts. The Release build
// always runs the full counts.
#pragma once

#include <algorithm>

namespace stratview::testing {

#ifdef STRATVIEW_SANITIZER_BUILD
inline constexpr bool kSanitizerBuild = true;
#else
inline constexpr bool kSanitizerBuild = false;
#endif

// n in Release; about n/8 (at least `floor`) under the sanitizers.
inline int Trials(int n, int floor = 2) { return kSanitizerBuild ? std::max(floor, n / 8) : n; }

}  // namespace stratview::testing
