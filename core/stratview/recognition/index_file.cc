// The invariant index's file format (index.h: Save / Load): a checksummed binary file.
#include <cstring>

#include "index_internal.h"
#include "stratview/base/byte_io.h"
#include "stratview/recognition/index.h"

namespace stratview {

using namespace index_internal;

void InvariantIndex::Save(const std::string& path) const {
  const Impl& m = *impl_;
  STRATVIEW_CHECK(m.built, "build() the index before saving it");
  ByteWriter w;
  w.Bytes(kMagic, 8);
  w.Put<std::uint32_t>(kVersion);
  w.Put<std::uint32_t>(static_cast<std::uint32_t>(m.options.kind));
  w.Put<std::uint32_t>(static_cast<std::uint32_t>(m.options.level));
  w.Put<std::uint32_t>(static_cast<std::uint32_t>(m.dims));
  w.Put<std::uint32_t>(static_cast<std::uint32_t>(m.options.neighbours));
  w.Put<std::uint32_t>(static_cast<std::uint32_t>(m.options.structure));
  w.Put<std::uint64_t>(m.names.size());
  w.Put<std::uint64_t>(m.entries.size());
  w.Put<std::uint64_t>(m.num_points_total());
  w.Put<double>(m.options.sigma);
  w.Put<double>(1.0);  // two reserved values (files before 2026-12 held unused bin widths here)
  w.Put<double>(1.0);
  std::string names;
  for (size_t i = 0; i < m.names.size(); ++i) {
    w.Put<std::uint64_t>(m.first_point[i]);
    w.Put<std::uint64_t>(m.num_points[i]);
    w.Put<std::uint64_t>(names.size());
    w.Put<std::uint64_t>(m.names[i].size());
    names += m.names[i];
  }
  for (const double v : m.coords) w.Put<double>(v);
  w.Put<std::uint64_t>(names.size());
  w.Bytes(names.data(), names.size());
  w.Align();
  w.Bytes(reinterpret_cast<const char*>(m.codes.data()), m.codes.size() * sizeof(float));
  w.Align();
  for (const auto& e : m.entries) {
    w.Put<std::uint32_t>(e.model);
    for (int k = 0; k < m.gsize; ++k) w.Put<std::uint32_t>(e.p[static_cast<size_t>(k)]);
  }
  w.Align();
  const std::uint64_t sum = Fnv1a(w.str().data(), w.str().size());
  w.Put<std::uint64_t>(sum);
  WriteFileBytes(path, w.str());
}

InvariantIndex InvariantIndex::Load(const std::string& path) {
  const std::string s = ReadFileBytes(path);
  STRATVIEW_CHECK(s.size() >= 16, path << ": not a stratview index (too short)");
  STRATVIEW_CHECK(std::memcmp(s.data(), kMagic, 8) == 0,
                  path << ": not a stratview index (bad magic)");
  std::uint64_t stored;
  std::memcpy(&stored, s.data() + s.size() - 8, 8);
  ByteReader r(s, path);
  r.Take(8, "magic");
  const auto version = r.Get<std::uint32_t>("version");
  STRATVIEW_CHECK(version >= 1 && version <= kVersion, path << ": index format version " << version
                                                            << ", this library reads 1 to "
                                                            << kVersion);
  STRATVIEW_CHECK(Fnv1a(s.data(), s.size() - 8) == stored,
                  path << ": checksum mismatch (corrupted index file)");
  const auto kind = r.Get<std::uint32_t>("kind");
  STRATVIEW_CHECK(kind <= 1, path << ": unknown index kind " << kind);
  IndexOptions o;
  o.kind = static_cast<IndexKind>(kind);
  const auto level = r.Get<std::uint32_t>("level");
  STRATVIEW_CHECK(level <= 2, path << ": bad level " << level);
  o.level = static_cast<Stratum>(level);
  const auto dims = r.Get<std::uint32_t>("dims");
  // A plane index's group size follows from its code dimension (5 or 6 points), and so do local
  // affine codes of a projective one (10 or 20 values, where projective codes have 5 or 30).
  // A space index's local affine codes have their own dimension (kSpaceLocalDims).
  if (o.kind == IndexKind::space)
    o.local_affine = o.level == Stratum::projective && static_cast<int>(dims) == kSpaceLocalDims;
  if (o.kind == IndexKind::plane) {
    o.local_affine = o.level == Stratum::projective &&
                     (static_cast<int>(dims) == CodeDimension(Stratum::affine, o.kind, 5) ||
                      static_cast<int>(dims) == CodeDimension(Stratum::affine, o.kind, 6));
    const Stratum code_level = o.local_affine ? Stratum::affine : o.level;
    o.group = static_cast<int>(dims) == CodeDimension(code_level, o.kind, 6) ? 6 : 5;
  }
  STRATVIEW_CHECK(
      static_cast<int>(dims) ==
          (o.local_affine && o.kind == IndexKind::space
               ? kSpaceLocalDims
               : CodeDimension(o.local_affine ? Stratum::affine : o.level, o.kind, o.group)),
      path << ": code dimension mismatch");
  o.neighbours = static_cast<int>(r.Get<std::uint32_t>("neighbours"));
  const auto structure = r.Get<std::uint32_t>("structure");
  STRATVIEW_CHECK(structure <= 1, path << ": bad structure " << structure);
  o.structure = static_cast<IndexStructure>(structure);
  const auto n_models = r.Get<std::uint64_t>("models"), n_codes = r.Get<std::uint64_t>("codes"),
             n_points = r.Get<std::uint64_t>("points");
  o.sigma = r.Get<double>("sigma");
  InvariantIndex idx(o);
  Impl& m = *idx.impl_;
  const double reserved0 = r.Get<double>("reserved"),
               reserved1 = r.Get<double>("reserved");  // ignored
  STRATVIEW_CHECK(reserved0 > 0 && reserved1 > 0, path << ": bad reserved values (a damaged file)");
  // Every count is checked against the bytes that remain before anything is allocated.
  STRATVIEW_CHECK(n_models <= s.size() / 32, path << ": model count exceeds the file size");
  std::vector<std::pair<std::uint64_t, std::uint64_t>> name_ref;
  for (std::uint64_t i = 0; i < n_models; ++i) {
    m.first_point.push_back(r.Get<std::uint64_t>("model table"));
    m.num_points.push_back(r.Get<std::uint64_t>("model table"));
    name_ref.push_back({r.Get<std::uint64_t>("model table"), r.Get<std::uint64_t>("model table")});
    STRATVIEW_CHECK(
        m.first_point.back() <= n_points && m.num_points.back() <= n_points - m.first_point.back(),
        path << ": model " << i << " points out of range");
  }
  STRATVIEW_CHECK(n_points <= s.size() / (8 * static_cast<size_t>(m.pdim)),
                  path << ": point count exceeds the file size");
  m.coords.resize(n_points * static_cast<size_t>(m.pdim));
  for (auto& v : m.coords) v = r.Get<double>("points");
  const auto names_len = r.Get<std::uint64_t>("names");
  const char* names = r.Take(names_len, "names");
  for (const auto& [off, len] : name_ref) {
    STRATVIEW_CHECK(off <= names_len && len <= names_len - off,
                    path << ": model name out of range");
    m.names.emplace_back(names + off, len);
  }
  r.Align();
  STRATVIEW_CHECK(n_codes <= s.size() / (dims * sizeof(float)),
                  path << ": code count exceeds the file size");
  const char* codes = r.Take(n_codes * dims * sizeof(float), "codes");
  m.codes.resize(n_codes * dims);
  if (!m.codes.empty()) std::memcpy(m.codes.data(), codes, m.codes.size() * sizeof(float));
  r.Align();
  STRATVIEW_CHECK(n_codes <= s.size() / (4 * (1 + static_cast<size_t>(m.gsize))),
                  path << ": entry count exceeds the file size");
  m.entries.resize(n_codes);
  for (auto& e : m.entries) {
    e.model = r.Get<std::uint32_t>("entries");
    STRATVIEW_CHECK(e.model < n_models, path << ": entry model out of range");
    e.p.fill(0);
    for (int k = 0; k < m.gsize; ++k) {
      auto& p = e.p[static_cast<size_t>(k)];
      p = r.Get<std::uint32_t>("entries");
      STRATVIEW_CHECK(p < m.num_points[e.model], path << ": entry point out of range");
    }
  }
  r.Align();
  STRATVIEW_CHECK(r.at() == s.size() - 8, path << ": trailing bytes before the checksum");
  STRATVIEW_CHECK(!m.entries.empty(), path << ": the index holds no codes");
  if (version < 3) m.Order();  // an implicit k-d tree's order: the packed tree's instead
  m.BuildBounds();
  if (o.structure == IndexStructure::hash) m.BuildHash();
  m.built = true;
  return idx;
}

}  // namespace stratview
