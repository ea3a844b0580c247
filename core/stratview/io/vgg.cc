#include "stratview/io/vgg.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "stratview/base/check.h"
#include "stratview/base/text_io.h"

namespace stratview {

namespace {

std::vector<std::vector<std::string>> ReadTokens(const std::filesystem::path& p) {
  std::ifstream in(p);
  STRATVIEW_CHECK(in.good(), "cannot open " << p.string());
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::vector<std::string> row;
    std::string tok;
    while (s >> tok) row.push_back(tok);
    if (!row.empty()) rows.push_back(row);
  }
  return rows;
}

double ToDouble(const std::string& s, const std::filesystem::path& p) {
  const std::optional<double> v = ParseDouble(s);
  STRATVIEW_CHECK(v.has_value(), "malformed number '" << s << "' in " << p.string());
  return *v;
}

}  // namespace

VggDataset LoadVggDataset(const std::string& dir) {
  namespace fs = std::filesystem;
  STRATVIEW_CHECK(fs::is_directory(dir), "not a directory: " << dir);
  std::vector<std::string> stems;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".P") stems.push_back(e.path().stem().string());
  }
  std::sort(stems.begin(), stems.end());
  STRATVIEW_CHECK(!stems.empty(), "no *.P camera files in " << dir);
  // Prefix: "bt.000" → "bt."; "001" → "".
  const std::string prefix = stems[0].find('.') == std::string::npos
                                 ? std::string()
                                 : stems[0].substr(0, stems[0].find('.') + 1);
  VggDataset d;
  d.view_names = stems;
  for (const auto& stem : stems) {
    const fs::path pp = fs::path(dir) / (stem + ".P");
    const auto rows = ReadTokens(pp);
    STRATVIEW_CHECK(
        rows.size() == 3 && rows[0].size() == 4 && rows[1].size() == 4 && rows[2].size() == 4,
        "expected a 3×4 matrix in " << pp.string());
    Matrix3x4d P;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 4; ++j) P(i, j) = ToDouble(rows[i][j], pp);
    d.cameras.push_back(P);
    const fs::path pc = fs::path(dir) / (stem + ".corners");
    Vector2dList c;
    if (fs::exists(pc)) {
      for (const auto& r : ReadTokens(pc)) {
        STRATVIEW_CHECK(r.size() >= 2, "expected 'x y' rows in " << pc.string());
        c.emplace_back(ToDouble(r[0], pc), ToDouble(r[1], pc));
      }
    }
    d.corners.push_back(c);
    const fs::path pl = fs::path(dir) / (stem + ".lines");
    std::vector<Eigen::Vector4d> segs;
    if (fs::exists(pl)) {
      for (const auto& r : ReadTokens(pl)) {
        STRATVIEW_CHECK(r.size() == 4, "expected 'x0 y0 x1 y1' rows in " << pl.string());
        segs.emplace_back(ToDouble(r[0], pl), ToDouble(r[1], pl), ToDouble(r[2], pl),
                          ToDouble(r[3], pl));
      }
    }
    d.lines.push_back(segs);
  }
  // nview-corners / nview-lines: one row per feature, an index per view or '*'.
  auto read_tracks = [&](const char* name, auto count, const char* what) {
    std::vector<std::vector<int>> tracks;
    const fs::path pn = fs::path(dir) / (prefix + name);
    if (!fs::exists(pn)) return tracks;
    for (const auto& r : ReadTokens(pn)) {
      STRATVIEW_CHECK(r.size() == stems.size(), name << " row with " << r.size() << " columns for "
                                                     << stems.size() << " views in "
                                                     << pn.string());
      std::vector<int> t;
      for (size_t v = 0; v < r.size(); ++v) {
        if (r[v] == "*") {
          t.push_back(-1);
        } else {
          const int idx = static_cast<int>(ToDouble(r[v], pn));
          STRATVIEW_CHECK(idx >= 0 && idx < count(v),
                          what << " index " << idx << " out of range in " << pn.string());
          t.push_back(idx);
        }
      }
      tracks.push_back(t);
    }
    return tracks;
  };
  d.tracks = read_tracks(
      "nview-corners", [&](size_t v) { return static_cast<int>(d.corners[v].size()); }, "corner");
  d.line_tracks = read_tracks(
      "nview-lines", [&](size_t v) { return static_cast<int>(d.lines[v].size()); }, "line");
  const fs::path l3 = fs::path(dir) / (prefix + "l3d");
  if (fs::exists(l3)) {
    for (const auto& r : ReadTokens(l3)) {
      STRATVIEW_CHECK(r.size() == 6, "expected 'x0 y0 z0 x1 y1 z1' rows in " << l3.string());
      d.segments3d.emplace_back(
          Eigen::Vector3d(ToDouble(r[0], l3), ToDouble(r[1], l3), ToDouble(r[2], l3)),
          Eigen::Vector3d(ToDouble(r[3], l3), ToDouble(r[4], l3), ToDouble(r[5], l3)));
    }
  }
  const fs::path p3 = fs::path(dir) / (prefix + "p3d");
  if (fs::exists(p3)) {
    for (const auto& r : ReadTokens(p3)) {
      STRATVIEW_CHECK(r.size() == 3, "expected 'x y z' rows in " << p3.string());
      d.points.emplace_back(ToDouble(r[0], p3), ToDouble(r[1], p3), ToDouble(r[2], p3));
    }
  }
  return d;
}

}  // namespace stratview
