// Fuzz target: the invariant index file reader (stratview::InvariantIndex::Load). The input is
// an index file; its trailing FNV-1a checksum is recomputed first so that mutations reach the
// parser instead of stopping at the checksum test (which has its own tests). Bad input may only
// raise std::invalid_argument.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "stratview/recognition/index.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fs = std::filesystem;
  static const fs::path file =
      fs::temp_directory_path() / ("stratview_fuzz_index_" + std::to_string(getpid()) + ".svx");
  std::string s(reinterpret_cast<const char*>(data), size);
  if (s.size() >= 16) {
    const std::uint64_t h = stratview::InvariantIndex::FileChecksum(s.data(), s.size() - 8);
    std::memcpy(&s[s.size() - 8], &h, 8);
  }
  std::ofstream(file, std::ios::binary | std::ios::trunc)
      .write(s.data(), static_cast<std::streamsize>(s.size()));
  try {
    const stratview::InvariantIndex idx = stratview::InvariantIndex::Load(file.string());
    (void)idx.num_codes();
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
