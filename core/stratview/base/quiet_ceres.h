// Scoped silencing of glog WARNINGs and ERRORs (Ceres reports recoverable Levenberg–Marquardt
// linear-solver failures through glog — in gauge-deficient problems they are expected and
// harmless — and a solve that stops because a residual cannot be evaluated, e.g. a metric
// hypothesis that puts a point on a camera's principal plane, as an ERROR: every caller checks
// the solve's result and reports such a failure itself). FATAL stays. The level is restored on
// scope exit, exceptions included.
#pragma once

#include <glog/logging.h>

namespace stratview {

class ScopedQuietCeresLog {
 public:
  ScopedQuietCeresLog() : saved_(FLAGS_minloglevel) { FLAGS_minloglevel = 3; }
  ~ScopedQuietCeresLog() { FLAGS_minloglevel = saved_; }
  ScopedQuietCeresLog(const ScopedQuietCeresLog&) = delete;
  ScopedQuietCeresLog& operator=(const ScopedQuietCeresLog&) = delete;

 private:
  int saved_;
};

}  // namespace stratview
