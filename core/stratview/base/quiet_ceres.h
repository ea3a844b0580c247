// Scoped silencing of glog WARNINGs (Ceres reports recoverable Levenberg–Marquardt linear-solver
// failures through glog; in gauge-deficient problems they are expected and harmless). The level
// is restored on scope exit, exceptions included.
#pragma once

#include <glog/logging.h>

namespace stratview {

class ScopedQuietCeresLog {
 public:
  ScopedQuietCeresLog() : saved_(FLAGS_minloglevel) { FLAGS_minloglevel = 2; }
  ~ScopedQuietCeresLog() { FLAGS_minloglevel = saved_; }
  ScopedQuietCeresLog(const ScopedQuietCeresLog&) = delete;
  ScopedQuietCeresLog& operator=(const ScopedQuietCeresLog&) = delete;

 private:
  int saved_;
};

}  // namespace stratview
