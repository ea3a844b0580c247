// Stand-alone driver for the fuzz targets when libFuzzer is not available (GCC builds, CI).
// Same entry point as libFuzzer (LLVMFuzzerTestOneInput), same command-line shape:
//   fuzz_<reader> [-runs=N] [-seed=S] [-max_len=L] CORPUS_DIR_OR_FILE...
// Every corpus input is run as is, then N inputs mutated from them (byte flips, random bytes,
// "interesting" integers written over 1/2/4/8-byte fields, truncation, insertion, erasure,
// duplication of a chunk). A target may only throw std::invalid_argument for bad input — anything
// else escapes and aborts, and the sanitizer build turns every memory error into a failure.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

std::string Slurp(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

void Run(const std::string& s) {
  LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
}

std::string Mutate(std::string s, std::mt19937_64& rng, std::size_t max_len) {
  auto pick = [&](std::size_t n) {
    return n == 0 ? std::size_t{0} : static_cast<std::size_t>(rng() % n);
  };
  static const std::uint64_t kInteresting[] = {
      0,          1,          2,          0x7f,       0x80,  0xff,       0x7fff, 0xffff,
      0x7fffffff, 0x80000000, 0xffffffff, 1ull << 40, ~0ull, ~0ull >> 1, 1000000};
  const int n = 1 + static_cast<int>(rng() % 8);
  for (int k = 0; k < n; ++k) {
    switch (rng() % 8) {
      case 0:
        if (!s.empty()) s[pick(s.size())] ^= static_cast<char>(1u << (rng() % 8));
        break;
      case 1:
        if (!s.empty()) s[pick(s.size())] = static_cast<char>(rng() & 0xff);
        break;
      case 2: {  // an interesting integer over a 1/2/4/8-byte little-endian field
        const std::size_t w = std::size_t{1} << (rng() % 4);
        if (s.size() < w) break;
        const std::uint64_t v = kInteresting[pick(std::size(kInteresting))];
        std::memcpy(&s[pick(s.size() - w + 1)], &v, w);
        break;
      }
      case 3:
        s.resize(pick(s.size() + 1));
        break;
      case 4: {
        std::string ins(1 + pick(16), '\0');
        for (char& c : ins) c = static_cast<char>(rng() & 0xff);
        s.insert(pick(s.size() + 1), ins);
        break;
      }
      case 5: {
        if (s.empty()) break;
        const std::size_t at = pick(s.size());
        s.erase(at, 1 + pick(std::min<std::size_t>(64, s.size() - at)));
        break;
      }
      case 6: {
        if (s.empty()) break;
        const std::size_t at = pick(s.size()),
                          len = 1 + pick(std::min<std::size_t>(64, s.size() - at));
        s.insert(pick(s.size() + 1), s.substr(at, len));
        break;
      }
      default: {  // a decimal/text token, for the text readers
        static const char* kTokens[] = {" ",
                                        "\n",
                                        "#",
                                        "-1",
                                        "0",
                                        "nan",
                                        "inf",
                                        "1e309",
                                        "-0",
                                        "99999999999999999999",
                                        "SIMPLE_PINHOLE",
                                        "PINHOLE",
                                        "CAMERA",
                                        "\r\n",
                                        "\t"};
        s.insert(pick(s.size() + 1), kTokens[pick(std::size(kTokens))]);
        break;
      }
    }
  }
  if (s.size() > max_len) s.resize(max_len);
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  long runs = 1000;
  std::uint64_t seed = 1;
  std::size_t max_len = 1 << 20;
  std::vector<std::string> corpus;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("-runs=", 0) == 0)
      runs = std::atol(a.c_str() + 6);
    else if (a.rfind("-seed=", 0) == 0)
      seed = std::strtoull(a.c_str() + 6, nullptr, 10);
    else if (a.rfind("-max_len=", 0) == 0)
      max_len = std::strtoull(a.c_str() + 9, nullptr, 10);
    else if (std::filesystem::is_directory(a)) {
      std::vector<std::filesystem::path> files;
      for (const auto& e : std::filesystem::directory_iterator(a))
        if (e.is_regular_file()) files.push_back(e.path());
      std::sort(files.begin(), files.end());
      for (const auto& f : files) corpus.push_back(Slurp(f));
    } else if (std::filesystem::is_regular_file(a)) {
      corpus.push_back(Slurp(a));
    } else {
      std::cerr << "fuzz driver: no such corpus " << a << "\n";
      return 2;
    }
  }
  if (corpus.empty()) {
    std::cerr << "fuzz driver: give at least one corpus file or directory\n";
    return 2;
  }
  for (const auto& s : corpus) Run(s);
  std::mt19937_64 rng(seed);
  for (long r = 0; r < runs; ++r) Run(Mutate(corpus[rng() % corpus.size()], rng, max_len));
  std::cout << "fuzz driver: " << corpus.size() << " corpus inputs + " << runs
            << " mutations, seed " << seed << ", no crash\n";
  return 0;
}
