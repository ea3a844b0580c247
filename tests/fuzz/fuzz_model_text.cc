// Fuzz target: the text model reader (cameras.txt, images.txt, points3D.txt[, rigs.txt,
// frames.txt]). The input is the files' contents separated by NUL bytes, written to a private
// temporary folder and read with stratview::colmap::ReadModelText. Bad input may only raise
// std::invalid_argument.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "stratview/colmap/model.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fs = std::filesystem;
  // One folder per process, removed at exit.
  static const struct Scratch {
    fs::path path = fs::temp_directory_path() / ("stratview_fuzz_text_" + std::to_string(getpid()));
    ~Scratch() {
      std::error_code ec;
      fs::remove_all(path, ec);
    }
  } scratch;
  const fs::path& dir = scratch.path;
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string in(reinterpret_cast<const char*>(data), size);
  const char* names[] = {"cameras.txt", "images.txt", "points3D.txt", "rigs.txt", "frames.txt"};
  std::size_t start = 0;
  for (int k = 0; k < 5 && start <= in.size(); ++k) {
    const std::size_t end = std::min(in.find('\0', start), in.size());
    std::ofstream(dir / names[k], std::ios::binary) << in.substr(start, end - start);
    start = end + 1;
  }
  try {
    const auto m = stratview::colmap::ReadModelText(dir.string());
    (void)m;
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
