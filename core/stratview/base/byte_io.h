// Internal (not installed): bounds-checked byte buffers for the binary files stratview reads and
// writes (the invariant index's file, COLMAP's .bin models), values in host byte order (both
// formats are little-endian, as every platform stratview builds on). Reading past the end, a
// count larger than the bytes left or an unterminated string throws std::invalid_argument naming
// the file and the byte offset — a damaged file is a clear error, never a crash.
#pragma once

#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "stratview/base/check.h"

namespace stratview {

class ByteWriter {
 public:
  template <typename T>
  void Put(const T& v) {
    char buf[sizeof(T)];
    std::memcpy(buf, &v, sizeof(T));
    s_.append(buf, sizeof(T));
  }
  void Bytes(const char* p, size_t n) { s_.append(p, n); }
  void CString(const std::string& s) {  // NUL-terminated
    s_.append(s);
    s_.push_back('\0');
  }
  void Align(size_t k = 8) {  // zero padding to a multiple of k bytes
    while (s_.size() % k) s_.push_back('\0');
  }
  std::string& str() { return s_; }
  const std::string& str() const { return s_; }

 private:
  std::string s_;
};

class ByteReader {
 public:
  // `bytes` must outlive the reader; `name` (a path) goes into the error messages.
  ByteReader(const std::string& bytes, std::string name) : b_(bytes), name_(std::move(name)) {}
  template <typename T>
  T Get(const char* what = "a value") {
    Need(sizeof(T), what);
    T v;
    std::memcpy(&v, b_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  const char* Take(size_t n, const char* what) {  // n bytes in place
    Need(n, what);
    const char* p = b_.data() + pos_;
    pos_ += n;
    return p;
  }
  std::string CString() {
    const size_t end = b_.find('\0', pos_);
    STRATVIEW_CHECK(end != std::string::npos,
                    name_ << ": unterminated string at byte " << pos_ << " (truncated file?)");
    std::string s = b_.substr(pos_, end - pos_);
    pos_ = end + 1;
    return s;
  }
  // A count of records each at least `min_record` bytes, checked against what remains.
  template <typename Int = std::uint64_t>
  Int Count(size_t min_record) {
    const Int n = Get<Int>("a count");
    STRATVIEW_CHECK(min_record == 0 || n <= Remaining() / min_record,
                    name_ << ": count " << n << " at byte " << pos_ - sizeof(Int)
                          << " exceeds the file size (corrupted or truncated)");
    return n;
  }
  void Need(size_t n, const char* what = "a value") const {
    STRATVIEW_CHECK(n <= Remaining(), name_ << ": truncated at byte " << pos_ << " (reading "
                                            << what << ": needs " << n << " more bytes, "
                                            << Remaining() << " left)");
  }
  void Align(size_t k = 8) { pos_ = (pos_ + k - 1) / k * k; }
  void End() const {
    STRATVIEW_CHECK(pos_ == b_.size(),
                    name_ << ": " << Remaining() << " trailing bytes after the last record");
  }
  size_t Remaining() const { return pos_ <= b_.size() ? b_.size() - pos_ : 0; }
  size_t at() const { return pos_; }
  const std::string& name() const { return name_; }

 private:
  const std::string& b_;
  std::string name_;
  size_t pos_ = 0;
};

// The whole file; std::invalid_argument if it cannot be opened.
inline std::string ReadFileBytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  STRATVIEW_CHECK(f, "cannot open " << path);
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

inline void WriteFileBytes(const std::string& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  STRATVIEW_CHECK(f, "cannot write " << path);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  STRATVIEW_CHECK(f, "error writing " << path);
}

}  // namespace stratview
