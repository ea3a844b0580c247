// Internal (not installed): the C API's context and the exception → status boundary shared by
// the core and plugin C entry points.
#pragma once

#include <cstring>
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
    case SV_INTRINSICS_CONSTANT:
      return "constant";
    case SV_INTRINSICS_PER_IMAGE:
      return "per_image";
    case SV_INTRINSICS_AUTO:
      return "auto";
    default:
      return "";
  }
}

inline bool KnownCameraModel(int model) {
  return model >= SV_CAMERA_SIMPLE_PINHOLE && model <= SV_CAMERA_OPENCV;
}

inline int Fail(sv_context* ctx, const char* function, int code, const std::string& why) {
  ctx->last_error = std::string(function) + ": " + why;
  return code;
}

// The options struct of a caller, which may be older (smaller) than ours: its fields over the
// defaults. False for a struct_size that was never set.
template <typename Options, typename Init>
bool ReadOptions(const Options* given, Options& o, Init init) {
  init(&o);
  if (!given) return true;
  if (given->struct_size < sizeof(size_t) || given->struct_size > sizeof(Options)) return false;
  std::memcpy(&o, given, given->struct_size);
  return true;
}

// Reads the caller's options (see ReadOptions) and checks their intrinsics model and camera model
// fields; on failure the status with its message, else SV_OK and *intrinsics the core's name.
template <typename Options, typename Init>
int ReadModeOptions(sv_context* ctx, const char* function, const Options* given, Options& o,
                    Init init, std::string* intrinsics) {
  if (!ReadOptions(given, o, init))
    return Fail(ctx, function, SV_ERROR_INVALID_ARGUMENT,
                "options->struct_size not set (call the options' _init)");
  *intrinsics = IntrinsicsName(o.intrinsics);
  if (intrinsics->empty())
    return Fail(ctx, function, SV_ERROR_INVALID_ARGUMENT,
                "unknown intrinsics model " + std::to_string(o.intrinsics));
  if (!KnownCameraModel(o.camera_model))
    return Fail(ctx, function, SV_ERROR_INVALID_ARGUMENT,
                "unknown camera model " + std::to_string(o.camera_model));
  return SV_OK;
}

}  // namespace stratview::c_api
