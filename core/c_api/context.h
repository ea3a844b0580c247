// Internal (not installed): the C API's context and the exception → status boundary shared by
// the core and plugin C entry points.
#pragma once

#include <exception>
#include <new>
#include <stdexcept>
#include <string>

#include "stratview/stratview.h"

struct sv_context {
  std::string last_error;
};

namespace stratview::c_api {

// Runs f (returning an SV_* code) with every exception turned into a code and a message on ctx.
template <typename F>
int Guard(sv_context* ctx, const char* function, F&& f) noexcept {
  if (ctx == nullptr) return SV_ERROR_INVALID_ARGUMENT;
  try {
    ctx->last_error.clear();
    return f();
  } catch (const std::invalid_argument& e) {
    ctx->last_error = std::string(function) + ": " + e.what();
    return SV_ERROR_INVALID_ARGUMENT;
  } catch (const std::bad_alloc&) {
    ctx->last_error = std::string(function) + ": out of memory";
    return SV_ERROR_INTERNAL;
  } catch (const std::exception& e) {
    ctx->last_error = std::string(function) + ": " + e.what();
    return SV_ERROR_INTERNAL;
  } catch (...) {
    ctx->last_error = std::string(function) + ": unknown error";
    return SV_ERROR_INTERNAL;
  }
}

// SV_INTRINSICS_* → the core's mode name ("constant", "per_image", "auto"); empty if unknown.
inline std::string IntrinsicsName(int intrinsics) {
  switch (intrinsics) {
    case SV_INTRINSICS_CONSTANT: return "constant";
    case SV_INTRINSICS_PER_IMAGE: return "per_image";
    case SV_INTRINSICS_AUTO: return "auto";
    default: return "";
  }
}

inline bool KnownCameraModel(int model) { return model >= SV_CAMERA_SIMPLE_PINHOLE && model <= SV_CAMERA_OPENCV; }

inline int Fail(sv_context* ctx, const char* function, int code, const std::string& why) {
  ctx->last_error = std::string(function) + ": " + why;
  return code;
}

}  // namespace stratview::c_api
