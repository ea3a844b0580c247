// Fuzz target: the COLMAP database reader (stratview::colmap::ReadDatabase). The input is the
// database file's bytes, written to a private temporary file (the reader opens it read-only and
// immutable). Bad input may only raise std::invalid_argument.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "stratview/colmap/database.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fs = std::filesystem;
  static const fs::path file =
      fs::temp_directory_path() / ("stratview_fuzz_db_" + std::to_string(getpid()) + ".db");
  std::ofstream(file, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  try {
    const auto db = stratview::colmap::ReadDatabase(file.string());
    (void)db;
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
