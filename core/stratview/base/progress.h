// Progress reporting for long runs: a callback the caller may set on an options struct (empty:
// silent). `stage` names the step ("projective", "self-calibration", …), `done` of `total` units
// of it have finished (views registered of views, for the projective stage; total 0 when the
// step has no count). Called on the caller's thread; it must not throw.
#pragma once

#include <functional>
#include <string>

namespace stratview {

using ProgressCallback = std::function<void(const std::string& stage, int done, int total)>;

inline void ReportProgress(const ProgressCallback& cb, const std::string& stage, int done,
                           int total) {
  if (cb) cb(stage, done, total);
}

}  // namespace stratview
