#include "stratview/colmap/database.h"

#include <sqlite3.h>

#include <cstring>
#include <filesystem>
#include <memory>
#include <set>
#include <sstream>

#include "stratview/base/check.h"

namespace stratview::colmap {

std::uint64_t PairId(std::uint32_t a, std::uint32_t b) {
  if (a > b) std::swap(a, b);
  return kMaxImageId * static_cast<std::uint64_t>(a) + b;
}

std::pair<std::uint32_t, std::uint32_t> ImageIdsFromPairId(std::uint64_t pair_id) {
  const std::uint64_t b = pair_id % kMaxImageId;
  const std::uint64_t a = (pair_id - b) / kMaxImageId;
  STRATVIEW_CHECK(a <= 0xffffffffu && a <= b, "invalid pair_id " << pair_id);
  return {static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b)};
}

namespace {

struct DbCloser {
  void operator()(sqlite3* db) const { sqlite3_close_v2(db); }
};
struct StmtCloser {
  void operator()(sqlite3_stmt* s) const { sqlite3_finalize(s); }
};
using Db = std::unique_ptr<sqlite3, DbCloser>;
using Stmt = std::unique_ptr<sqlite3_stmt, StmtCloser>;

std::string UriEscape(const std::string& path) {
  std::ostringstream os;
  for (unsigned char c : path) {
    if (c == '%' || c == '?' || c == '#' || c < 0x20 || c >= 0x7f) {
      static const char* hex = "0123456789ABCDEF";
      os << '%' << hex[c >> 4] << hex[c & 15];
    } else {
      os << c;
    }
  }
  return os.str();
}

Stmt Prepare(sqlite3* db, const std::string& sql) {
  sqlite3_stmt* s = nullptr;
  const int rc = sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr);
  STRATVIEW_CHECK(rc == SQLITE_OK, "SQLite: " << sqlite3_errmsg(db) << " (" << sql << ")");
  return Stmt(s);
}

std::set<std::string> Tables(sqlite3* db) {
  std::set<std::string> t;
  Stmt s = Prepare(db, "SELECT name FROM sqlite_master WHERE type='table'");
  int rc;
  while ((rc = sqlite3_step(s.get())) == SQLITE_ROW)
    t.insert(reinterpret_cast<const char*>(sqlite3_column_text(s.get(), 0)));
  STRATVIEW_CHECK(rc == SQLITE_DONE, "SQLite: " << sqlite3_errmsg(db));
  return t;
}

std::set<std::string> Columns(sqlite3* db, const std::string& table) {
  std::set<std::string> c;
  Stmt s = Prepare(db, "PRAGMA table_info(" + table + ")");
  while (sqlite3_step(s.get()) == SQLITE_ROW)
    c.insert(reinterpret_cast<const char*>(sqlite3_column_text(s.get(), 1)));
  return c;
}

template <typename T>
std::vector<T> Blob(sqlite3_stmt* s, int col, std::int64_t rows, std::int64_t cols,
                    const std::string& what) {
  STRATVIEW_CHECK(rows >= 0 && cols >= 0 && (cols == 0 || rows <= (1LL << 40) / cols),
                  what << ": bad blob shape " << rows << "×" << cols);
  const int bytes = sqlite3_column_bytes(s, col);
  const void* data = sqlite3_column_blob(s, col);
  const std::int64_t need = rows * cols * static_cast<std::int64_t>(sizeof(T));
  STRATVIEW_CHECK(bytes == need, what << ": blob of " << bytes << " bytes, expected " << need
                                      << " for " << rows << "×" << cols);
  std::vector<T> v(static_cast<size_t>(rows * cols));
  if (need > 0) std::memcpy(v.data(), data, static_cast<size_t>(need));
  return v;
}

bool Matrix3(sqlite3_stmt* s, int col, Eigen::Matrix3d* M, const std::string& what) {
  const int bytes = sqlite3_column_bytes(s, col);
  if (bytes == 0 || sqlite3_column_type(s, col) == SQLITE_NULL) return false;
  STRATVIEW_CHECK(bytes == 72, what << ": 3×3 matrix blob of " << bytes << " bytes");
  double v[9];
  std::memcpy(v, sqlite3_column_blob(s, col), 72);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) (*M)(r, c) = v[3 * r + c];
  return true;
}

}  // namespace

Database ReadDatabase(const std::string& path) {
  STRATVIEW_CHECK(std::filesystem::is_regular_file(path), "database not found: " << path);
  sqlite3* raw = nullptr;
  const std::string uri =
      "file:" + UriEscape(std::filesystem::absolute(path).string()) + "?mode=ro&immutable=1";
  const int rc =
      sqlite3_open_v2(uri.c_str(), &raw, SQLITE_OPEN_READONLY | SQLITE_OPEN_URI, nullptr);
  Db db(raw);
  STRATVIEW_CHECK(rc == SQLITE_OK, "cannot open " << path << " read-only: "
                                                  << (raw ? sqlite3_errmsg(raw) : "out of memory"));
  std::set<std::string> tables;
  try {
    tables = Tables(db.get());
  } catch (const std::invalid_argument& e) {
    STRATVIEW_CHECK(false, path << " is not an SQLite database: " << e.what());
  }
  for (const char* t : {"cameras", "images", "keypoints", "matches", "two_view_geometries"})
    STRATVIEW_CHECK(tables.count(t), path << " is not a COLMAP database (no table '" << t << "')");
  Database d;
  d.schema = (tables.count("frames") && tables.count("rigs")) ? "4.x" : "3.8";
  if (d.schema == "3.8")
    STRATVIEW_CHECK(Columns(db.get(), "images").count("camera_id"),
                    path << ": images table without camera_id");

  {
    Stmt s = Prepare(
        db.get(), "SELECT camera_id, model, width, height, params FROM cameras ORDER BY camera_id");
    while (sqlite3_step(s.get()) == SQLITE_ROW) {
      Camera c;
      c.camera_id = static_cast<std::uint32_t>(sqlite3_column_int64(s.get(), 0));
      c.model_id = sqlite3_column_int(s.get(), 1);
      c.width = static_cast<std::uint64_t>(sqlite3_column_int64(s.get(), 2));
      c.height = static_cast<std::uint64_t>(sqlite3_column_int64(s.get(), 3));
      const int np = CameraModelNumParams(c.model_id);
      STRATVIEW_CHECK(np >= 0,
                      path << ": camera " << c.camera_id << " has unknown model id " << c.model_id);
      c.params =
          Blob<double>(s.get(), 4, np, 1, "camera " + std::to_string(c.camera_id) + " params");
      d.cameras.push_back(c);
    }
  }
  {
    Stmt s = Prepare(db.get(), "SELECT image_id, name, camera_id FROM images ORDER BY image_id");
    while (sqlite3_step(s.get()) == SQLITE_ROW) {
      DatabaseImage im;
      im.image_id = static_cast<std::uint32_t>(sqlite3_column_int64(s.get(), 0));
      const unsigned char* name = sqlite3_column_text(s.get(), 1);
      im.name = name ? reinterpret_cast<const char*>(name) : "";
      im.camera_id = static_cast<std::uint32_t>(sqlite3_column_int64(s.get(), 2));
      d.images.push_back(im);
    }
  }
  {
    Stmt s = Prepare(db.get(), "SELECT image_id, rows, cols, data FROM keypoints");
    while (sqlite3_step(s.get()) == SQLITE_ROW) {
      const auto id = static_cast<std::uint32_t>(sqlite3_column_int64(s.get(), 0));
      const std::int64_t rows = sqlite3_column_int64(s.get(), 1),
                         cols = sqlite3_column_int64(s.get(), 2);
      STRATVIEW_CHECK(rows == 0 || cols >= 2,
                      path << ": keypoints of image " << id << " have " << cols << " columns");
      const auto v =
          Blob<float>(s.get(), 3, rows, cols, "keypoints of image " + std::to_string(id));
      auto& kp = d.keypoints[id];
      for (std::int64_t r = 0; r < rows; ++r) kp.emplace_back(v[r * cols], v[r * cols + 1]);
    }
  }
  auto read_pairs = [&](sqlite3_stmt* s, int col, std::int64_t rows, std::int64_t cols,
                        const std::string& what) {
    STRATVIEW_CHECK(rows == 0 || cols == 2, what << ": " << cols << " columns (expected 2)");
    const auto v = Blob<std::uint32_t>(s, col, rows, cols, what);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
    for (std::int64_t r = 0; r < rows; ++r) out.emplace_back(v[2 * r], v[2 * r + 1]);
    return out;
  };
  {
    Stmt s = Prepare(db.get(), "SELECT pair_id, rows, cols, data FROM matches");
    while (sqlite3_step(s.get()) == SQLITE_ROW) {
      const auto ids =
          ImageIdsFromPairId(static_cast<std::uint64_t>(sqlite3_column_int64(s.get(), 0)));
      d.matches[ids] =
          read_pairs(s.get(), 3, sqlite3_column_int64(s.get(), 1), sqlite3_column_int64(s.get(), 2),
                     "matches " + std::to_string(ids.first) + "-" + std::to_string(ids.second));
    }
  }
  {
    Stmt s = Prepare(db.get(),
                     "SELECT pair_id, rows, cols, data, config, F, E, H FROM two_view_geometries");
    while (sqlite3_step(s.get()) == SQLITE_ROW) {
      const auto ids =
          ImageIdsFromPairId(static_cast<std::uint64_t>(sqlite3_column_int64(s.get(), 0)));
      const std::string what =
          "two-view geometry " + std::to_string(ids.first) + "-" + std::to_string(ids.second);
      TwoViewGeometry g;
      g.inlier_matches = read_pairs(s.get(), 3, sqlite3_column_int64(s.get(), 1),
                                    sqlite3_column_int64(s.get(), 2), what);
      g.config = sqlite3_column_int(s.get(), 4);
      g.has_F = Matrix3(s.get(), 5, &g.F, what + " F");
      g.has_E = Matrix3(s.get(), 6, &g.E, what + " E");
      g.has_H = Matrix3(s.get(), 7, &g.H, what + " H");
      d.two_view_geometries[ids] = g;
    }
  }
  return d;
}

}  // namespace stratview::colmap
