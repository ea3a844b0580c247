#include "stratview/recognition/index.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <numeric>
#include <set>
#include <unordered_map>

#include "stratview/base/check.h"
#include "stratview/invariants/plane.h"
#include "stratview/invariants/uncertainty.h"

namespace stratview {

namespace {

constexpr char kMagic[8] = {'S', 'V', 'I', 'N', 'D', 'E', 'X', '\0'};
constexpr std::uint32_t kVersion = 1;
constexpr int kLeaf = 8;

struct Entry {
  std::uint32_t model;
  std::array<std::uint32_t, 5> p;  // model point indices in canonical order
};

std::uint64_t Fnv1a(const char* data, size_t n) {
  std::uint64_t h = 1469598103934665603ull;
  for (size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 1099511628211ull;
  }
  return h;
}

double Area2(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return std::abs((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
}

}  // namespace

std::string IndexStructureName(IndexStructure s) { return s == IndexStructure::kdtree ? "kdtree" : "hash"; }

IndexStructure IndexStructureFromName(const std::string& name) {
  if (name == "kdtree") return IndexStructure::kdtree;
  if (name == "hash") return IndexStructure::hash;
  STRATVIEW_CHECK(false, "structure must be 'kdtree' or 'hash', got '" << name << "'");
  return IndexStructure::kdtree;
}

int InvariantIndex::CodeDimension(Stratum level) {
  switch (level) {
    case Stratum::projective: return 5;
    case Stratum::affine:
    case Stratum::similarity: return 10;
    default: break;
  }
  STRATVIEW_CHECK(false, "an index level must be projective, affine or similarity, got " << StratumName(level));
  return 0;
}

Eigen::VectorXd InvariantIndex::GroupCode(const Vector2dList& f, Stratum level, std::vector<int>* order) {
  STRATVIEW_CHECK(f.size() == 5, "a group has 5 points, got " << f.size());
  Eigen::VectorXd code(CodeDimension(level));
  std::array<double, 5> share{};
  if (level == Stratum::projective) {
    Vector3dList h;
    for (const auto& p : f) h.push_back(p.homogeneous());
    const SymmetricFiveInvariants s = SymmetricFivePointInvariants(h);
    for (int k = 0; k < 5; ++k) code(k) = std::log(s.j(k) - 27.0 / 4.0 + 1.0);
    if (order) order->assign(s.order.begin(), s.order.end());
    return code;
  }
  std::vector<double> v;
  double total = 0;
  for (int i = 0; i < 5; ++i)
    for (int j = i + 1; j < 5; ++j) {
      if (level == Stratum::affine) {
        for (int k = j + 1; k < 5; ++k) {
          const double a = Area2(f[i], f[j], f[k]);
          v.push_back(a);
          share[i] += a;
          share[j] += a;
          share[k] += a;
          total += a;
        }
      } else {
        const double d = (f[i] - f[j]).norm();
        v.push_back(d);
        share[i] += d;
        share[j] += d;
        total += d;
      }
    }
  STRATVIEW_CHECK(std::isfinite(total) && total > 0, "degenerate group (all points coincide or are collinear)");
  for (double& x : v) x /= total;
  std::sort(v.begin(), v.end());
  if (level == Stratum::affine) {
    // Three collinear points of five make one area vanish: unstable (like the projective case).
    STRATVIEW_CHECK(v[0] > 1e-6, "degenerate group: three of the five points are collinear");
  }
  for (size_t k = 0; k < v.size(); ++k) code(static_cast<Eigen::Index>(k)) = v[k];
  if (order) {
    order->resize(5);
    std::iota(order->begin(), order->end(), 0);
    std::stable_sort(order->begin(), order->end(), [&](int a, int b) { return share[a] < share[b]; });
  }
  return code;
}

std::vector<std::array<int, 5>> InvariantIndex::Groups(const Vector2dList& pts, int neighbours) {
  STRATVIEW_CHECK(neighbours >= 4 && neighbours <= 12, "neighbours must be in [4, 12], got " << neighbours);
  const int n = static_cast<int>(pts.size());
  std::vector<std::array<int, 5>> groups;
  if (n < 5) return groups;
  const int k = std::min(neighbours, n - 1);
  std::vector<std::pair<double, int>> d(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) d[j] = {j == i ? std::numeric_limits<double>::infinity() : (pts[j] - pts[i]).squaredNorm(), j};
    std::partial_sort(d.begin(), d.begin() + k, d.end());
    // Every 4-subset of the k nearest neighbours.
    for (int a = 0; a < k; ++a)
      for (int b = a + 1; b < k; ++b)
        for (int c = b + 1; c < k; ++c)
          for (int e = c + 1; e < k; ++e) groups.push_back({i, d[a].second, d[b].second, d[c].second, d[e].second});
  }
  return groups;
}

Uncertain InvariantIndex::GroupCodeWithCovariance(const Vector2dList& five, Stratum level, double sigma) {
  STRATVIEW_CHECK(five.size() == 5, "a group has 5 points, got " << five.size());
  Eigen::VectorXd x(10);
  for (int k = 0; k < 5; ++k) x.segment<2>(2 * k) = five[static_cast<size_t>(k)];
  return PropagateCovariance(
      [level](const Eigen::VectorXd& v) {
        Vector2dList f;
        for (int k = 0; k < 5; ++k) f.push_back(v.segment<2>(2 * k));
        return GroupCode(f, level);
      },
      x, IsotropicCovariance(10, sigma));
}

std::uint64_t InvariantIndex::FileChecksum(const char* data, size_t n) { return Fnv1a(data, n); }

struct InvariantIndex::Impl {
  IndexOptions options;
  bool built = false;
  std::vector<std::string> names;
  std::vector<std::uint64_t> first_point, num_points;
  std::vector<Eigen::Vector2d> points;
  int dims = 0;
  std::vector<float> codes;    // n × dims, in k-d tree order after Build
  std::vector<Entry> entries;  // same order
  std::array<double, 2> bin_width{1, 1};
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> hash;

  size_t size() const { return entries.size(); }
  const float* code(size_t i) const { return codes.data() + i * static_cast<size_t>(dims); }

  // Implicit balanced k-d tree: the median of [lo, hi) splits on dimension depth % dims.
  void BuildTree(std::vector<std::uint32_t>& perm, size_t lo, size_t hi, int depth, const std::vector<float>& raw) {
    if (hi - lo <= static_cast<size_t>(kLeaf)) return;
    const size_t mid = (lo + hi) / 2;
    const int dim = depth % dims;
    std::nth_element(perm.begin() + static_cast<long>(lo), perm.begin() + static_cast<long>(mid),
                     perm.begin() + static_cast<long>(hi), [&](std::uint32_t a, std::uint32_t b) {
                       return raw[a * static_cast<size_t>(dims) + dim] < raw[b * static_cast<size_t>(dims) + dim];
                     });
    BuildTree(perm, lo, mid, depth + 1, raw);
    BuildTree(perm, mid + 1, hi, depth + 1, raw);
  }

  bool InBox(size_t i, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) const {
    const float* c = code(i);
    for (int d = 0; d < dims; ++d)
      if (c[d] < lo(d) || c[d] > hi(d)) return false;
    return true;
  }

  void Search(size_t a, size_t b, int depth, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
              std::vector<std::uint32_t>& out) const {
    if (b - a <= static_cast<size_t>(kLeaf)) {
      for (size_t i = a; i < b; ++i)
        if (InBox(i, lo, hi)) out.push_back(static_cast<std::uint32_t>(i));
      return;
    }
    const size_t mid = (a + b) / 2;
    const int dim = depth % dims;
    const double v = code(mid)[dim];
    if (InBox(mid, lo, hi)) out.push_back(static_cast<std::uint32_t>(mid));
    if (lo(dim) <= v) Search(a, mid, depth + 1, lo, hi, out);
    if (hi(dim) >= v) Search(mid + 1, b, depth + 1, lo, hi, out);
  }

  // Hash: quantile (equal-population) bins on the four dimensions of largest spread (the LLAH
  // idea), recomputed deterministically from the stored codes at build and load.
  std::vector<int> hash_dims;
  std::vector<std::vector<double>> edges;  // interior bin edges per hashed dimension

  int Bin(int k, double v) const {
    const auto& e = edges[static_cast<size_t>(k)];
    return static_cast<int>(std::upper_bound(e.begin(), e.end(), v) - e.begin());
  }

  void BuildHash() {
    hash.clear();
    hash_dims.clear();
    edges.clear();
    const size_t n = size();
    std::vector<std::pair<double, int>> spread;
    std::vector<double> col(n);
    for (int d = 0; d < dims; ++d) {
      for (size_t i = 0; i < n; ++i) col[i] = code(i)[d];
      std::sort(col.begin(), col.end());
      spread.push_back({col[(3 * n) / 4] - col[n / 4], d});
    }
    std::sort(spread.rbegin(), spread.rend());
    const int h = std::min(dims, 4);
    const int bins = std::clamp(static_cast<int>(std::pow(static_cast<double>(n) / 8.0, 1.0 / h)), 1, 32);
    for (int k = 0; k < h; ++k) {
      const int d = spread[static_cast<size_t>(k)].second;
      hash_dims.push_back(d);
      for (size_t i = 0; i < n; ++i) col[i] = code(i)[d];
      std::sort(col.begin(), col.end());
      std::vector<double> e;
      for (int b = 1; b < bins; ++b) e.push_back(col[(static_cast<size_t>(b) * n) / static_cast<size_t>(bins)]);
      edges.push_back(e);
    }
    for (size_t i = 0; i < n; ++i) {
      std::uint64_t key = 0;
      for (int k = 0; k < h; ++k) key = key * 64 + static_cast<std::uint64_t>(Bin(k, code(i)[hash_dims[static_cast<size_t>(k)]]));
      hash[key].push_back(static_cast<std::uint32_t>(i));
    }
  }

  void Lookup(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, std::vector<std::uint32_t>& out) const {
    if (options.structure == IndexStructure::kdtree) {
      Search(0, size(), 0, lo, hi, out);
      return;
    }
    // Multi-probe: every bucket the box overlaps in the hashed dimensions (none is skipped).
    const int h = static_cast<int>(hash_dims.size());
    std::array<int, 4> b{}, e{}, cur{};
    for (int k = 0; k < h; ++k) {
      b[static_cast<size_t>(k)] = Bin(k, lo(hash_dims[static_cast<size_t>(k)]));
      e[static_cast<size_t>(k)] = Bin(k, hi(hash_dims[static_cast<size_t>(k)]));
    }
    cur = b;
    while (true) {
      std::uint64_t key = 0;
      for (int k = 0; k < h; ++k) key = key * 64 + static_cast<std::uint64_t>(cur[static_cast<size_t>(k)]);
      const auto it = hash.find(key);
      if (it != hash.end())
        for (std::uint32_t i : it->second)
          if (InBox(i, lo, hi)) out.push_back(i);
      int k = h - 1;
      while (k >= 0 && cur[static_cast<size_t>(k)] == e[static_cast<size_t>(k)]) {
        cur[static_cast<size_t>(k)] = b[static_cast<size_t>(k)];
        --k;
      }
      if (k < 0) break;
      ++cur[static_cast<size_t>(k)];
    }
  }
};

InvariantIndex::InvariantIndex(const IndexOptions& o) : impl_(std::make_unique<Impl>()) {
  CodeDimension(o.level);
  Groups({}, o.neighbours);  // validates neighbours
  CheckPositive(o.sigma, "sigma");
  impl_->options = o;
  impl_->dims = CodeDimension(o.level);
}
InvariantIndex::~InvariantIndex() = default;
InvariantIndex::InvariantIndex(InvariantIndex&&) noexcept = default;
InvariantIndex& InvariantIndex::operator=(InvariantIndex&&) noexcept = default;

const IndexOptions& InvariantIndex::options() const { return impl_->options; }
size_t InvariantIndex::num_models() const { return impl_->names.size(); }
size_t InvariantIndex::num_codes() const { return impl_->size(); }
bool InvariantIndex::built() const { return impl_->built; }
std::vector<std::string> InvariantIndex::model_names() const { return impl_->names; }
size_t InvariantIndex::memory_bytes() const {
  size_t b = impl_->codes.size() * sizeof(float) + impl_->entries.size() * sizeof(Entry) +
             impl_->points.size() * sizeof(Eigen::Vector2d);
  for (const auto& kv : impl_->hash) b += sizeof(kv) + kv.second.size() * sizeof(std::uint32_t);
  return b;
}

void InvariantIndex::AddModel(const std::string& name, const Vector2dList& pts) {
  STRATVIEW_CHECK(!impl_->built, "the index is built: models cannot be added any more");
  STRATVIEW_CHECK(!name.empty(), "a model needs a name");
  STRATVIEW_CHECK(std::find(impl_->names.begin(), impl_->names.end(), name) == impl_->names.end(),
                  "duplicate model name '" << name << "'");
  STRATVIEW_CHECK(pts.size() >= 5, "model '" << name << "' has " << pts.size() << " points; at least 5 are needed");
  for (const auto& p : pts) CheckFinite(p, "model point");
  impl_->names.push_back(name);
  impl_->first_point.push_back(impl_->points.size());
  impl_->num_points.push_back(pts.size());
  impl_->points.insert(impl_->points.end(), pts.begin(), pts.end());
}

void InvariantIndex::Build() {
  Impl& m = *impl_;
  STRATVIEW_CHECK(!m.built, "the index is already built");
  STRATVIEW_CHECK(!m.names.empty(), "the index has no models");
  std::vector<float> raw;
  std::vector<Entry> entries;
  std::vector<int> order;
  for (size_t mi = 0; mi < m.names.size(); ++mi) {
    const Vector2dList pts(m.points.begin() + static_cast<long>(m.first_point[mi]),
                           m.points.begin() + static_cast<long>(m.first_point[mi] + m.num_points[mi]));
    for (const auto& g : Groups(pts, m.options.neighbours)) {
      Vector2dList five;
      for (int i : g) five.push_back(pts[static_cast<size_t>(i)]);
      Eigen::VectorXd c;
      try {
        c = GroupCode(five, m.options.level, &order);
      } catch (const std::invalid_argument&) {
        continue;  // degenerate group (collinear points): no code
      }
      for (int d = 0; d < m.dims; ++d) raw.push_back(static_cast<float>(c(d)));
      Entry e{static_cast<std::uint32_t>(mi), {}};
      for (int k = 0; k < 5; ++k) e.p[static_cast<size_t>(k)] = static_cast<std::uint32_t>(g[static_cast<size_t>(order[static_cast<size_t>(k)])]);
      entries.push_back(e);
    }
  }
  STRATVIEW_CHECK(!entries.empty(), "no model gave a single non-degenerate group");
  std::vector<std::uint32_t> perm(entries.size());
  std::iota(perm.begin(), perm.end(), 0u);
  m.BuildTree(perm, 0, perm.size(), 0, raw);
  m.codes.resize(raw.size());
  m.entries.resize(entries.size());
  for (size_t i = 0; i < perm.size(); ++i) {
    std::copy_n(raw.begin() + static_cast<long>(perm[i]) * m.dims, m.dims, m.codes.begin() + static_cast<long>(i) * m.dims);
    m.entries[i] = entries[perm[i]];
  }
  // Hash bin widths: the tolerance box (±3σ) of a typical code, σ propagated at the index's noise
  // on a sample of groups.
  std::vector<double> s0, s1;
  for (size_t i = 0; i < m.entries.size() && s0.size() < 200; i += std::max<size_t>(1, m.entries.size() / 200)) {
    const Entry& e = m.entries[i];
    Vector2dList five;
    for (int k = 0; k < 5; ++k) five.push_back(m.points[m.first_point[e.model] + e.p[static_cast<size_t>(k)]]);
    try {
      const Uncertain u = GroupCodeWithCovariance(five, m.options.level, m.options.sigma);
      s0.push_back(std::sqrt(u.covariance(0, 0)));
      s1.push_back(std::sqrt(u.covariance(1, 1)));
    } catch (const std::invalid_argument&) {
    }
  }
  if (!s0.empty()) {
    std::nth_element(s0.begin(), s0.begin() + static_cast<long>(s0.size() / 2), s0.end());
    std::nth_element(s1.begin(), s1.begin() + static_cast<long>(s1.size() / 2), s1.end());
    m.bin_width = {std::max(1e-6, 6 * s0[s0.size() / 2]), std::max(1e-6, 6 * s1[s1.size() / 2])};
  }
  if (m.options.structure == IndexStructure::hash) m.BuildHash();
  m.built = true;
}

QueryResult InvariantIndex::Query(const Vector2dList& q, const QueryOptions& o) const {
  const Impl& m = *impl_;
  STRATVIEW_CHECK(m.built, "build() the index before querying it");
  STRATVIEW_CHECK(o.top_k > 0, "top_k must be positive");
  for (const auto& p : q) CheckFinite(p, "query point");
  QueryResult r;
  if (static_cast<int>(q.size()) < std::max(5, o.min_points)) {
    r.status = "too few query points (" + std::to_string(q.size()) + "; at least " +
               std::to_string(std::max(5, o.min_points)) + ")";
    return r;
  }
  // Codes of the query groups with their propagated tolerances.
  const Stratum level = m.options.level;
  struct Vote {
    std::uint32_t entry;
    std::array<int, 5> query;
    float distance;  // normalised code distance (in propagated σ's, RMS over dimensions)
  };
  std::unordered_map<std::uint32_t, std::vector<Vote>> votes;
  std::vector<std::uint32_t> hits;
  std::vector<int> order;
  const int qn = o.query_neighbours > 0 ? o.query_neighbours : m.options.neighbours;
  for (const auto& g : Groups(q, qn)) {
    Vector2dList five;
    for (int k = 0; k < 5; ++k) five.push_back(q[static_cast<size_t>(g[static_cast<size_t>(k)])]);
    Eigen::VectorXd c;
    Uncertain u;
    try {
      c = GroupCode(five, level, &order);
      u = GroupCodeWithCovariance(five, level, m.options.sigma);
    } catch (const std::invalid_argument&) {
      continue;
    }
    ++r.query_codes;
    const Eigen::VectorXd tol = o.tolerance_sigmas * u.covariance.diagonal().cwiseMax(0).cwiseSqrt() +
                                Eigen::VectorXd::Constant(c.size(), 1e-6);
    hits.clear();
    m.Lookup(c - tol, c + tol, hits);
    r.candidates += static_cast<long>(hits.size());
    std::array<int, 5> qo{};
    for (int k = 0; k < 5; ++k) qo[static_cast<size_t>(k)] = g[static_cast<size_t>(order[static_cast<size_t>(k)])];
    const Eigen::VectorXd sd = u.covariance.diagonal().cwiseMax(0).cwiseSqrt() + Eigen::VectorXd::Constant(c.size(), 1e-6);
    for (std::uint32_t h : hits) {
      double d2 = 0;
      for (int d = 0; d < m.dims; ++d) d2 += std::pow((m.code(h)[d] - c(d)) / sd(d), 2);
      votes[m.entries[h].model].push_back({h, qo, static_cast<float>(std::sqrt(d2 / m.dims))});
    }
  }
  if (r.query_codes == 0) {
    r.status = "no non-degenerate group in the query";
    return r;
  }
  // Verification of the most voted models.
  // Models ranked by weighted votes (a match at d σ weighs exp(−d²/2)); within a model the
  // hypotheses are tried closest code first.
  std::vector<std::pair<double, std::uint32_t>> ranked;
  for (auto& [model, v] : votes) {
    double w = 0;
    for (const auto& x : v) w += std::exp(-0.5 * static_cast<double>(x.distance) * x.distance);
    ranked.push_back({w, model});
    std::sort(v.begin(), v.end(), [](const Vote& a, const Vote& b) { return a.distance < b.distance; });
  }
  std::sort(ranked.rbegin(), ranked.rend());
  const size_t consider = std::min(ranked.size(), static_cast<size_t>(o.max_models > 0 ? o.max_models : std::max(4 * o.top_k, 64)));
  Eigen::Vector2d qmin = q[0], qmax = q[0];
  for (const auto& p : q) {
    qmin = qmin.cwiseMin(p);
    qmax = qmax.cwiseMax(p);
  }
  const double area = std::max(1e-12, (qmax - qmin).prod());
  const double radius = o.inlier_px > 0 ? o.inlier_px : 3 * m.options.sigma + 1.0;
  const double p0 = std::min(0.99, static_cast<double>(q.size()) * M_PI * radius * radius / area);
  const double p1 = std::max(p0 + 1e-6, o.detection_probability);
  // Uniform grid over the query points for inlier counting.
  const double cell = radius;
  std::unordered_map<std::uint64_t, std::vector<int>> grid;
  auto cell_key = [&](long x, long y) { return (static_cast<std::uint64_t>(x + (1l << 30)) << 32) ^ static_cast<std::uint64_t>(y + (1l << 30)); };
  for (size_t i = 0; i < q.size(); ++i)
    grid[cell_key(static_cast<long>(std::floor(q[i].x() / cell)), static_cast<long>(std::floor(q[i].y() / cell)))].push_back(static_cast<int>(i));
  auto nearest = [&](const Eigen::Vector2d& p) {
    const long cx = static_cast<long>(std::floor(p.x() / cell)), cy = static_cast<long>(std::floor(p.y() / cell));
    int best = -1;
    double bd = radius * radius;
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy) {
        const auto it = grid.find(cell_key(cx + dx, cy + dy));
        if (it == grid.end()) continue;
        for (int i : it->second) {
          const double d = (q[static_cast<size_t>(i)] - p).squaredNorm();
          if (d <= bd) {
            bd = d;
            best = i;
          }
        }
      }
    return best;
  };

  long hypotheses = 0;
  std::vector<RecognitionMatch> matches;
  for (size_t t = 0; t < consider; ++t) {
    const std::uint32_t model = ranked[t].second;
    const auto& v = votes.at(model);
    const Vector2dList mp(m.points.begin() + static_cast<long>(m.first_point[model]),
                          m.points.begin() + static_cast<long>(m.first_point[model] + m.num_points[model]));
    RecognitionMatch best;
    best.name = m.names[model];
    best.votes = static_cast<int>(v.size());
    best.model_points = static_cast<int>(mp.size());
    best.score = -std::numeric_limits<double>::infinity();
    double best_sse = std::numeric_limits<double>::infinity();
    // Score a hypothesis, then one least-squares refinement on its inliers.
    auto evaluate = [&](Eigen::Matrix3d T) {
      ++hypotheses;
      // Score, then one least-squares refinement on the inliers.
      for (int pass = 0; pass < 3; ++pass) {  // score, refine on the inliers, rescore, refine, rescore
        Vector3dList ia, ib;
        int n_visible = 0, k_in = 0;
        double sse = 0;
        std::vector<char> used(q.size(), 0);  // one-to-one: a query point supports one model point
        for (const auto& p : mp) {
          const Eigen::Vector3d y = T * p.homogeneous();
          if (!(std::abs(y(2)) > 1e-12)) continue;
          const Eigen::Vector2d z = y.hnormalized();
          if (z.x() < qmin.x() || z.y() < qmin.y() || z.x() > qmax.x() || z.y() > qmax.y()) continue;
          ++n_visible;
          const int j = nearest(z);
          if (j >= 0 && !used[static_cast<size_t>(j)]) {
            used[static_cast<size_t>(j)] = 1;
            ++k_in;
            sse += (q[static_cast<size_t>(j)] - z).squaredNorm();
            ia.push_back(p.homogeneous());
            ib.push_back(q[static_cast<size_t>(j)].homogeneous());
          }
        }
        // The five points the hypothesis was fitted to are inliers by construction: they are not
        // evidence, so they are left out of both counts.
        const int k_ev = std::max(0, k_in - 5), n_ev = std::max(k_ev, n_visible - 5);
        const double llr = k_ev * std::log(p1 / p0) + (n_ev - k_ev) * std::log((1 - p1) / (1 - p0));
        if (llr > best.score || (llr == best.score && sse < best_sse)) {  // ties: the smaller residual
          best_sse = sse;
          best.score = llr;
          best.transform = T;
          best.inliers = k_in;
        }
        if (pass < 2) {
          if (ia.size() < 6) break;
          try {
            T = EstimateTransform2D(ia, ib, level);
          } catch (const std::invalid_argument&) {
            break;
          }
        }
      }
    };
    // A hypothesis from correspondences (model point index, query point index).
    auto hypothesis = [&](const std::vector<std::pair<std::uint32_t, int>>& pairs) {
      Vector3dList a, b;
      for (const auto& [mi, qi] : pairs) {
        a.push_back(mp[mi].homogeneous());
        b.push_back(q[static_cast<size_t>(qi)].homogeneous());
      }
      Eigen::Matrix3d T;
      try {
        T = EstimateTransform2D(a, b, level);
      } catch (const std::invalid_argument&) {
        return;  // degenerate sample
      }
      evaluate(T);
    };
    for (size_t h = 0; h < std::min(v.size(), static_cast<size_t>(o.max_hypotheses_per_model)); ++h) {
      const Entry& e = m.entries[v[h].entry];
      std::vector<std::pair<std::uint32_t, int>> pairs;
      for (int k = 0; k < 5; ++k) pairs.push_back({e.p[static_cast<size_t>(k)], v[h].query[static_cast<size_t>(k)]});
      hypothesis(pairs);
    }
    // Correspondence voting: every matched group votes for its five point pairs; the pairs the
    // model's groups agree on are sampled (RANSAC, minimal sets of the level) — robust when the
    // codes alone are not discriminative (the projective code has 2 degrees of freedom).
    const size_t nq = q.size();
    std::vector<double> pair_votes(mp.size() * nq, 0.0);  // dense: model point × query point
    for (size_t h = 0; h < v.size(); ++h) {
      const auto& x = v[h];
      const double w = std::exp(-0.5 * static_cast<double>(x.distance) * x.distance);
      const Entry& e = m.entries[x.entry];
      for (int k = 0; k < 5; ++k)
        pair_votes[e.p[static_cast<size_t>(k)] * nq + static_cast<size_t>(x.query[static_cast<size_t>(k)])] += w;
    }
    std::vector<std::pair<double, std::pair<std::uint32_t, int>>> pv;
    for (size_t i = 0; i < pair_votes.size(); ++i)
      if (pair_votes[i] > 0)
        pv.push_back({pair_votes[i], {static_cast<std::uint32_t>(i / nq), static_cast<int>(i % nq)}});
    std::sort(pv.rbegin(), pv.rend());
    std::vector<std::pair<std::uint32_t, int>> top;
    std::set<std::uint32_t> seen_m;
    std::set<int> seen_q;
    for (const auto& [w, key] : pv) {
      if (top.size() >= 30) break;
      if (seen_m.count(key.first) || seen_q.count(key.second)) continue;
      seen_m.insert(key.first);
      seen_q.insert(key.second);
      top.push_back(key);
    }
    const int minimal = level == Stratum::projective ? 4 : level == Stratum::affine ? 3 : 2;
    if (static_cast<int>(top.size()) >= minimal + 1) {
      std::mt19937 sampler(static_cast<unsigned>(model) * 2654435761u + 7u);
      for (int it = 0; it < o.max_hypotheses_per_model; ++it) {
        std::vector<int> pick;
        while (static_cast<int>(pick.size()) < minimal) {
          const int c = static_cast<int>(sampler() % top.size());
          if (std::find(pick.begin(), pick.end(), c) == pick.end()) pick.push_back(c);
        }
        std::vector<std::pair<std::uint32_t, int>> pairs;
        for (int c : pick) pairs.push_back(top[static_cast<size_t>(c)]);
        hypothesis(pairs);
      }
    }
    if (std::isfinite(best.score)) matches.push_back(best);
  }
  const double threshold = o.accept_log_lr + std::log(std::max<long>(1, hypotheses));
  for (auto& mt : matches) mt.accepted = mt.score > threshold;
  std::sort(matches.begin(), matches.end(), [](const auto& x, const auto& y) { return x.score > y.score; });
  if (matches.size() > static_cast<size_t>(o.top_k)) matches.resize(static_cast<size_t>(o.top_k));
  r.matches = matches;
  r.status = "ok";
  return r;
}

std::vector<std::uint32_t> InvariantIndex::Candidates(const Eigen::VectorXd& code, const Eigen::VectorXd& tol) const {
  const Impl& m = *impl_;
  STRATVIEW_CHECK(m.built, "build() the index before looking codes up");
  STRATVIEW_CHECK(code.size() == m.dims && tol.size() == m.dims, "code and tolerance must have " << m.dims << " entries");
  std::vector<std::uint32_t> out;
  m.Lookup(code - tol, code + tol, out);
  return out;
}

Eigen::VectorXd InvariantIndex::StoredCode(size_t i) const {
  const Impl& m = *impl_;
  STRATVIEW_CHECK(i < m.size(), "code index " << i << " out of range");
  Eigen::VectorXd c(m.dims);
  for (int d = 0; d < m.dims; ++d) c(d) = m.code(i)[d];
  return c;
}

// ---------------------------------------------------------------- file

namespace {

class Writer {
 public:
  template <typename T>
  void Put(const T& v) {
    const char* p = reinterpret_cast<const char*>(&v);
    s_.append(p, sizeof(T));
  }
  void Bytes(const char* p, size_t n) { s_.append(p, n); }
  void Align() {
    while (s_.size() % 8) s_.push_back('\0');
  }
  std::string& str() { return s_; }

 private:
  std::string s_;
};

class Reader {
 public:
  Reader(const std::string& s, std::string path) : s_(s), path_(std::move(path)) {}
  template <typename T>
  T Get(const char* what) {
    Need(sizeof(T), what);
    T v;
    std::memcpy(&v, s_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  const char* Take(size_t n, const char* what) {
    Need(n, what);
    const char* p = s_.data() + at_;
    at_ += n;
    return p;
  }
  void Align() { at_ = (at_ + 7) / 8 * 8; }
  void Need(size_t n, const char* what) const {
    STRATVIEW_CHECK(n <= s_.size() && at_ <= s_.size() - n,
                    path_ << ": truncated index file (reading " << what << " at byte " << at_ << ")");
  }
  size_t at() const { return at_; }

 private:
  const std::string& s_;
  std::string path_;
  size_t at_ = 0;
};

}  // namespace

void InvariantIndex::Save(const std::string& path) const {
  const Impl& m = *impl_;
  STRATVIEW_CHECK(m.built, "build() the index before saving it");
  Writer w;
  w.Bytes(kMagic, 8);
  w.Put<std::uint32_t>(kVersion);
  w.Put<std::uint32_t>(0);  // kind: plane
  w.Put<std::uint32_t>(static_cast<std::uint32_t>(m.options.level));
  w.Put<std::uint32_t>(static_cast<std::uint32_t>(m.dims));
  w.Put<std::uint32_t>(static_cast<std::uint32_t>(m.options.neighbours));
  w.Put<std::uint32_t>(static_cast<std::uint32_t>(m.options.structure));
  w.Put<std::uint64_t>(m.names.size());
  w.Put<std::uint64_t>(m.entries.size());
  w.Put<std::uint64_t>(m.points.size());
  w.Put<double>(m.options.sigma);
  w.Put<double>(m.bin_width[0]);
  w.Put<double>(m.bin_width[1]);
  std::string names;
  for (size_t i = 0; i < m.names.size(); ++i) {
    w.Put<std::uint64_t>(m.first_point[i]);
    w.Put<std::uint64_t>(m.num_points[i]);
    w.Put<std::uint64_t>(names.size());
    w.Put<std::uint64_t>(m.names[i].size());
    names += m.names[i];
  }
  for (const auto& p : m.points) {
    w.Put<double>(p.x());
    w.Put<double>(p.y());
  }
  w.Put<std::uint64_t>(names.size());
  w.Bytes(names.data(), names.size());
  w.Align();
  w.Bytes(reinterpret_cast<const char*>(m.codes.data()), m.codes.size() * sizeof(float));
  w.Align();
  for (const auto& e : m.entries) {
    w.Put<std::uint32_t>(e.model);
    for (auto p : e.p) w.Put<std::uint32_t>(p);
  }
  w.Align();
  const std::uint64_t sum = Fnv1a(w.str().data(), w.str().size());
  w.Put<std::uint64_t>(sum);
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  STRATVIEW_CHECK(f.good(), "cannot write " << path);
  f.write(w.str().data(), static_cast<std::streamsize>(w.str().size()));
  STRATVIEW_CHECK(f.good(), "failed writing " << path);
}

InvariantIndex InvariantIndex::Load(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  STRATVIEW_CHECK(f.good(), "cannot open index file " << path);
  const std::string s((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  STRATVIEW_CHECK(s.size() >= 16, path << ": not a stratview index (too short)");
  STRATVIEW_CHECK(std::memcmp(s.data(), kMagic, 8) == 0, path << ": not a stratview index (bad magic)");
  std::uint64_t stored;
  std::memcpy(&stored, s.data() + s.size() - 8, 8);
  Reader r(s, path);
  r.Take(8, "magic");
  const auto version = r.Get<std::uint32_t>("version");
  STRATVIEW_CHECK(version == kVersion, path << ": index format version " << version << ", this library reads "
                                            << kVersion);
  STRATVIEW_CHECK(Fnv1a(s.data(), s.size() - 8) == stored, path << ": checksum mismatch (corrupted index file)");
  const auto kind = r.Get<std::uint32_t>("kind");
  STRATVIEW_CHECK(kind == 0, path << ": unknown index kind " << kind);
  IndexOptions o;
  const auto level = r.Get<std::uint32_t>("level");
  STRATVIEW_CHECK(level <= 2, path << ": bad level " << level);
  o.level = static_cast<Stratum>(level);
  const auto dims = r.Get<std::uint32_t>("dims");
  STRATVIEW_CHECK(static_cast<int>(dims) == CodeDimension(o.level), path << ": code dimension mismatch");
  o.neighbours = static_cast<int>(r.Get<std::uint32_t>("neighbours"));
  const auto structure = r.Get<std::uint32_t>("structure");
  STRATVIEW_CHECK(structure <= 1, path << ": bad structure " << structure);
  o.structure = static_cast<IndexStructure>(structure);
  const auto n_models = r.Get<std::uint64_t>("models"), n_codes = r.Get<std::uint64_t>("codes"),
             n_points = r.Get<std::uint64_t>("points");
  o.sigma = r.Get<double>("sigma");
  InvariantIndex idx(o);
  Impl& m = *idx.impl_;
  m.bin_width = {r.Get<double>("bin width"), r.Get<double>("bin width")};
  STRATVIEW_CHECK(m.bin_width[0] > 0 && m.bin_width[1] > 0, path << ": bad bin widths");
  // Every count is checked against the bytes that remain before anything is allocated.
  STRATVIEW_CHECK(n_models <= s.size() / 32, path << ": model count exceeds the file size");
  std::vector<std::pair<std::uint64_t, std::uint64_t>> name_ref;
  for (std::uint64_t i = 0; i < n_models; ++i) {
    m.first_point.push_back(r.Get<std::uint64_t>("model table"));
    m.num_points.push_back(r.Get<std::uint64_t>("model table"));
    name_ref.push_back({r.Get<std::uint64_t>("model table"), r.Get<std::uint64_t>("model table")});
    STRATVIEW_CHECK(m.first_point.back() <= n_points && m.num_points.back() <= n_points - m.first_point.back(),
                    path << ": model " << i << " points out of range");
  }
  STRATVIEW_CHECK(n_points <= s.size() / 16, path << ": point count exceeds the file size");
  m.points.resize(n_points);
  for (auto& p : m.points) {
    p.x() = r.Get<double>("points");
    p.y() = r.Get<double>("points");
  }
  const auto names_len = r.Get<std::uint64_t>("names");
  const char* names = r.Take(names_len, "names");
  for (const auto& [off, len] : name_ref) {
    STRATVIEW_CHECK(off <= names_len && len <= names_len - off, path << ": model name out of range");
    m.names.emplace_back(names + off, len);
  }
  r.Align();
  STRATVIEW_CHECK(n_codes <= s.size() / (dims * sizeof(float)), path << ": code count exceeds the file size");
  const char* codes = r.Take(n_codes * dims * sizeof(float), "codes");
  m.codes.resize(n_codes * dims);
  if (!m.codes.empty()) std::memcpy(m.codes.data(), codes, m.codes.size() * sizeof(float));
  r.Align();
  STRATVIEW_CHECK(n_codes <= s.size() / 24, path << ": entry count exceeds the file size");
  m.entries.resize(n_codes);
  for (auto& e : m.entries) {
    e.model = r.Get<std::uint32_t>("entries");
    STRATVIEW_CHECK(e.model < n_models, path << ": entry model out of range");
    for (auto& p : e.p) {
      p = r.Get<std::uint32_t>("entries");
      STRATVIEW_CHECK(p < m.num_points[e.model], path << ": entry point out of range");
    }
  }
  r.Align();
  STRATVIEW_CHECK(r.at() == s.size() - 8, path << ": trailing bytes before the checksum");
  STRATVIEW_CHECK(!m.entries.empty(), path << ": the index holds no codes");
  if (o.structure == IndexStructure::hash) m.BuildHash();
  m.built = true;
  return idx;
}

}  // namespace stratview
