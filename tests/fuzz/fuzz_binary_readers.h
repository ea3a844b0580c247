// One libFuzzer target per COLMAP binary reader: STRATVIEW_FUZZ_BINARY(ParseCamerasBinary) defines
// LLVMFuzzerTestOneInput for that reader. Bad input may only raise std::invalid_argument.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "stratview/colmap/model.h"

#define STRATVIEW_FUZZ_BINARY(parse)                                                  \
  extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) { \
    try {                                                                             \
      const auto parsed = stratview::colmap::parse(                                   \
          std::string(reinterpret_cast<const char*>(data), size), "fuzz input");      \
      (void)parsed;                                                                   \
    } catch (const std::invalid_argument&) {                                          \
    }                                                                                 \
    return 0;                                                                         \
  }
