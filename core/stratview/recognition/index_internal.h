// Internal (not installed): what the translation units of the invariant index share —
// index_codes.cc (group codes, their gradients and tolerance boxes), index.cc (build, plane
// queries, raw look-ups), index_space_query.cc (space queries), index_file.cc (the file format) —
// and the index's implementation, InvariantIndex::Impl: the look-up structures (a packed box
// tree of fan-out 8 with 16-bit boxes, or a hash over quantile bins) and the query machinery shared
// by plane and space queries (casting votes, ranking models, hypotheses, acceptance).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>
#include <numeric>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include "stratview/base/check.h"
#include "stratview/invariants/uncertainty.h"
#include "stratview/recognition/index.h"
#include "stratview/recognition/index_memory.h"

namespace stratview {
namespace index_internal {

constexpr char kMagic[8] = {'S', 'V', 'I', 'N', 'D', 'E', 'X', '\0'};
// 3: the packed box tree's order (Impl::Arrange); 2: an implicit binary k-d tree, widest-dimension
// splits, leaves of 16; 1: cyclic splits, leaves of 8 (1 and 2 are reordered at load).
constexpr std::uint32_t kVersion = 3;
constexpr int kLeaf = 4;
constexpr size_t kFanout = 8;
constexpr int kMaxGroup = 6;
constexpr int kMaxDims = 30;  // the largest CodeDimension (plane, six points, projective)

struct Entry {
  std::uint32_t model;
  std::array<std::uint32_t, kMaxGroup> p;  // model point indices in canonical order (first G used)
};

// Points per group and grouping neighbourhood of an index (0 in the options: the defaults).
int GroupSize(IndexKind k, Stratum level, int group);
int DefaultNeighbours(IndexKind k, int group);
std::uint64_t Fnv1a(const char* data, size_t n);

// Every point with each (G − 1)-subset of its k nearest neighbours, lexicographic.
template <int G, typename Point>
std::vector<std::array<int, G>> NearestGroups(const std::vector<Point>& pts, int neighbours) {
  const int n = static_cast<int>(pts.size());
  std::vector<std::array<int, G>> groups;
  if (n < G) return groups;
  const int k = std::min(neighbours, n - 1);
  std::vector<std::pair<double, int>> d(static_cast<size_t>(n));
  std::array<int, G - 1> c{};
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j)
      d[static_cast<size_t>(j)] = {
          j == i ? std::numeric_limits<double>::infinity()
                 : (pts[static_cast<size_t>(j)] - pts[static_cast<size_t>(i)]).squaredNorm(),
          j};
    std::partial_sort(d.begin(), d.begin() + k, d.end());
    std::iota(c.begin(), c.end(), 0);
    while (true) {
      std::array<int, G> g{};
      g[0] = i;
      for (int t = 0; t < G - 1; ++t)
        g[static_cast<size_t>(t + 1)] = d[static_cast<size_t>(c[static_cast<size_t>(t)])].second;
      groups.push_back(g);
      int t = G - 2;
      while (t >= 0 && c[static_cast<size_t>(t)] == k - (G - 1) + t) --t;
      if (t < 0) break;
      ++c[static_cast<size_t>(t)];
      for (int u = t + 1; u < G - 1; ++u)
        c[static_cast<size_t>(u)] = c[static_cast<size_t>(u - 1)] + 1;
    }
  }
  return groups;
}

// Space indexes of local affine codes (projective level) hold two kinds of code in one space of
// kSpaceLocalDims values: a group flat to kFlatGroup of its extent (its third principal axis /
// its first) by the 20 area shares of its points in their plane — their image in a view is a
// homography of them, affine over the group —, any other by its 15 sorted tetrahedron volume
// shares followed by 5 values kSpaceCodeTag, outside the shares' [0, 1], so that a box of one
// kind never holds a code of the other.
constexpr int kSpaceLocalDims = 20;
constexpr double kSpaceCodeTag = 2.0;
constexpr double kFlatGroup = 0.05;
// A six-point group's coordinates in its best-fitting plane (an orthonormal basis of its first
// two principal axes), when it is flat: its third singular value below `flat` times its first
// and its second above 1e-9 times it (not collinear); none otherwise.
std::optional<Vector2dList> FlatGroupPlane(const Vector3dList& six, double flat);
// A space affine code (15 values) or its box in the space of local affine codes (tagged).
Eigen::VectorXd TaggedSpaceCode(const Eigen::VectorXd& code15);
CodeBox TaggedSpaceBox(const CodeBox& box15);
// A plane group's tolerance σ for local affine codes: √(σ² + (ρ r)²), r the group's largest
// distance from its first point (a view is affine over the group up to ≈ ρ r).
double LocalAffineSigma(const Vector2dList& group, double sigma, double rho);
// Affine normalisation of 3D points: centroid to the origin, second moments to the identity.
Vector3dList Whitened(const Vector3dList& p);
// A matched group's labelling corrected by an affinity (local affine codes): the query points of
// `pairs` (model point index, query point index) transposed, greedily and best first, while that
// lowers the residual of the least-squares affinity model → query over the group.
void AffineRelabel(const Vector2dList& model, const Vector2dList& query,
                   std::vector<std::pair<std::uint32_t, int>>& pairs);
void AffineRelabel(const Vector3dList& model, const Vector3dList& query,
                   std::vector<std::pair<std::uint32_t, int>>& pairs);
// The values a space code sorts, in the points' order, and the canonical labelling (order); none
// for a degenerate group.
std::optional<std::vector<double>> TrySpaceValues(const Vector4dList& X, Stratum level,
                                                  std::vector<int>* order);
Eigen::VectorXd AsVector(const std::vector<double>& v);
// The box of the sorted code from the values' intervals x_i ± k σ_i.
CodeBox SortedBox(const Uncertain& raw, double sigmas);
// The values a plane code of five or six points sorts, in the points' order, and the canonical
// labelling (the points by their share of the values); none for a degenerate group.
std::optional<std::vector<double>> TryPlaneValues(const Vector2dList& f, Stratum level,
                                                  std::vector<int>* order);
// The code of a plane group of five or six points, or of a space group of six, and its
// labelling (InvariantIndex::GroupCode); none for a degenerate group.
std::optional<Eigen::VectorXd> TryGroupCode(const Vector2dList& f, Stratum level,
                                            std::vector<int>* order);
std::optional<Eigen::VectorXd> TryGroupCode(const Vector3dList& f, Stratum level,
                                            std::vector<int>* order);
// The code box of five or six plane points with isotropic noise σ (and their labelling); none for
// a degenerate group.
std::optional<CodeBox> TryPlaneBox(const Vector2dList& f, Stratum level, double sigma,
                                   double sigmas, std::vector<int>* order);

// Uniform grid over 2D points for nearest-neighbour look-ups within a radius: dense cells (side
// the radius, or more beyond kMaxCells) over the points' extent, each cell's points contiguous.
// Probed once per mapped model point (a hash map of cells took ≈ 30 % of an affine query).
class PointGrid {
 public:
  static constexpr double kMaxCells = 1 << 22;
  PointGrid(const Vector2dList& p, double radius) : p_(p), r_(radius) {
    for (size_t i = 0; i < p.size(); ++i) {
      if (!std::isfinite(p[i].x()) || !std::isfinite(p[i].y())) continue;
      if (n_ == 0) lo_ = hi_ = p[i];
      lo_ = lo_.cwiseMin(p[i]);
      hi_ = hi_.cwiseMax(p[i]);
      ++n_;
    }
    if (n_ == 0) return;
    const Eigen::Vector2d span = hi_ - lo_;
    cell_ = std::max(r_, std::sqrt(std::max(span.x(), r_) * std::max(span.y(), r_) / kMaxCells));
    nx_ = static_cast<long>(span.x() / cell_) + 1;
    ny_ = static_cast<long>(span.y() / cell_) + 1;
    start_.assign(static_cast<size_t>(nx_ * ny_ + 1), 0);
    std::vector<long> cell_of(p.size(), -1);
    for (size_t i = 0; i < p.size(); ++i) {
      if (!std::isfinite(p[i].x()) || !std::isfinite(p[i].y())) continue;
      cell_of[i] = CellX(p[i].x()) + nx_ * CellY(p[i].y());
      ++start_[static_cast<size_t>(cell_of[i]) + 1];
    }
    for (size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    index_.resize(n_);
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (size_t i = 0; i < p.size(); ++i)  // in index order within a cell
      if (cell_of[i] >= 0)
        index_[static_cast<size_t>(fill[static_cast<size_t>(cell_of[i])]++)] = static_cast<int>(i);
  }
  int Nearest(const Eigen::Vector2d& z) const {
    int best = -1;
    if (n_ == 0 || !(z.x() >= lo_.x() - cell_ && z.x() <= hi_.x() + cell_ &&
                     z.y() >= lo_.y() - cell_ && z.y() <= hi_.y() + cell_))
      return best;
    const long cx = static_cast<long>(std::floor((z.x() - lo_.x()) / cell_)),
               cy = static_cast<long>(std::floor((z.y() - lo_.y()) / cell_));
    double bd = r_ * r_;
    for (long x = std::max(0l, cx - 1); x <= std::min(nx_ - 1, cx + 1); ++x)
      for (long y = std::max(0l, cy - 1); y <= std::min(ny_ - 1, cy + 1); ++y) {
        const size_t c = static_cast<size_t>(x + nx_ * y);
        for (int k = start_[c]; k < start_[c + 1]; ++k) {
          const int i = index_[static_cast<size_t>(k)];
          const double d = (p_[static_cast<size_t>(i)] - z).squaredNorm();
          if (d <= bd) {
            bd = d;
            best = i;
          }
        }
      }
    return best;
  }
  bool Inside(const Eigen::Vector2d& z) const {
    return n_ > 0 && z.x() >= lo_.x() && z.y() >= lo_.y() && z.x() <= hi_.x() && z.y() <= hi_.y();
  }
  // Chance that a random point of the extent lies within r of one of the points.
  double Density() const {
    const double area = std::max(1e-12, (hi_ - lo_).prod());
    return std::min(0.99, static_cast<double>(n_) * M_PI * r_ * r_ / area);
  }
  const Eigen::Vector2d& lo() const { return lo_; }
  const Eigen::Vector2d& hi() const { return hi_; }

 private:
  long CellX(double x) const { return std::min(nx_ - 1, static_cast<long>((x - lo_.x()) / cell_)); }
  long CellY(double y) const { return std::min(ny_ - 1, static_cast<long>((y - lo_.y()) / cell_)); }
  const Vector2dList& p_;
  double r_;
  size_t n_ = 0;
  Eigen::Vector2d lo_ = Eigen::Vector2d::Zero(), hi_ = Eigen::Vector2d::Zero();
  double cell_ = 1.0;
  long nx_ = 0, ny_ = 0;
  std::vector<int> start_, index_;
};

// log of the likelihood ratio of k_in inliers among n_visible model points (p1: inlier
// probability of a present model, p0: of a random point), the `fitted` ones left out.
double LogLikelihoodRatio(int k_in, int n_visible, int fitted, double p1, double p0);

}  // namespace index_internal

struct InvariantIndex::Impl {
  IndexOptions options;
  bool built = false;
  int pdim = 2, gsize = 5;
  Stratum code_level = Stratum::projective;  // the level of the codes (local_affine: affine)
  std::vector<std::string> names;
  std::vector<std::uint64_t> first_point, num_points;
  std::vector<double> coords;  // points, pdim per point
  int dims = 0;
  index_internal::LargeVector<float> codes;    // n × dims, in the packed tree's order
  std::vector<index_internal::Entry> entries;  // same order
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> hash;

  size_t size() const { return entries.size(); }
  size_t num_points_total() const { return coords.size() / static_cast<size_t>(pdim); }
  const float* code(size_t i) const { return codes.data() + i * static_cast<size_t>(dims); }
  Vector2dList Plane(size_t mi) const {
    Vector2dList p;
    for (size_t i = first_point[mi]; i < first_point[mi] + num_points[mi]; ++i)
      p.emplace_back(coords[2 * i], coords[2 * i + 1]);
    return p;
  }
  Vector3dList Space(size_t mi) const {
    Vector3dList p;
    for (size_t i = first_point[mi]; i < first_point[mi] + num_points[mi]; ++i)
      p.emplace_back(coords[3 * i], coords[3 * i + 1], coords[3 * i + 2]);
    return p;
  }

  // Packed box tree over the codes in stored order (format 3): leaves are the consecutive runs
  // of kLeaf codes, and each node of level ℓ + 1 the consecutive run of kFanout nodes of level
  // ℓ — no pointers, no split values. The stored order makes those runs compact: Arrange
  // partitions every run into its children's runs by median splits on the widest dimension
  // (k-d style, at multiples of the children's capacity). Each level's boxes are stored in
  // groups of kFanout siblings, dimension-major (lo of dimension 0 for the 8 siblings, then
  // dimension 1, …, then the hi values), quantised outward to 16 bits of the index's extent: one
  // 16-bit compare per dimension tests all eight siblings (SSE2), and a visit reads one
  // contiguous block. Formats 1 and 2 (an implicit binary k-d tree with a median code per node)
  // are reordered at load. Measured at 10⁷ similarity codes: the binary tree's look-up visited
  // 284 nodes (235 met, 77 straddled medians, 29 leaves) — a cache line each, scattered.
  std::vector<float> extent;  // per dimension, of all codes (1 where they are all equal)
  std::vector<float> origin;  // per dimension, the least code
  // boxes[ℓ]: the boxes of level ℓ's nodes (level 0: the leaves), group g (nodes g·kFanout …)
  // at offset g · GroupStride(); level boxes.size() is the root's (its box is not stored: the
  // search starts at its children, group 0 of the top stored level).
  std::vector<index_internal::LargeVector<std::uint16_t>> boxes;
  std::vector<size_t> level_nodes;  // nodes per level
  size_t GroupStride() const { return 2 * static_cast<size_t>(dims) * index_internal::kFanout; }
  size_t BoxBytes() const {
    size_t b = 0;
    for (const auto& v : boxes) b += v.size() * sizeof(std::uint16_t);
    return b;
  }
  double Quantised(double x, int d) const {
    return std::clamp(
        (x - origin[static_cast<size_t>(d)]) / extent[static_cast<size_t>(d)] * 65535.0, 0.0,
        65535.0);
  }
  void MakeExtent(const float* c, size_t n) {
    extent.assign(static_cast<size_t>(dims), 1.0f);
    origin.assign(static_cast<size_t>(dims), 0.0f);
    for (int d = 0; d < dims; ++d) {
      float lo = std::numeric_limits<float>::infinity(), hi = -lo;
      for (size_t i = 0; i < n; ++i) {
        lo = std::min(lo, c[i * static_cast<size_t>(dims) + static_cast<size_t>(d)]);
        hi = std::max(hi, c[i * static_cast<size_t>(dims) + static_cast<size_t>(d)]);
      }
      if (hi > lo) extent[static_cast<size_t>(d)] = hi - lo;
      if (n > 0) origin[static_cast<size_t>(d)] = lo;
    }
  }
  // The capacity (codes) of the root: the least kLeaf · kFanoutʰ ≥ n.
  static size_t RootCapacity(size_t n) {
    size_t cap = index_internal::kLeaf;
    while (cap < n) cap *= index_internal::kFanout;
    return cap;
  }
  // The stored order: perm[a, b) (indices into raw, dims per code) arranged as a node of
  // capacity `cap` — its children's runs of cap / kFanout codes, each arranged in turn.
  void Arrange(std::vector<std::uint32_t>& perm, size_t a, size_t b, size_t cap,
               const index_internal::LargeVector<float>& raw) const {
    if (b - a <= static_cast<size_t>(index_internal::kLeaf)) return;
    const size_t child = cap / index_internal::kFanout;
    SplitRuns(perm, a, b, child, raw);
  }
  void SplitRuns(std::vector<std::uint32_t>& perm, size_t a, size_t b, size_t child,
                 const index_internal::LargeVector<float>& raw) const {
    const size_t runs = (b - a + child - 1) / child;
    if (runs <= 1) return Arrange(perm, a, b, child, raw);
    const size_t D = static_cast<size_t>(dims);
    std::vector<float> bl(D, std::numeric_limits<float>::infinity()),
        bh(D, -std::numeric_limits<float>::infinity());
    for (size_t i = a; i < b; ++i)
      for (size_t d = 0; d < D; ++d) {
        const float v = raw[perm[i] * D + d];
        bl[d] = std::min(bl[d], v);
        bh[d] = std::max(bh[d], v);
      }
    int dim = 0;
    float w = -1;
    for (size_t d = 0; d < D; ++d) {
      const float x = (bh[d] - bl[d]) / extent[d];
      if (x > w) w = x, dim = static_cast<int>(d);
    }
    const size_t mid = a + runs / 2 * child;
    std::nth_element(perm.begin() + static_cast<long>(a), perm.begin() + static_cast<long>(mid),
                     perm.begin() + static_cast<long>(b), [&](std::uint32_t x, std::uint32_t y) {
                       return raw[x * D + static_cast<size_t>(dim)] <
                              raw[y * D + static_cast<size_t>(dim)];
                     });
    SplitRuns(perm, a, mid, child, raw);
    SplitRuns(perm, mid, b, child, raw);
  }
  // codes and entries put in the stored order (Arrange) from any order.
  void Order() {
    std::vector<std::uint32_t> perm(size());
    std::iota(perm.begin(), perm.end(), 0u);
    MakeExtent(codes.data(), size());
    Arrange(perm, 0, size(), RootCapacity(size()), codes);
    index_internal::LargeVector<float> c(codes.size());
    std::vector<index_internal::Entry> e(entries.size());
    const size_t D = static_cast<size_t>(dims);
    for (size_t i = 0; i < perm.size(); ++i) {
      std::copy_n(codes.begin() + static_cast<long>(perm[i] * D), D,
                  c.begin() + static_cast<long>(i * D));
      e[i] = entries[perm[i]];
    }
    codes = std::move(c);
    entries = std::move(e);
  }
  // The boxes of every level from the stored codes (after build and load).
  void BuildBounds() {
    MakeExtent(codes.data(), size());
    const size_t D = static_cast<size_t>(dims), F = index_internal::kFanout;
    boxes.clear();
    level_nodes.clear();
    // Exact float boxes of the current level's nodes, lo[D] hi[D] each.
    std::vector<float> cur;
    size_t nodes = (size() + index_internal::kLeaf - 1) / index_internal::kLeaf;
    cur.assign(2 * D * nodes, 0.0f);
    for (size_t j = 0; j < nodes; ++j) {
      float* lo = cur.data() + 2 * D * j;
      std::fill(lo, lo + D, std::numeric_limits<float>::infinity());
      std::fill(lo + D, lo + 2 * D, -std::numeric_limits<float>::infinity());
      const size_t end = std::min(size(), (j + 1) * index_internal::kLeaf);
      for (size_t i = j * index_internal::kLeaf; i < end; ++i)
        for (size_t d = 0; d < D; ++d) {
          lo[d] = std::min(lo[d], code(i)[d]);
          lo[D + d] = std::max(lo[D + d], code(i)[d]);
        }
    }
    while (true) {
      level_nodes.push_back(nodes);
      if (nodes == 1) break;  // the root: no box stored
      const size_t groups = (nodes + F - 1) / F;
      index_internal::LargeVector<std::uint16_t> q(groups * GroupStride());
      std::vector<float> up(2 * D * groups);
      for (size_t g = 0; g < groups; ++g) {
        std::uint16_t* rec = q.data() + g * GroupStride();
        float* ulo = up.data() + 2 * D * g;
        std::fill(ulo, ulo + D, std::numeric_limits<float>::infinity());
        std::fill(ulo + D, ulo + 2 * D, -std::numeric_limits<float>::infinity());
        for (size_t k = 0; k < F; ++k) {
          const size_t j = g * F + k;
          for (size_t d = 0; d < D; ++d) {
            // A missing sibling of a level's last group: lo 65535 > hi 0, which prunes it for
            // every query box but one spanning the whole extent (Search stops at level_nodes).
            std::uint16_t l = 65535, h = 0;
            if (j < nodes) {
              const float lo = cur[2 * D * j + d], hi = cur[2 * D * j + D + d];
              l = static_cast<std::uint16_t>(std::floor(Quantised(lo, static_cast<int>(d))));
              h = static_cast<std::uint16_t>(std::ceil(Quantised(hi, static_cast<int>(d))));
              ulo[d] = std::min(ulo[d], lo);
              ulo[D + d] = std::max(ulo[D + d], hi);
            }
            rec[d * F + k] = l;
            rec[(D + d) * F + k] = h;
          }
        }
      }
      boxes.push_back(std::move(q));
      cur = std::move(up);
      nodes = groups;
    }
  }

  // A double box as the float box holding exactly the same float codes: x ≥ lo ⟺ x ≥ (the
  // least float ≥ lo), x ≤ hi ⟺ x ≤ (the greatest float ≤ hi).
  struct FloatBox {
    std::array<float, index_internal::kMaxDims> lo, hi;
    std::array<std::uint16_t, index_internal::kMaxDims> qlo,
        qhi;  // the box quantised outward like the node boxes
  };
  FloatBox ToFloat(const double* lo, const double* hi) const {
    FloatBox b;
    constexpr float inf = std::numeric_limits<float>::infinity();
    for (int d = 0; d < dims; ++d) {
      float l = static_cast<float>(lo[d]), h = static_cast<float>(hi[d]);
      if (static_cast<double>(l) < lo[d]) l = std::nextafter(l, inf);
      if (static_cast<double>(h) > hi[d]) h = std::nextafter(h, -inf);
      b.lo[static_cast<size_t>(d)] = l;
      b.hi[static_cast<size_t>(d)] = h;
      b.qlo[static_cast<size_t>(d)] = static_cast<std::uint16_t>(std::floor(Quantised(lo[d], d)));
      b.qhi[static_cast<size_t>(d)] = static_cast<std::uint16_t>(std::ceil(Quantised(hi[d], d)));
    }
    return b;
  }
  // Which of a group's eight siblings meet the query box: bit k for sibling k. With SSE2 (every
  // x86-64) one compare pair per dimension tests all eight (unsigned order as signed order after
  // flipping the top bit); a scalar loop on other targets.
  unsigned MeetMask(const std::uint16_t* rec, const FloatBox& b) const {
    const size_t D = static_cast<size_t>(dims), F = index_internal::kFanout;
#if defined(__SSE2__)
    static_assert(index_internal::kFanout == 8, "eight 16-bit lanes");
    const __m128i flip = _mm_set1_epi16(static_cast<short>(0x8000));
    __m128i bad = _mm_setzero_si128();
    for (size_t d = 0; d < D; ++d) {
      const __m128i l =
          _mm_xor_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(rec + d * F)), flip);
      const __m128i h =
          _mm_xor_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(rec + (D + d) * F)), flip);
      const __m128i ql = _mm_set1_epi16(static_cast<short>(b.qlo[d] ^ 0x8000u));
      const __m128i qh = _mm_set1_epi16(static_cast<short>(b.qhi[d] ^ 0x8000u));
      bad = _mm_or_si128(bad, _mm_or_si128(_mm_cmpgt_epi16(ql, h), _mm_cmpgt_epi16(l, qh)));
    }
    // One bit per 16-bit lane: the even bytes of the byte mask.
    const unsigned m = static_cast<unsigned>(_mm_movemask_epi8(_mm_packs_epi16(bad, bad))) & 0xffu;
    return ~m & 0xffu;
#else
    unsigned m = 0;
    for (size_t k = 0; k < F; ++k) {
      bool meets = true;
      for (size_t d = 0; d < D && meets; ++d)
        meets = rec[(D + d) * F + k] >= b.qlo[d] && rec[d * F + k] <= b.qhi[d];
      m |= meets ? 1u << k : 0u;
    }
    return m;
#endif
  }
  // Whether code i lies in the box (SSE2: four dimensions per compare).
  bool InBox(size_t i, const FloatBox& b) const {
    const float* c = code(i);
#if defined(__SSE2__)
    __m128 bad = _mm_setzero_ps();
    auto block = [&](int d) {
      const __m128 x = _mm_loadu_ps(c + d);
      bad = _mm_or_ps(bad, _mm_or_ps(_mm_cmplt_ps(x, _mm_loadu_ps(b.lo.data() + d)),
                                     _mm_cmpgt_ps(x, _mm_loadu_ps(b.hi.data() + d))));
    };
    int d = 0;
    for (; d + 4 <= dims; d += 4) block(d);
    if (d < dims) block(dims - 4);
    return _mm_movemask_ps(bad) == 0;
#else
    for (int d = 0; d < dims; ++d)
      if (c[d] < b.lo[static_cast<size_t>(d)] || c[d] > b.hi[static_cast<size_t>(d)]) return false;
    return true;
#endif
  }

  // Box range search of the packed tree, level by level: every group of the next level that a
  // met node holds is requested before any is tested, and every met leaf's codes before the first
  // is scanned, so that a look-up waits about once per level rather than once per node. The answer
  // is in stored order. Stops (returns false) once more than `limit` codes were found (0: no
  // limit).
  bool Search(const Eigen::VectorXd& lo_v, const Eigen::VectorXd& hi_v,
              std::vector<std::uint32_t>& out, size_t limit) const {
    const FloatBox box = ToFloat(lo_v.data(), hi_v.data());
    const size_t F = index_internal::kFanout, L = index_internal::kLeaf;
    const size_t D = static_cast<size_t>(dims);
    thread_local std::vector<size_t> frontier, next;
    frontier.assign(1, 0);  // the root's children: group 0 of the top stored level
    if (boxes.empty()) {    // one leaf, no boxes
      next.assign(1, 0);
    } else {
      for (size_t level = boxes.size(); level-- > 0;) {
        next.clear();
        for (const size_t g : frontier) {
          unsigned m = MeetMask(boxes[level].data() + g * GroupStride(), box);
          for (size_t k = 0; m != 0; ++k, m >>= 1) {
            if (!(m & 1u)) continue;
            const size_t node = g * F + k;
            if (node >= level_nodes[level]) break;  // a missing sibling (BuildBounds)
            next.push_back(node);
#if defined(__GNUC__)
            if (level > 0) {
              const std::uint16_t* r = boxes[level - 1].data() + node * GroupStride();
              for (size_t off = 0; off < GroupStride(); off += 32) __builtin_prefetch(r + off);
            } else {
              const float* c = code(node * L);
              const size_t n = (std::min(size(), (node + 1) * L) - node * L) * D;
              for (size_t off = 0; off < n; off += 16) __builtin_prefetch(c + off);
            }
#endif
          }
        }
        if (next.empty()) return true;
        if (level > 0) std::swap(frontier, next);
      }
    }
    for (const size_t leaf : next) {  // the met leaves
      const size_t end = std::min(size(), (leaf + 1) * L);
      for (size_t i = leaf * L; i < end; ++i)
        if (InBox(i, box)) out.push_back(static_cast<std::uint32_t>(i));
      if (limit > 0 && out.size() > limit) return false;
    }
    return true;
  }

  // Σ ((x − c)/sd)² of a code (scaled: w = 1/sd).
  double Scaled2(size_t i, const double* c, const double* w) const {
    const float* x = code(i);
    double d2 = 0;
    for (int d = 0; d < dims; ++d) {
      const double e = (x[d] - c[d]) * w[d];
      d2 += e * e;
    }
    return d2;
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
    const int bins =
        std::clamp(static_cast<int>(std::pow(static_cast<double>(n) / 8.0, 1.0 / h)), 1, 32);
    for (int k = 0; k < h; ++k) {
      const int d = spread[static_cast<size_t>(k)].second;
      hash_dims.push_back(d);
      for (size_t i = 0; i < n; ++i) col[i] = code(i)[d];
      std::sort(col.begin(), col.end());
      std::vector<double> e;
      for (int b = 1; b < bins; ++b)
        e.push_back(col[(static_cast<size_t>(b) * n) / static_cast<size_t>(bins)]);
      edges.push_back(e);
    }
    for (size_t i = 0; i < n; ++i) {
      std::uint64_t key = 0;
      for (int k = 0; k < h; ++k)
        key = key * 64 +
              static_cast<std::uint64_t>(Bin(k, code(i)[hash_dims[static_cast<size_t>(k)]]));
      hash[key].push_back(static_cast<std::uint32_t>(i));
    }
  }

  // The codes in the box [lo, hi]; false (and a partial `out`) once more than `limit` (> 0) were
  // found.
  bool Lookup(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, std::vector<std::uint32_t>& out,
              size_t limit = 0) const {
    if (options.structure == IndexStructure::kdtree) return Search(lo, hi, out, limit);
    // Multi-probe: every bucket the box overlaps in the hashed dimensions (none is skipped).
    const int h = static_cast<int>(hash_dims.size());
    std::array<int, 4> b{}, e{}, cur{};
    for (int k = 0; k < h; ++k) {
      b[static_cast<size_t>(k)] = Bin(k, lo(hash_dims[static_cast<size_t>(k)]));
      e[static_cast<size_t>(k)] = Bin(k, hi(hash_dims[static_cast<size_t>(k)]));
    }
    cur = b;
    const FloatBox box = ToFloat(lo.data(), hi.data());
    while (true) {
      std::uint64_t key = 0;
      for (int k = 0; k < h; ++k)
        key = key * 64 + static_cast<std::uint64_t>(cur[static_cast<size_t>(k)]);
      const auto it = hash.find(key);
      if (it != hash.end())
        for (std::uint32_t i : it->second)
          if (InBox(i, box)) out.push_back(i);
      if (limit > 0 && out.size() > limit) return false;
      int k = h - 1;
      while (k >= 0 && cur[static_cast<size_t>(k)] == e[static_cast<size_t>(k)]) {
        cur[static_cast<size_t>(k)] = b[static_cast<size_t>(k)];
        --k;
      }
      if (k < 0) break;
      ++cur[static_cast<size_t>(k)];
    }
    return true;
  }

  // ---- query machinery shared by plane and space
  struct Vote {
    std::uint32_t entry;
    std::array<int, index_internal::kMaxGroup> query;  // query point indices in canonical order
    float distance;  // normalised code distance (in propagated σ's, RMS over dimensions)
  };
  using Votes = std::unordered_map<std::uint32_t, std::vector<Vote>>;

  // The codes in the box [lo, hi] about c, scored by the squared scaled distance Σ ((x − c)/sd)²;
  // with k > 0 only the k closest (`ties`: and every code as close as the k-th — a set that does
  // not depend on where the codes sit in the index). Empty, and false, when the box holds more than
  // `limit` (> 0) codes. `score` false (and k = 0): `hits` only.
  bool Closest(const Eigen::VectorXd& c, const Eigen::VectorXd& sd, const Eigen::VectorXd& lo,
               const Eigen::VectorXd& hi, size_t k, size_t limit, std::vector<std::uint32_t>& hits,
               std::vector<std::pair<double, std::uint32_t>>& scored, bool score = true,
               bool ties = false) const {
    hits.clear();
    scored.clear();
    if (!Lookup(lo, hi, hits, limit)) return false;
    if (!score && k == 0) return true;
    scored.reserve(hits.size());
    std::array<double, index_internal::kMaxDims> cc{}, w{};
    for (int d = 0; d < dims; ++d) {
      cc[static_cast<size_t>(d)] = c(d);
      w[static_cast<size_t>(d)] = 1.0 / sd(d);
    }
    for (std::uint32_t h : hits) scored.push_back({Scaled2(h, cc.data(), w.data()), h});
    if (k > 0 && scored.size() > k) {
      std::nth_element(scored.begin(), scored.begin() + static_cast<long>(k), scored.end());
      if (!ties) {
        scored.resize(k);
      } else {
        const double kth =
            std::max_element(scored.begin(), scored.begin() + static_cast<long>(k))->first;
        scored.erase(std::partition(scored.begin(), scored.end(),
                                    [kth](const auto& x) { return x.first <= kth; }),
                     scored.end());
      }
    }
    return true;
  }

  // Per dimension the larger half-width of the box about its code.
  static Eigen::VectorXd HalfWidth(const CodeBox& b) {
    return (b.code - b.lo).cwiseMax(b.hi - b.code);
  }

  // Looks one query code up and records the votes of its `max_votes` closest hits in its
  // tolerance box (0: every hit); returns the number of votes cast. Vote distances are in the
  // sorted code's σ's (b.sd).
  // Stage census records the code's hit count and closest distances instead of voting; given
  // code_vote_limits, the code's limit replaces max_votes_per_code / max_hits_per_code.
  long Cast(const CodeBox& b, const std::array<int, index_internal::kMaxGroup>& qo,
            const QueryOptions& o, Votes& votes, std::vector<std::uint32_t>& hits,
            QueryResult& r) const {
    std::vector<std::pair<double, std::uint32_t>> scored;
    const size_t code = static_cast<size_t>(r.query_codes - 1);
    const size_t max_hits = static_cast<size_t>(o.max_hits_per_code);
    if (o.stage == QueryStage::census) {
      std::vector<double> d2s;
      if (Closest(b.code, b.sd, b.lo, b.hi, static_cast<size_t>(o.max_votes_per_code), max_hits,
                  hits, scored, o.max_votes_per_code > 0, true)) {
        r.code_hits.push_back(static_cast<int>(hits.size()));
        for (const auto& sc : scored) d2s.push_back(sc.first);
        std::sort(d2s.begin(), d2s.end());
      } else {
        r.code_hits.push_back(static_cast<int>(max_hits + 1));
      }
      r.code_distances.push_back(std::move(d2s));
      return 0;
    }
    if (!o.code_vote_limits.empty()) {
      STRATVIEW_CHECK(code < o.code_vote_limits.size(), "code_vote_limits holds "
                                                            << o.code_vote_limits.size()
                                                            << " limits, the query has more codes");
      const double limit = o.code_vote_limits[code];
      if (limit < 0) {
        ++r.uninformative_codes;
        return 0;
      }
      Closest(b.code, b.sd, b.lo, b.hi, 0, 0, hits, scored);
      scored.erase(std::remove_if(scored.begin(), scored.end(),
                                  [&](const auto& sc) { return sc.first > limit; }),
                   scored.end());
    } else if (!Closest(b.code, b.sd, b.lo, b.hi, static_cast<size_t>(o.max_votes_per_code),
                        max_hits, hits, scored, true, true)) {
      ++r.uninformative_codes;
      return 0;
    }
    for (const auto& [d2, h] : scored)
      votes[entries[h].model].push_back({h, qo, static_cast<float>(std::sqrt(d2 / dims))});
    return static_cast<long>(scored.size());
  }

  // A sampler seed of a model that depends on its name only, so that a model's hypotheses are the
  // same in every index that holds it (shards of one library): FNV-1a of the name.
  std::uint32_t ModelSeed(std::uint32_t model, std::uint32_t salt) const {
    std::uint32_t h = 2166136261u ^ salt;
    for (const unsigned char c : names[model]) h = (h ^ c) * 16777619u;
    return h;
  }

  // A query group's code box with its canonical labelling votes; counts it in the result.
  template <size_t G>
  void CastGroup(const CodeBox& b, const std::array<int, G>& g, const std::vector<int>& order,
                 const QueryOptions& o, Votes& votes, std::vector<std::uint32_t>& hits,
                 QueryResult& r) const {
    std::array<int, index_internal::kMaxGroup> qo{};
    for (size_t k = 0; k < G; ++k) qo[k] = g[static_cast<size_t>(order[k])];
    ++r.query_codes;
    r.candidates += Cast(b, qo, o, votes, hits, r);
  }

  // After the votes are cast: where the query ends before verification — no usable code (a
  // status), the census or the votes stage (QueryOptions::stage) — or, returning true, the
  // models to verify, most voted first.
  bool ModelsToVerify(Votes& votes, const QueryOptions& o, QueryResult& r,
                      std::vector<std::uint32_t>& models) const {
    if (r.query_codes == 0) {
      r.status = "no non-degenerate group in the query";
      return false;
    }
    STRATVIEW_CHECK(o.code_vote_limits.empty() ||
                        o.code_vote_limits.size() == static_cast<size_t>(r.query_codes),
                    "code_vote_limits holds " << o.code_vote_limits.size()
                                              << " limits, the query has " << r.query_codes
                                              << " codes");
    if (o.stage == QueryStage::census) {
      r.status = "ok";
      return false;
    }
    models = Rank(votes, o, r);
    if (o.stage == QueryStage::votes) {
      r.status = "ok";
      return false;
    }
    return true;
  }

  double InlierRadius(const QueryOptions& o) const {
    return o.inlier_px > 0 ? o.inlier_px : 3 * options.sigma + 1.0;
  }

  // The empty best match of a model before its hypotheses are scored.
  RecognitionMatch NewMatch(std::uint32_t model, size_t votes_cast) const {
    RecognitionMatch best;
    best.name = names[model];
    best.kind = options.kind;
    best.votes = static_cast<int>(votes_cast);
    best.model_points = static_cast<int>(num_points[model]);
    best.score = -std::numeric_limits<double>::infinity();
    return best;
  }

  // Models ranked by weighted votes (a match at d σ weighs exp(−d²/2)); within a model the
  // votes are sorted closest code first. Returns the models to verify.
  // The votes are ordered, and summed in that order, by what does not depend on where the model
  // sits in the index (distance, then the model's and the query's points), so that shards rank
  // as one index does; ties between models go to the name. Fills r.model_votes.
  std::vector<std::uint32_t> Rank(Votes& votes, const QueryOptions& o, QueryResult& r) const {
    std::vector<std::pair<double, std::uint32_t>> ranked;
    for (auto& [model, v] : votes) {
      std::sort(v.begin(), v.end(), [&](const Vote& a, const Vote& b) {
        if (a.distance != b.distance) return a.distance < b.distance;
        const auto& pa = entries[a.entry].p;
        const auto& pb = entries[b.entry].p;
        if (pa != pb)
          return std::lexicographical_compare(pa.begin(), pa.end(), pb.begin(), pb.end());
        return a.query < b.query;
      });
      double w = 0;
      for (const auto& x : v) w += std::exp(-0.5 * static_cast<double>(x.distance) * x.distance);
      if (w >= o.min_vote_weight) ranked.push_back({w, model});
    }
    std::sort(ranked.begin(), ranked.end(), [&](const auto& a, const auto& b) {
      return a.first != b.first ? a.first > b.first : names[a.second] < names[b.second];
    });
    const size_t consider =
        std::min(ranked.size(),
                 static_cast<size_t>(o.max_models > 0 ? o.max_models : std::max(4 * o.top_k, 64)));
    std::vector<std::uint32_t> out;
    for (size_t t = 0; t < consider; ++t) {
      out.push_back(ranked[t].second);
      r.model_votes.push_back({names[ranked[t].second], ranked[t].first});
    }
    return out;
  }

  // Hypotheses for one model: each of its closest group matches (gsize correspondences), then a
  // RANSAC over correspondence votes — every matched group votes for its point pairs; the pairs
  // the model's groups agree on are sampled in minimal sets (robust when the codes alone are not
  // discriminative). `fit` receives (model point, query point) pairs.
  template <typename Fit>
  void Hypotheses(std::uint32_t model, const std::vector<Vote>& v, size_t n_query, int minimal,
                  const QueryOptions& o, Fit&& fit) const {
    using Pairs = std::vector<std::pair<std::uint32_t, int>>;
    for (size_t h = 0; h < std::min(v.size(), static_cast<size_t>(o.max_hypotheses_per_model));
         ++h) {
      const index_internal::Entry& e = entries[v[h].entry];
      Pairs pairs;
      for (int k = 0; k < gsize; ++k)
        pairs.push_back({e.p[static_cast<size_t>(k)], v[h].query[static_cast<size_t>(k)]});
      fit(pairs);
    }
    const Pairs top = TopPairs(model, v, n_query);
    if (static_cast<int>(top.size()) < minimal + 1) return;
    std::mt19937 sampler(ModelSeed(model, 7u));
    for (int it = 0; it < o.max_hypotheses_per_model; ++it) fit(Sample(top, minimal, sampler));
  }

  // `minimal` distinct pairs of `top`, drawn at random (rejection of repeats). Not base/ransac.h's
  // MinimalSampler: a query tries a fixed budget of hypotheses, so single real queries depend on
  // the draw sequence (graf1/graf3, MSER centres, σ 0.5 px: accepted with these draws, rank 4 with
  // the partial Fisher–Yates ones) — changing it changes the benchmark, not only the code.
  static std::vector<std::pair<std::uint32_t, int>> Sample(
      const std::vector<std::pair<std::uint32_t, int>>& top, int minimal, std::mt19937& sampler) {
    std::vector<int> pick;
    while (static_cast<int>(pick.size()) < minimal) {
      const int c = static_cast<int>(sampler() % top.size());
      if (std::find(pick.begin(), pick.end(), c) == pick.end()) pick.push_back(c);
    }
    std::vector<std::pair<std::uint32_t, int>> pairs;
    for (int c : pick) pairs.push_back(top[static_cast<size_t>(c)]);
    return pairs;
  }

  // The (≤ 30) most voted (model point, query point) pairs of a model, one-to-one; a pair's
  // weight sums its group matches' exp(−d²/2).
  std::vector<std::pair<std::uint32_t, int>> TopPairs(std::uint32_t model,
                                                      const std::vector<Vote>& v,
                                                      size_t n_query) const {
    using Pairs = std::vector<std::pair<std::uint32_t, int>>;
    const size_t np = num_points[model];
    std::vector<double> pair_votes(np * n_query, 0.0);  // dense: model point × query point
    for (const auto& x : v) {
      const double w = std::exp(-0.5 * static_cast<double>(x.distance) * x.distance);
      const index_internal::Entry& e = entries[x.entry];
      for (int k = 0; k < gsize; ++k)
        pair_votes[e.p[static_cast<size_t>(k)] * n_query +
                   static_cast<size_t>(x.query[static_cast<size_t>(k)])] += w;
    }
    std::vector<std::pair<double, std::pair<std::uint32_t, int>>> pv;
    for (size_t i = 0; i < pair_votes.size(); ++i)
      if (pair_votes[i] > 0)
        pv.push_back({pair_votes[i],
                      {static_cast<std::uint32_t>(i / n_query), static_cast<int>(i % n_query)}});
    std::sort(pv.rbegin(), pv.rend());
    Pairs top;
    std::set<std::uint32_t> seen_m;
    std::set<int> seen_q;
    for (const auto& [w, key] : pv) {
      if (top.size() >= 30) break;
      if (seen_m.count(key.first) || seen_q.count(key.second)) continue;
      seen_m.insert(key.first);
      seen_q.insert(key.second);
      top.push_back(key);
    }
    return top;
  }

  static void Finish(std::vector<RecognitionMatch>& matches, long hypotheses, const QueryOptions& o,
                     QueryResult& r) {
    const double threshold = o.accept_log_lr + std::log(std::max<long>(1, hypotheses));
    for (auto& mt : matches) mt.accepted = mt.score > threshold;
    // Ties (e.g. models no hypothesis supports, score 0) go to the name: the order is the same in
    // every index that holds the models (shards of one library).
    std::sort(matches.begin(), matches.end(), [](const auto& x, const auto& y) {
      return x.score != y.score ? x.score > y.score : x.name < y.name;
    });
    if (matches.size() > static_cast<size_t>(o.top_k)) matches.resize(static_cast<size_t>(o.top_k));
    r.matches = matches;
    r.hypotheses = hypotheses;
    r.status = "ok";
  }
};

}  // namespace stratview
