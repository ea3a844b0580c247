#include "stratview/recognition/index.h"

#include <ceres/jet.h>

#include <Eigen/Dense>
#include <algorithm>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <unordered_map>

#include "stratview/base/check.h"
#include "stratview/base/homogeneous.h"
#include "stratview/invariants/plane.h"
#include "stratview/invariants/space.h"
#include "stratview/invariants/uncertainty.h"
#include "stratview/projective/reconstruction.h"

namespace stratview {

namespace {

constexpr char kMagic[8] = {'S', 'V', 'I', 'N', 'D', 'E', 'X', '\0'};
constexpr std::uint32_t kVersion = 2;  // 2: widest-dimension k-d splits, leaves of 16 (1: cyclic, 8)
constexpr int kLeaf = 16;
constexpr int kMaxGroup = 6;
constexpr int kMaxDims = 30;  // the largest CodeDimension (plane, six points, projective)

struct Entry {
  std::uint32_t model;
  std::array<std::uint32_t, kMaxGroup> p;  // model point indices in canonical order (first G used)
};

// Plane projective indexes group six points by default (measured on 120 planar models, σ 0.5 /
// 1 px, 20 % clutter and occlusion: recall 0.47 / 0.12 with five, 0.97 / 0.57 with six).
int GroupSize(IndexKind k, Stratum level, int group) {
  return group > 0 ? group : k == IndexKind::plane && level != Stratum::projective ? 5 : 6;
}
int DefaultNeighbours(IndexKind k, int group) { return k == IndexKind::plane && group != 6 ? 6 : 7; }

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

double Volume6(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, const Eigen::Vector3d& d) {
  return std::abs((b - a).dot((c - a).cross(d - a)));
}

// Labelling: the points sorted by their share of the code's terms.
template <size_t N>
void ShareOrder(const std::array<double, N>& share, std::vector<int>* order, size_t n = N) {
  if (!order) return;
  order->resize(n);
  std::iota(order->begin(), order->end(), 0);
  std::stable_sort(order->begin(), order->end(), [&](int a, int b) { return share[static_cast<size_t>(a)] < share[static_cast<size_t>(b)]; });
}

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
      d[static_cast<size_t>(j)] = {j == i ? std::numeric_limits<double>::infinity() : (pts[static_cast<size_t>(j)] - pts[static_cast<size_t>(i)]).squaredNorm(), j};
    std::partial_sort(d.begin(), d.begin() + k, d.end());
    std::iota(c.begin(), c.end(), 0);
    while (true) {
      std::array<int, G> g{};
      g[0] = i;
      for (int t = 0; t < G - 1; ++t) g[static_cast<size_t>(t + 1)] = d[static_cast<size_t>(c[static_cast<size_t>(t)])].second;
      groups.push_back(g);
      int t = G - 2;
      while (t >= 0 && c[static_cast<size_t>(t)] == k - (G - 1) + t) --t;
      if (t < 0) break;
      ++c[static_cast<size_t>(t)];
      for (int u = t + 1; u < G - 1; ++u) c[static_cast<size_t>(u)] = c[static_cast<size_t>(u - 1)] + 1;
    }
  }
  return groups;
}

// Affine normalisation: centroid to the origin, second moments to the identity. Two affinely
// related point sets become related by an orthogonal map, so nearest neighbours (the grouping)
// survive an affinity (up to the moments' change under clutter and occlusion).
Vector3dList Whitened(const Vector3dList& p) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& x : p) c += x;
  c /= static_cast<double>(p.size());
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  for (const auto& x : p) S += (x - c) * (x - c).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(S / static_cast<double>(p.size()));
  if (!(es.eigenvalues().minCoeff() > 1e-12 * es.eigenvalues().maxCoeff())) return p;  // flat: leave as is
  const Eigen::Matrix3d W = es.operatorInverseSqrt();
  Vector3dList out;
  for (const auto& x : p) out.push_back(W * (x - c));
  return out;
}

// The values the space code of six homogeneous points sorts (projective: any frame;
// affine/similarity: finite), in the points' order, and the canonical labelling.
std::vector<double> SpaceValues(const Vector4dList& X, Stratum level, std::vector<int>* order) {
  std::array<double, 6> share{};
  std::vector<double> v;
  if (level == Stratum::projective) {
    const Eigen::Matrix<double, 15, 1> j = SixPointLinePencilJ(X);
    int n = 0;
    for (int a = 0; a < 6; ++a)
      for (int b = a + 1; b < 6; ++b) {
        const double t = std::log(j(n++) - 27.0 / 4.0 + 1.0);
        v.push_back(t);
        share[static_cast<size_t>(a)] += t;
        share[static_cast<size_t>(b)] += t;
      }
  } else {
    std::array<Eigen::Vector3d, 6> p;
    for (int k = 0; k < 6; ++k) {
      const auto& x = X[static_cast<size_t>(k)];
      STRATVIEW_CHECK(std::abs(x(3)) > 1e-12 * x.norm(), "an affine or similarity code needs finite points");
      p[static_cast<size_t>(k)] = x.head<3>() / x(3);
    }
    double total = 0;
    for (int a = 0; a < 6; ++a)
      for (int b = a + 1; b < 6; ++b) {
        if (level == Stratum::affine) {
          for (int c = b + 1; c < 6; ++c)
            for (int e = c + 1; e < 6; ++e) {
              const double vol = Volume6(p[a], p[b], p[c], p[e]);
              v.push_back(vol);
              for (int w : {a, b, c, e}) share[static_cast<size_t>(w)] += vol;
              total += vol;
            }
        } else {
          const double dd = (p[a] - p[b]).norm();
          v.push_back(dd);
          share[static_cast<size_t>(a)] += dd;
          share[static_cast<size_t>(b)] += dd;
          total += dd;
        }
      }
    STRATVIEW_CHECK(std::isfinite(total) && total > 0, "degenerate group (all points coincide or are coplanar)");
    for (double& x : v) x /= total;
  }
  if (level == Stratum::affine)
    STRATVIEW_CHECK(*std::min_element(v.begin(), v.end()) > 1e-6, "degenerate group: four of the six points are coplanar");
  STRATVIEW_CHECK(static_cast<int>(v.size()) == InvariantIndex::CodeDimension(level, IndexKind::space), "internal: space code size");
  ShareOrder(share, order);
  return v;
}

Eigen::VectorXd AsVector(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

Eigen::VectorXd Sorted(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return AsVector(v);
}

Eigen::VectorXd SpaceCode(const Vector4dList& X, Stratum level, std::vector<int>* order) { return Sorted(SpaceValues(X, level, order)); }

// The gradients of PlaneValues (unsorted) of N = 5 or 6 points with respect to their 2N
// coordinates, by automatic differentiation (ceres::Jet), one row per value in PlaneValues'
// order. Projective: per five-point subset (the point left out 0…5; N = 5: the only one), per
// base point b of the subset, log(j(λ) − 27/4 + 1) with λ = |b c a||b d e| / (|b c e||b d a|)
// the cross ratio of the pencil at b (a, e, c, d the other four in order) and j(λ) = (λ² − λ +
// 1)³ / (λ²(λ − 1)²); λ is unchanged by a similarity of the points and by scaling their
// homogeneous vectors, so the conditioning SymmetricFivePointInvariants applies first is left
// out. Affine: the triangle areas (i < j < k) over their sum; similarity: the distances (i < j)
// over their sum. Tested against finite differences; one pass instead of 4N evaluations.
template <int N>
Eigen::MatrixXd PlaneValueGradients(const Vector2dList& f, Stratum level) {
  using J = ceres::Jet<double, 2 * N>;
  std::array<std::array<J, 3>, N> p;
  for (int k = 0; k < N; ++k)
    p[static_cast<size_t>(k)] = {J(f[static_cast<size_t>(k)].x(), 2 * k), J(f[static_cast<size_t>(k)].y(), 2 * k + 1), J(1.0)};
  auto det = [&](int a, int b, int c) {
    const auto &u = p[static_cast<size_t>(a)], &v = p[static_cast<size_t>(b)], &w = p[static_cast<size_t>(c)];
    return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) + u[2] * (v[0] * w[1] - v[1] * w[0]);
  };
  std::vector<J> v;
  if (level == Stratum::projective) {
    for (int out = N == 6 ? 0 : -1; out < (N == 6 ? 6 : 0); ++out) {
      std::array<int, 5> id{};
      for (int i = 0, k = 0; i < N; ++i)
        if (i != out) id[static_cast<size_t>(k++)] = i;
      for (int base = 0; base < 5; ++base) {
        std::array<int, 4> o{};
        for (int k = 0, n = 0; k < 5; ++k)
          if (k != base) o[static_cast<size_t>(n++)] = id[static_cast<size_t>(k)];
        const int b = id[static_cast<size_t>(base)];
        const J l = det(b, o[2], o[0]) * det(b, o[3], o[1]) / (det(b, o[2], o[1]) * det(b, o[3], o[0]));
        const J q = l * l - l + 1.0;
        v.push_back(log(q * q * q / (l * l * (l - 1.0) * (l - 1.0)) - 27.0 / 4.0 + 1.0));
      }
    }
  } else {
    J total(0.0);
    for (int i = 0; i < N; ++i)
      for (int j = i + 1; j < N; ++j) {
        if (level == Stratum::affine) {
          for (int k = j + 1; k < N; ++k) {
            v.push_back(abs(det(i, j, k)));  // twice the area (the last coordinates are 1)
            total += v.back();
          }
        } else {
          const J dx = p[static_cast<size_t>(i)][0] - p[static_cast<size_t>(j)][0];
          const J dy = p[static_cast<size_t>(i)][1] - p[static_cast<size_t>(j)][1];
          v.push_back(sqrt(dx * dx + dy * dy));
          total += v.back();
        }
      }
    for (J& x : v) x /= total;
  }
  Eigen::MatrixXd g(static_cast<Eigen::Index>(v.size()), 2 * N);
  for (size_t r = 0; r < v.size(); ++r) {
    STRATVIEW_CHECK(v[r].v.allFinite(), "the invariant is not differentiable at this input (degenerate group)");
    g.row(static_cast<Eigen::Index>(r)) = v[r].v.transpose();
  }
  return g;
}

// The tolerance box of a sorted code from its unsorted values x and their covariance: each value's
// interval x_i ± k σ_i, the ends sorted. Sorting is monotone, so if every x_i lies in its interval
// the k-th smallest lies between the k-th smallest lower and the k-th smallest upper end: this
// stays right where values (nearly) tie and swap places under noise — there the sorted code's
// first-order covariance takes one value's σ for a place the other, noisier one may take.
CodeBox SortedBox(const Uncertain& raw, double sigmas) {
  const Eigen::VectorXd sd = raw.covariance.diagonal().cwiseMax(0).cwiseSqrt();
  std::vector<double> v(raw.value.data(), raw.value.data() + raw.value.size()), lo(v), hi(v);
  for (size_t i = 0; i < v.size(); ++i) {
    lo[i] -= sigmas * sd(static_cast<Eigen::Index>(i)) + 1e-6;
    hi[i] += sigmas * sd(static_cast<Eigen::Index>(i)) + 1e-6;
  }
  // The σ of the value sorted to each place (the sorted code's first-order σ).
  std::vector<int> at(v.size());
  std::iota(at.begin(), at.end(), 0);
  std::stable_sort(at.begin(), at.end(), [&](int a, int b) { return v[static_cast<size_t>(a)] < v[static_cast<size_t>(b)]; });
  Eigen::VectorXd sorted_sd(sd.size());
  for (Eigen::Index k = 0; k < sd.size(); ++k) sorted_sd(k) = sd(at[static_cast<size_t>(k)]) + 1e-6;
  return {Sorted(v), Sorted(lo), Sorted(hi), sorted_sd};
}

}  // namespace

std::string IndexStructureName(IndexStructure s) { return s == IndexStructure::kdtree ? "kdtree" : "hash"; }

IndexStructure IndexStructureFromName(const std::string& name) {
  if (name == "kdtree") return IndexStructure::kdtree;
  if (name == "hash") return IndexStructure::hash;
  STRATVIEW_CHECK(false, "structure must be 'kdtree' or 'hash', got '" << name << "'");
  return IndexStructure::kdtree;
}

std::string IndexKindName(IndexKind k) { return k == IndexKind::plane ? "plane" : "space"; }

IndexKind IndexKindFromName(const std::string& name) {
  if (name == "plane") return IndexKind::plane;
  if (name == "space") return IndexKind::space;
  STRATVIEW_CHECK(false, "kind must be 'plane' or 'space', got '" << name << "'");
  return IndexKind::plane;
}

int InvariantIndex::CodeDimension(Stratum level, IndexKind kind, int group) {
  const bool plane = kind == IndexKind::plane;
  STRATVIEW_CHECK(group == 0 || (plane && (group == 5 || group == 6)) || (!plane && group == 6),
                  "a group has 5 or 6 points (plane) or 6 (space), got " << group);
  const bool six = plane && GroupSize(kind, level, group) == 6;
  switch (level) {
    case Stratum::projective: return six ? 30 : plane ? 5 : 15;
    case Stratum::affine: return six ? 20 : plane ? 10 : 15;
    case Stratum::similarity: return six ? 15 : plane ? 10 : 15;
    default: break;
  }
  STRATVIEW_CHECK(false, "an index level must be projective, affine or similarity, got " << StratumName(level));
  return 0;
}

namespace {

// The values the code of five or six points sorts, in the points' order, and the canonical
// labelling (the points by their share of the values). Projective: for every point and every 4
// of the others, the j-invariant of the pencil of lines from it to them (five points: one per
// point; six: the five-point j's of each of the six five-point subsets), as log(j − 27/4 + 1);
// affine: every triangle's area over their sum; similarity: every distance over their sum.
std::vector<double> PlaneValues(const Vector2dList& f, Stratum level, std::vector<int>* order) {
  const int n = static_cast<int>(f.size());
  STRATVIEW_CHECK(n == 5 || n == 6, "a group has 5 or 6 points, got " << n);
  InvariantIndex::CodeDimension(level);  // a valid level
  std::vector<double> v;
  std::array<double, 6> share{};
  if (level == Stratum::projective) {
    for (int out = n == 6 ? 0 : -1; out < (n == 6 ? 6 : 0); ++out) {  // the five-point subsets
      Vector3dList h;
      std::array<int, 5> id{};
      for (int i = 0, k = 0; i < n; ++i)
        if (i != out) {
          id[static_cast<size_t>(k++)] = i;
          h.push_back(f[static_cast<size_t>(i)].homogeneous());
        }
      const SymmetricFiveInvariants s = SymmetricFivePointInvariants(h);
      std::array<double, 5> t{};
      for (int k = 0; k < 5; ++k) t[static_cast<size_t>(s.order[static_cast<size_t>(k)])] = std::log(s.j(k) - 27.0 / 4.0 + 1.0);
      for (int k = 0; k < 5; ++k) {
        v.push_back(t[static_cast<size_t>(k)]);
        share[static_cast<size_t>(id[static_cast<size_t>(k)])] += t[static_cast<size_t>(k)];
      }
      if (n == 5 && order) order->assign(s.order.begin(), s.order.end());  // as format 1 and 2 label
    }
    if (n == 6) ShareOrder(share, order);
    return v;
  }
  double total = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      if (level == Stratum::affine) {
        for (int k = j + 1; k < n; ++k) {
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
  if (level == Stratum::affine) {
    // Three collinear points make one area vanish: unstable (like the projective case).
    STRATVIEW_CHECK(*std::min_element(v.begin(), v.end()) > 1e-6, "degenerate group: three of the points are collinear");
  }
  ShareOrder(share, order, static_cast<size_t>(n));
  return v;
}

Eigen::VectorXd FlatPoints(const Vector2dList& f) {
  Eigen::VectorXd x(2 * static_cast<Eigen::Index>(f.size()));
  for (size_t k = 0; k < f.size(); ++k) x.segment<2>(2 * static_cast<Eigen::Index>(k)) = f[k];
  return x;
}

Vector2dList UnflatPoints(const Eigen::VectorXd& v) {
  Vector2dList f;
  for (Eigen::Index k = 0; k < v.size() / 2; ++k) f.push_back(v.segment<2>(2 * k));
  return f;
}

// The box a plane group casts (GroupCodeBox) with its canonical labelling: the values' variances
// from their gradients (automatic differentiation; the box needs no covariances).
CodeBox PlaneBox(const Vector2dList& f, Stratum level, double sigma, double sigmas, std::vector<int>* order) {
  for (const auto& x : f) CheckFinite(x, "point");
  Uncertain raw;
  raw.value = AsVector(PlaneValues(f, level, order));  // and the degeneracy checks
  const Eigen::MatrixXd g = f.size() == 6 ? PlaneValueGradients<6>(f, level) : PlaneValueGradients<5>(f, level);
  raw.covariance = (sigma * sigma * g.rowwise().squaredNorm()).asDiagonal();
  return SortedBox(raw, sigmas);
}

}  // namespace

Eigen::VectorXd InvariantIndex::GroupCode(const Vector2dList& f, Stratum level, std::vector<int>* order) {
  return Sorted(PlaneValues(f, level, order));
}

Eigen::VectorXd InvariantIndex::GroupCode(const Vector3dList& f, Stratum level, std::vector<int>* order) {
  STRATVIEW_CHECK(f.size() == 6, "a space group has 6 points, got " << f.size());
  Vector4dList X;
  for (const auto& p : f) {
    CheckFinite(p, "point");
    X.push_back(p.homogeneous());
  }
  return SpaceCode(X, level, order);
}

std::vector<std::array<int, 5>> InvariantIndex::Groups(const Vector2dList& pts, int neighbours) {
  STRATVIEW_CHECK(neighbours >= 4 && neighbours <= 12, "neighbours must be in [4, 12], got " << neighbours);
  return NearestGroups<5>(pts, neighbours);
}

std::vector<std::array<int, 6>> InvariantIndex::SixGroups(const Vector2dList& pts, int neighbours) {
  STRATVIEW_CHECK(neighbours >= 5 && neighbours <= 12, "neighbours must be in [5, 12], got " << neighbours);
  return NearestGroups<6>(pts, neighbours);
}

std::vector<std::array<int, 6>> InvariantIndex::Groups(const Vector3dList& pts, int neighbours) {
  STRATVIEW_CHECK(neighbours >= 5 && neighbours <= 12, "neighbours must be in [5, 12] for space, got " << neighbours);
  return NearestGroups<6>(pts, neighbours);
}

Uncertain InvariantIndex::GroupCodeWithCovariance(const Vector2dList& five, Stratum level, double sigma) {
  STRATVIEW_CHECK(five.size() == 5 || five.size() == 6, "a group has 5 or 6 points, got " << five.size());
  return PropagateCovariance([level](const Eigen::VectorXd& v) { return GroupCode(UnflatPoints(v), level); }, FlatPoints(five),
                             IsotropicCovariance(2 * static_cast<int>(five.size()), sigma));
}

CodeBox InvariantIndex::GroupCodeBox(const Vector2dList& five, Stratum level, double sigma, double sigmas) {
  STRATVIEW_CHECK(five.size() == 5 || five.size() == 6, "a group has 5 or 6 points, got " << five.size());
  STRATVIEW_CHECK(std::isfinite(sigma) && sigma > 0 && std::isfinite(sigmas) && sigmas > 0,
                  "sigma and the box half-width in sigmas must be positive");
  return PlaneBox(five, level, sigma, sigmas, nullptr);
}

Uncertain InvariantIndex::GroupCodeWithCovariance(const Vector3dList& six, Stratum level, double sigma) {
  STRATVIEW_CHECK(six.size() == 6, "a space group has 6 points, got " << six.size());
  Eigen::VectorXd x(18);
  for (int k = 0; k < 6; ++k) x.segment<3>(3 * k) = six[static_cast<size_t>(k)];
  return PropagateCovariance(
      [level](const Eigen::VectorXd& v) {
        Vector3dList f;
        for (int k = 0; k < 6; ++k) f.push_back(v.segment<3>(3 * k));
        return GroupCode(f, level);
      },
      x, IsotropicCovariance(18, sigma));
}

std::uint64_t InvariantIndex::FileChecksum(const char* data, size_t n) { return Fnv1a(data, n); }

struct InvariantIndex::Impl {
  IndexOptions options;
  bool built = false;
  int pdim = 2, gsize = 5;
  std::vector<std::string> names;
  std::vector<std::uint64_t> first_point, num_points;
  std::vector<double> coords;  // points, pdim per point
  int dims = 0;
  std::vector<float> codes;    // n × dims, in k-d tree order after Build
  std::vector<Entry> entries;  // same order
  std::array<double, 2> bin_width{1, 1};
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> hash;

  size_t size() const { return entries.size(); }
  size_t num_points_total() const { return coords.size() / static_cast<size_t>(pdim); }
  const float* code(size_t i) const { return codes.data() + i * static_cast<size_t>(dims); }
  Vector2dList Plane(size_t mi) const {
    Vector2dList p;
    for (size_t i = first_point[mi]; i < first_point[mi] + num_points[mi]; ++i) p.emplace_back(coords[2 * i], coords[2 * i + 1]);
    return p;
  }
  Vector3dList Space(size_t mi) const {
    Vector3dList p;
    for (size_t i = first_point[mi]; i < first_point[mi] + num_points[mi]; ++i)
      p.emplace_back(coords[3 * i], coords[3 * i + 1], coords[3 * i + 2]);
    return p;
  }

  // Implicit balanced k-d tree over the codes in stored order: the node of [a, b) (heap
  // numbering: root 1, children 2t and 2t + 1) holds its median at mid = (a + b) / 2, the left
  // child [a, mid) and the right one [mid + 1, b); ranges of ≤ `leaf` codes are leaves. Format 2
  // splits each node on its widest dimension (bounding-box extent relative to the whole index's,
  // lowest dimension on ties) — recomputed exactly from the stored codes at load, since minima
  // and maxima do not depend on order; format 1 split on dimension depth % dims with leaves of 8.
  int leaf = kLeaf;
  bool widest_split = true;
  std::vector<float> extent;         // per dimension, of all codes (1 where they are all equal)
  // Per node: its bounding box — pruning on every dimension —, quantised outward to 16 bits of
  // the index's extent (lo rounded down, hi up: a node is never pruned that the exact box would
  // keep, and the codes themselves are tested exactly), lo[dims] then hi[dims] side by side: one
  // cache line per node visit, which is what a look-up mostly waits for (perf, 10⁶ codes).
  std::vector<float> origin;            // per dimension, the least code
  // Each node's record also holds its split: the median code's value on the split dimension (a
  // float, 2 words) and the dimension (1 word, 1 of padding), so that a visit reads one record
  // and not also the median code (at 10⁷ codes a look-up waits mostly for these loads).
  std::vector<std::uint16_t> node_box;  // per node: lo[dims], hi[dims], split value, split dimension, 0
  size_t Stride() const { return 2 * static_cast<size_t>(dims) + 4; }
  const std::uint16_t* NodeBox(size_t t) const { return node_box.data() + t * Stride(); }
  float SplitValue(const std::uint16_t* rec) const {
    float v;
    std::memcpy(&v, rec + 2 * dims, sizeof v);
    return v;
  }
  double Quantised(double x, int d) const {
    return std::clamp((x - origin[static_cast<size_t>(d)]) / extent[static_cast<size_t>(d)] * 65535.0, 0.0, 65535.0);
  }

  size_t NodeCount() const {
    size_t nodes = 2;
    while (nodes / 2 * static_cast<size_t>(leaf) < 2 * size() + 2) nodes *= 2;
    return nodes;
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
  int Widest(const float* lo, const float* hi) const {
    int best = 0;
    float w = -1;
    for (int d = 0; d < dims; ++d) {
      const float x = (hi[d] - lo[d]) / extent[static_cast<size_t>(d)];
      if (x > w) {
        w = x;
        best = d;
      }
    }
    return best;
  }

  void BuildTree(std::vector<std::uint32_t>& perm, size_t lo, size_t hi, const std::vector<float>& raw) {
    if (hi - lo <= static_cast<size_t>(leaf)) return;
    std::vector<float> bl(static_cast<size_t>(dims), std::numeric_limits<float>::infinity()),
        bh(static_cast<size_t>(dims), -std::numeric_limits<float>::infinity());
    for (size_t i = lo; i < hi; ++i)
      for (int d = 0; d < dims; ++d) {
        const float v = raw[perm[i] * static_cast<size_t>(dims) + static_cast<size_t>(d)];
        bl[static_cast<size_t>(d)] = std::min(bl[static_cast<size_t>(d)], v);
        bh[static_cast<size_t>(d)] = std::max(bh[static_cast<size_t>(d)], v);
      }
    const int dim = Widest(bl.data(), bh.data());
    const size_t mid = (lo + hi) / 2;
    std::nth_element(perm.begin() + static_cast<long>(lo), perm.begin() + static_cast<long>(mid),
                     perm.begin() + static_cast<long>(hi), [&](std::uint32_t a, std::uint32_t b) {
                       return raw[a * static_cast<size_t>(dims) + dim] < raw[b * static_cast<size_t>(dims) + dim];
                     });
    BuildTree(perm, lo, mid, raw);
    BuildTree(perm, mid + 1, hi, raw);
  }

  // Node records (boxes and splits) from the stored codes (after build and load).
  void BuildBounds() {
    const size_t nodes = NodeCount();
    const size_t D = static_cast<size_t>(dims);
    std::vector<float> box(2 * nodes * D);
    for (size_t t = 0; t < nodes; ++t) {
      std::fill(box.begin() + static_cast<long>(2 * t * D), box.begin() + static_cast<long>((2 * t + 1) * D),
                std::numeric_limits<float>::infinity());
      std::fill(box.begin() + static_cast<long>((2 * t + 1) * D), box.begin() + static_cast<long>((2 * t + 2) * D),
                -std::numeric_limits<float>::infinity());
    }
    std::vector<Split> split(nodes);
    Bound(box, split, 1, 0, size(), 0);
    node_box.assign(nodes * Stride(), 0);
    for (size_t t = 0; t < nodes; ++t) {
      std::uint16_t* rec = node_box.data() + t * Stride();
      for (int d = 0; d < dims; ++d) {
        const float lo = box[2 * t * D + static_cast<size_t>(d)], hi = box[(2 * t + 1) * D + static_cast<size_t>(d)];
        if (!(lo <= hi)) continue;  // an empty (unused) node: never visited
        rec[d] = static_cast<std::uint16_t>(std::floor(Quantised(lo, d)));
        rec[D + static_cast<size_t>(d)] = static_cast<std::uint16_t>(std::ceil(Quantised(hi, d)));
      }
      std::memcpy(rec + 2 * D, &split[t].value, sizeof(float));
      rec[2 * D + 2] = split[t].dim;
    }
  }
  struct Split {
    std::uint16_t dim = 0;
    float value = 0;  // the median code's on dim
  };
  void Bound(std::vector<float>& box, std::vector<Split>& split, size_t t, size_t a, size_t b, int depth) {
    float* lo = box.data() + 2 * t * static_cast<size_t>(dims);
    float* hi = lo + dims;
    auto grow = [&](const float* l, const float* h) {
      for (int d = 0; d < dims; ++d) {
        lo[d] = std::min(lo[d], l[d]);
        hi[d] = std::max(hi[d], h[d]);
      }
    };
    if (b - a <= static_cast<size_t>(leaf)) {
      for (size_t i = a; i < b; ++i) grow(code(i), code(i));
      return;
    }
    const size_t mid = (a + b) / 2;
    Bound(box, split, 2 * t, a, mid, depth + 1);
    Bound(box, split, 2 * t + 1, mid + 1, b, depth + 1);
    grow(code(mid), code(mid));
    for (const size_t c : {2 * t, 2 * t + 1}) {
      const float* cl = box.data() + 2 * c * static_cast<size_t>(dims);
      grow(cl, cl + dims);
    }
    split[t].dim = static_cast<std::uint16_t>(widest_split ? Widest(lo, hi) : depth % dims);
    split[t].value = code(mid)[split[t].dim];
  }

  // A double box as the float box holding exactly the same float codes: x ≥ lo ⟺ x ≥ (the
  // least float ≥ lo), x ≤ hi ⟺ x ≤ (the greatest float ≤ hi).
  struct FloatBox {
    std::array<float, kMaxDims> lo, hi;
    std::array<std::uint16_t, kMaxDims> qlo, qhi;  // the box quantised outward like the node boxes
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
  // Whether node t's box meets the query box, and whether code i lies in it. With SSE2 (every
  // x86-64) all dimensions are compared at once — 8 or 4 per instruction, a last block
  // overlapping the previous one — and the one branch left (mostly "no") is well predicted; a
  // branch per dimension is mispredicted about once per node or code.
  bool Meets(size_t t, const FloatBox& b) const {
    const std::uint16_t* nl = NodeBox(t);
    const std::uint16_t* nh = nl + dims;
#if defined(__SSE2__)
    // Unsigned 16-bit order as signed order after flipping the top bit.
    const __m128i flip = _mm_set1_epi16(static_cast<short>(0x8000));
    __m128i bad = _mm_setzero_si128();
    auto block = [&](int d, auto load) {
      const __m128i l = _mm_xor_si128(load(nl + d), flip), h = _mm_xor_si128(load(nh + d), flip);
      const __m128i ql = _mm_xor_si128(load(b.qlo.data() + d), flip), qh = _mm_xor_si128(load(b.qhi.data() + d), flip);
      bad = _mm_or_si128(bad, _mm_or_si128(_mm_cmpgt_epi16(ql, h), _mm_cmpgt_epi16(l, qh)));
    };
    auto load8 = [](const std::uint16_t* p) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p)); };
    auto load4 = [](const std::uint16_t* p) { return _mm_loadl_epi64(reinterpret_cast<const __m128i*>(p)); };
    int d = 0;
    for (; d + 8 <= dims; d += 8) block(d, load8);
    for (; d + 4 <= dims; d += 4) block(d, load4);
    if (d < dims) block(dims - 4, load4);  // dims ≥ 5 always
    return _mm_movemask_epi8(bad) == 0;
#else
    for (int d = 0; d < dims; ++d)
      if (nh[d] < b.qlo[static_cast<size_t>(d)] || nl[d] > b.qhi[static_cast<size_t>(d)]) return false;
    return true;
#endif
  }
  bool InBox(size_t i, const FloatBox& b) const {
    const float* c = code(i);
#if defined(__SSE2__)
    __m128 bad = _mm_setzero_ps();
    auto block = [&](int d) {
      const __m128 x = _mm_loadu_ps(c + d);
      bad = _mm_or_ps(bad, _mm_or_ps(_mm_cmplt_ps(x, _mm_loadu_ps(b.lo.data() + d)), _mm_cmpgt_ps(x, _mm_loadu_ps(b.hi.data() + d))));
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

  // Box range search of the implicit tree, iterative (an explicit stack of nodes).
  // Stops (returns false) once more than `limit` codes were found (0: no limit).
  bool Search(const Eigen::VectorXd& lo_v, const Eigen::VectorXd& hi_v, std::vector<std::uint32_t>& out, size_t limit) const {
    const FloatBox box = ToFloat(lo_v.data(), hi_v.data());
    struct Range {
      size_t a, b, t;
    };
    Range stack[128];
    // A pushed node's record is fetched while the search goes on (perf at 10⁷ codes: most of the
    // look-up time is waiting for records and leaf codes; prefetching the leaves' codes as well
    // made no difference beyond the noise).
    auto Push = [&](const Range& r) {
#if defined(__GNUC__)
      __builtin_prefetch(NodeBox(r.t));
      __builtin_prefetch(NodeBox(r.t) + Stride() - 1);  // a record (48 bytes for 10 dimensions) may span two lines
#else
      (void)r;
#endif
    };
    int top = 0;
    stack[top++] = {0, size(), 1};
    while (top > 0) {
      if (limit > 0 && out.size() > limit) return false;
      const Range r = stack[--top];
      if (!Meets(r.t, box)) continue;
      if (r.b - r.a <= static_cast<size_t>(leaf)) {
        for (size_t i = r.a; i < r.b; ++i)
          if (InBox(i, box)) out.push_back(static_cast<std::uint32_t>(i));
        continue;
      }
      const size_t mid = (r.a + r.b) / 2;
      const std::uint16_t* rec = NodeBox(r.t);
      const size_t dim = rec[2 * dims + 2];
      const float v = SplitValue(rec);
      const bool right = box.hi[dim] >= v, left = box.lo[dim] <= v;
      if (right && left && InBox(mid, box)) out.push_back(static_cast<std::uint32_t>(mid));
      if (right) Push(stack[top++] = {mid + 1, r.b, 2 * r.t + 1});
      if (left) Push(stack[top++] = {r.a, mid, 2 * r.t});
    }
    return limit == 0 || out.size() <= limit;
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

  // The codes in the box [lo, hi]; false (and a partial `out`) once more than `limit` (> 0) were found.
  bool Lookup(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, std::vector<std::uint32_t>& out, size_t limit = 0) const {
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
      for (int k = 0; k < h; ++k) key = key * 64 + static_cast<std::uint64_t>(cur[static_cast<size_t>(k)]);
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
    std::array<int, kMaxGroup> query;  // query point indices in canonical order
    float distance;                    // normalised code distance (in propagated σ's, RMS over dimensions)
  };
  using Votes = std::unordered_map<std::uint32_t, std::vector<Vote>>;

  // The codes in the box [lo, hi] about c, scored by the squared scaled distance Σ ((x − c)/sd)²;
  // with k > 0 only the k closest (`ties`: and every code as close as the k-th — a set that does not
  // depend on where the codes sit in the index). Empty, and false, when the box holds more than
  // `limit` (> 0) codes. `score` false (and k = 0): `hits` only.
  bool Closest(const Eigen::VectorXd& c, const Eigen::VectorXd& sd, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, size_t k,
               size_t limit, std::vector<std::uint32_t>& hits, std::vector<std::pair<double, std::uint32_t>>& scored,
               bool score = true, bool ties = false) const {
    hits.clear();
    scored.clear();
    if (!Lookup(lo, hi, hits, limit)) return false;
    if (!score && k == 0) return true;
    scored.reserve(hits.size());
    std::array<double, kMaxDims> cc{}, w{};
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
        const double kth = std::max_element(scored.begin(), scored.begin() + static_cast<long>(k))->first;
        scored.erase(std::partition(scored.begin(), scored.end(), [kth](const auto& x) { return x.first <= kth; }),
                     scored.end());
      }
    }
    return true;
  }

  // Per dimension the larger half-width of the box about its code.
  static Eigen::VectorXd HalfWidth(const CodeBox& b) { return (b.code - b.lo).cwiseMax(b.hi - b.code); }

  // Looks one query code up and records the votes of its `max_votes` closest hits in its
  // tolerance box (0: every hit); returns the number of votes cast. Vote distances are in the
  // sorted code's σ's (b.sd).
  // Stage census records the code's hit count and closest distances instead of voting; given
  // code_vote_limits, the code's limit replaces max_votes_per_code / max_hits_per_code.
  long Cast(const CodeBox& b, const std::array<int, kMaxGroup>& qo, const QueryOptions& o, Votes& votes,
            std::vector<std::uint32_t>& hits, QueryResult& r) const {
    std::vector<std::pair<double, std::uint32_t>> scored;
    const size_t code = static_cast<size_t>(r.query_codes - 1);
    const size_t max_hits = static_cast<size_t>(o.max_hits_per_code);
    if (o.stage == QueryStage::census) {
      std::vector<double> d2s;
      if (Closest(b.code, b.sd, b.lo, b.hi, static_cast<size_t>(o.max_votes_per_code), max_hits, hits, scored,
                  o.max_votes_per_code > 0, true)) {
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
      STRATVIEW_CHECK(code < o.code_vote_limits.size(), "code_vote_limits holds " << o.code_vote_limits.size()
                                                            << " limits, the query has more codes");
      const double limit = o.code_vote_limits[code];
      if (limit < 0) {
        ++r.uninformative_codes;
        return 0;
      }
      Closest(b.code, b.sd, b.lo, b.hi, 0, 0, hits, scored);
      scored.erase(std::remove_if(scored.begin(), scored.end(), [&](const auto& sc) { return sc.first > limit; }),
                   scored.end());
    } else if (!Closest(b.code, b.sd, b.lo, b.hi, static_cast<size_t>(o.max_votes_per_code), max_hits, hits, scored, true,
                        true)) {
      ++r.uninformative_codes;
      return 0;
    }
    for (const auto& [d2, h] : scored) votes[entries[h].model].push_back({h, qo, static_cast<float>(std::sqrt(d2 / dims))});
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
  void CastGroup(const CodeBox& b, const std::array<int, G>& g, const std::vector<int>& order, const QueryOptions& o,
                 Votes& votes, std::vector<std::uint32_t>& hits, QueryResult& r) const {
    std::array<int, kMaxGroup> qo{};
    for (size_t k = 0; k < G; ++k) qo[k] = g[static_cast<size_t>(order[k])];
    ++r.query_codes;
    r.candidates += Cast(b, qo, o, votes, hits, r);
  }

  double InlierRadius(const QueryOptions& o) const { return o.inlier_px > 0 ? o.inlier_px : 3 * options.sigma + 1.0; }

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
        if (pa != pb) return std::lexicographical_compare(pa.begin(), pa.end(), pb.begin(), pb.end());
        return a.query < b.query;
      });
      double w = 0;
      for (const auto& x : v) w += std::exp(-0.5 * static_cast<double>(x.distance) * x.distance);
      if (w >= o.min_vote_weight) ranked.push_back({w, model});
    }
    std::sort(ranked.begin(), ranked.end(), [&](const auto& a, const auto& b) {
      return a.first != b.first ? a.first > b.first : names[a.second] < names[b.second];
    });
    const size_t consider = std::min(ranked.size(), static_cast<size_t>(o.max_models > 0 ? o.max_models : std::max(4 * o.top_k, 64)));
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
  void Hypotheses(std::uint32_t model, const std::vector<Vote>& v, size_t n_query, int minimal, const QueryOptions& o,
                  Fit&& fit) const {
    using Pairs = std::vector<std::pair<std::uint32_t, int>>;
    for (size_t h = 0; h < std::min(v.size(), static_cast<size_t>(o.max_hypotheses_per_model)); ++h) {
      const Entry& e = entries[v[h].entry];
      Pairs pairs;
      for (int k = 0; k < gsize; ++k) pairs.push_back({e.p[static_cast<size_t>(k)], v[h].query[static_cast<size_t>(k)]});
      fit(pairs);
    }
    const Pairs top = TopPairs(model, v, n_query);
    if (static_cast<int>(top.size()) < minimal + 1) return;
    std::mt19937 sampler(ModelSeed(model, 7u));
    for (int it = 0; it < o.max_hypotheses_per_model; ++it) fit(Sample(top, minimal, sampler));
  }

  // `minimal` distinct pairs of `top`, drawn at random.
  static std::vector<std::pair<std::uint32_t, int>> Sample(const std::vector<std::pair<std::uint32_t, int>>& top, int minimal,
                                                           std::mt19937& sampler) {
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
  std::vector<std::pair<std::uint32_t, int>> TopPairs(std::uint32_t model, const std::vector<Vote>& v, size_t n_query) const {
    using Pairs = std::vector<std::pair<std::uint32_t, int>>;
    const size_t np = num_points[model];
    std::vector<double> pair_votes(np * n_query, 0.0);  // dense: model point × query point
    for (const auto& x : v) {
      const double w = std::exp(-0.5 * static_cast<double>(x.distance) * x.distance);
      const Entry& e = entries[x.entry];
      for (int k = 0; k < gsize; ++k)
        pair_votes[e.p[static_cast<size_t>(k)] * n_query + static_cast<size_t>(x.query[static_cast<size_t>(k)])] += w;
    }
    std::vector<std::pair<double, std::pair<std::uint32_t, int>>> pv;
    for (size_t i = 0; i < pair_votes.size(); ++i)
      if (pair_votes[i] > 0) pv.push_back({pair_votes[i], {static_cast<std::uint32_t>(i / n_query), static_cast<int>(i % n_query)}});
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

  static void Finish(std::vector<RecognitionMatch>& matches, long hypotheses, const QueryOptions& o, QueryResult& r) {
    const double threshold = o.accept_log_lr + std::log(std::max<long>(1, hypotheses));
    for (auto& mt : matches) mt.accepted = mt.score > threshold;
    // Ties (e.g. models no hypothesis supports, score 0) go to the name: the order is the same in
    // every index that holds the models (shards of one library).
    std::sort(matches.begin(), matches.end(),
              [](const auto& x, const auto& y) { return x.score != y.score ? x.score > y.score : x.name < y.name; });
    if (matches.size() > static_cast<size_t>(o.top_k)) matches.resize(static_cast<size_t>(o.top_k));
    r.matches = matches;
    r.hypotheses = hypotheses;
    r.status = "ok";
  }
};

namespace {

// Uniform grid over 2D points for nearest-neighbour look-ups within a radius.
class PointGrid {
 public:
  PointGrid(const Vector2dList& p, double radius) : p_(p), r_(radius) {
    for (size_t i = 0; i < p.size(); ++i) {
      if (!std::isfinite(p[i].x()) || !std::isfinite(p[i].y())) continue;
      grid_[Key(Cell(p[i].x()), Cell(p[i].y()))].push_back(static_cast<int>(i));
      if (n_ == 0) lo_ = hi_ = p[i];
      lo_ = lo_.cwiseMin(p[i]);
      hi_ = hi_.cwiseMax(p[i]);
      ++n_;
    }
  }
  int Nearest(const Eigen::Vector2d& z) const {
    const long cx = Cell(z.x()), cy = Cell(z.y());
    int best = -1;
    double bd = r_ * r_;
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy) {
        const auto it = grid_.find(Key(cx + dx, cy + dy));
        if (it == grid_.end()) continue;
        for (int i : it->second) {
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
  long Cell(double v) const { return static_cast<long>(std::floor(v / r_)); }
  static std::uint64_t Key(long x, long y) {
    return (static_cast<std::uint64_t>(x + (1l << 30)) << 32) ^ static_cast<std::uint64_t>(y + (1l << 30));
  }
  const Vector2dList& p_;
  double r_;
  size_t n_ = 0;
  Eigen::Vector2d lo_ = Eigen::Vector2d::Zero(), hi_ = Eigen::Vector2d::Zero();
  std::unordered_map<std::uint64_t, std::vector<int>> grid_;
};

double LogLikelihoodRatio(int k_in, int n_visible, int fitted, double p1, double p0) {
  // The points the hypothesis was fitted to are inliers by construction: they are not evidence,
  // so they are left out of both counts.
  const int k_ev = std::max(0, k_in - fitted), n_ev = std::max(k_ev, n_visible - fitted);
  return k_ev * std::log(p1 / p0) + (n_ev - k_ev) * std::log((1 - p1) / (1 - p0));
}

// Normalised linear estimate of the 4×4 H with x_c ∼ P_c H X for observations (camera c, X, x):
// two rows of [x]ₓ P_c H X = 0 per observation (model points and images Hartley-normalised).
Eigen::Matrix4d SpaceHomographyFromImages(const Matrix34dList& P, const std::vector<std::tuple<int, Eigen::Vector3d, Eigen::Vector2d>>& obs) {
  STRATVIEW_CHECK(obs.size() >= 8, "too few observations for a projective map of space");
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& o : obs) c += std::get<1>(o);
  c /= static_cast<double>(obs.size());
  double d = 0;
  for (const auto& o : obs) d += (std::get<1>(o) - c).norm();
  d /= static_cast<double>(obs.size());
  STRATVIEW_CHECK(d > 0, "degenerate configuration: the model points coincide");
  Eigen::Matrix4d N = Eigen::Matrix4d::Identity();
  N.topLeftCorner<3, 3>() *= std::sqrt(3.0) / d;
  N.topRightCorner<3, 1>() = -std::sqrt(3.0) / d * c;
  std::vector<Vector3dList> per_camera(P.size());
  for (const auto& o : obs) per_camera[static_cast<size_t>(std::get<0>(o))].push_back(std::get<2>(o).homogeneous());
  std::vector<Eigen::Matrix3d> T(P.size(), Eigen::Matrix3d::Identity());
  std::vector<Matrix3x4d> Pn(P.size());
  for (size_t k = 0; k < P.size(); ++k) {
    if (per_camera[k].size() >= 2) T[k] = HartleyNormalization(per_camera[k]);
    Pn[k] = T[k] * P[k];
    Pn[k] /= Pn[k].norm();
  }
  Eigen::MatrixXd A(2 * static_cast<Eigen::Index>(obs.size()), 16);
  Eigen::Index row = 0;
  for (const auto& o : obs) {
    const size_t k = static_cast<size_t>(std::get<0>(o));
    const Eigen::Vector2d x = (T[k] * std::get<2>(o).homogeneous()).hnormalized();
    const Eigen::Vector4d X = N * std::get<1>(o).homogeneous();
    // (P H X)_i = Σ_ab P_ia H_ab X_b: the coefficient of H_ab is P_ia X_b.
    Eigen::Matrix<double, 3, 16> J;
    for (int i = 0; i < 3; ++i)
      for (int a = 0; a < 4; ++a) J.block<1, 4>(i, 4 * a) = Pn[k](i, a) * X.transpose();
    A.row(row++) = x.x() * J.row(2) - J.row(0);
    A.row(row++) = x.y() * J.row(2) - J.row(1);
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const Eigen::VectorXd sv = svd.singularValues();
  STRATVIEW_CHECK(sv(14) > 1e-10 * sv(0), "degenerate configuration for a projective map of space");
  const Eigen::VectorXd h = svd.matrixV().col(15);
  Eigen::Matrix4d H;
  for (int a = 0; a < 4; ++a) H.row(a) = h.segment<4>(4 * a).transpose();
  H = H * N;
  return H / H.norm();
}

}  // namespace

InvariantIndex::InvariantIndex(const IndexOptions& o) : impl_(std::make_unique<Impl>()) {
  CodeDimension(o.level, o.kind, o.group);
  IndexOptions r = o;
  r.group = GroupSize(o.kind, o.level, o.group);
  if (r.neighbours == 0) r.neighbours = DefaultNeighbours(o.kind, r.group);
  if (o.kind == IndexKind::plane && r.group == 5)
    Groups(Vector2dList{}, r.neighbours);  // validates neighbours
  else if (o.kind == IndexKind::plane)
    SixGroups(Vector2dList{}, r.neighbours);
  else
    Groups(Vector3dList{}, r.neighbours);
  CheckPositive(o.sigma, "sigma");
  impl_->options = r;
  impl_->dims = CodeDimension(o.level, o.kind, r.group);
  impl_->pdim = o.kind == IndexKind::plane ? 2 : 3;
  impl_->gsize = r.group;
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
             impl_->coords.size() * sizeof(double) + impl_->node_box.size() * sizeof(std::uint16_t);
  for (const auto& kv : impl_->hash) b += sizeof(kv) + kv.second.size() * sizeof(std::uint32_t);
  return b;
}

namespace {

template <typename List>
void CheckNewModel(const std::vector<std::string>& names, bool built, const std::string& name, const List& pts, size_t need) {
  STRATVIEW_CHECK(!built, "the index is built: models cannot be added any more");
  STRATVIEW_CHECK(!name.empty(), "a model needs a name");
  STRATVIEW_CHECK(std::find(names.begin(), names.end(), name) == names.end(), "duplicate model name '" << name << "'");
  STRATVIEW_CHECK(pts.size() >= need, "model '" << name << "' has " << pts.size() << " points; at least " << need << " are needed");
  for (const auto& p : pts) CheckFinite(p, "model point");
}

}  // namespace

void InvariantIndex::AddModel(const std::string& name, const Vector2dList& pts) {
  STRATVIEW_CHECK(impl_->options.kind == IndexKind::plane, "a space index takes 3D model points (N × 3)");
  CheckNewModel(impl_->names, impl_->built, name, pts, static_cast<size_t>(impl_->gsize));
  impl_->names.push_back(name);
  impl_->first_point.push_back(impl_->num_points_total());
  impl_->num_points.push_back(pts.size());
  for (const auto& p : pts) impl_->coords.insert(impl_->coords.end(), {p.x(), p.y()});
}

void InvariantIndex::AddModel(const std::string& name, const Vector3dList& pts) {
  STRATVIEW_CHECK(impl_->options.kind == IndexKind::space, "a plane index takes 2D model points (N × 2)");
  CheckNewModel(impl_->names, impl_->built, name, pts, 6);
  impl_->names.push_back(name);
  impl_->first_point.push_back(impl_->num_points_total());
  impl_->num_points.push_back(pts.size());
  for (const auto& p : pts) impl_->coords.insert(impl_->coords.end(), {p.x(), p.y(), p.z()});
}

void InvariantIndex::Build() {
  Impl& m = *impl_;
  STRATVIEW_CHECK(!m.built, "the index is already built");
  STRATVIEW_CHECK(!m.names.empty(), "the index has no models");
  std::vector<float> raw;
  std::vector<Entry> entries;
  std::vector<int> order;
  const bool plane = m.options.kind == IndexKind::plane;
  auto add = [&](size_t mi, const auto& g, const auto& pts) {
    std::remove_cv_t<std::remove_reference_t<decltype(pts)>> sub;
    for (int i : g) sub.push_back(pts[static_cast<size_t>(i)]);
    Eigen::VectorXd c;
    try {
      c = GroupCode(sub, m.options.level, &order);
    } catch (const std::invalid_argument&) {
      return;  // degenerate group (collinear / coplanar points): no code
    }
    for (int d = 0; d < m.dims; ++d) raw.push_back(static_cast<float>(c(d)));
    Entry e{static_cast<std::uint32_t>(mi), {}};
    for (int k = 0; k < m.gsize; ++k) e.p[static_cast<size_t>(k)] = static_cast<std::uint32_t>(g[static_cast<size_t>(order[static_cast<size_t>(k)])]);
    entries.push_back(e);
  };
  for (size_t mi = 0; mi < m.names.size(); ++mi) {
    if (plane) {
      const Vector2dList pts = m.Plane(mi);
      if (m.gsize == 5)
        for (const auto& g : Groups(pts, m.options.neighbours)) add(mi, g, pts);
      else
        for (const auto& g : SixGroups(pts, m.options.neighbours)) add(mi, g, pts);
    } else {
      const Vector3dList pts = m.Space(mi);
      const Vector3dList grouping = m.options.level == Stratum::affine ? Whitened(pts) : pts;
      for (const auto& g : Groups(grouping, m.options.neighbours)) add(mi, g, pts);
    }
  }
  STRATVIEW_CHECK(!entries.empty(), "no model gave a single non-degenerate group");
  std::vector<std::uint32_t> perm(entries.size());
  std::iota(perm.begin(), perm.end(), 0u);
  m.MakeExtent(raw.data(), entries.size());
  m.BuildTree(perm, 0, perm.size(), raw);
  m.codes.resize(raw.size());
  m.entries.resize(entries.size());
  for (size_t i = 0; i < perm.size(); ++i) {
    std::copy_n(raw.begin() + static_cast<long>(perm[i]) * m.dims, m.dims, m.codes.begin() + static_cast<long>(i) * m.dims);
    m.entries[i] = entries[perm[i]];
  }
  // Plane: the tolerance box (±3σ) of a typical code, σ propagated at the index's noise on a
  // sample of groups (kept in the file for information; the hash bins are quantiles). Space
  // queries propagate image noise through triangulation, so a model-frame value means nothing.
  if (plane) {
    std::vector<double> s0, s1;
    for (size_t i = 0; i < m.entries.size() && s0.size() < 200; i += std::max<size_t>(1, m.entries.size() / 200)) {
      const Entry& e = m.entries[i];
      const Vector2dList pts = m.Plane(e.model);
      Vector2dList five;
      for (int k = 0; k < m.gsize; ++k) five.push_back(pts[e.p[static_cast<size_t>(k)]]);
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
  }
  m.BuildBounds();
  if (m.options.structure == IndexStructure::hash) m.BuildHash();
  m.built = true;
}

const char* QueryStageName(QueryStage s) {
  switch (s) {
    case QueryStage::census:
      return "census";
    case QueryStage::votes:
      return "votes";
    case QueryStage::full:
      break;
  }
  return "full";
}

QueryStage QueryStageFromName(const std::string& name) {
  for (const QueryStage s : {QueryStage::full, QueryStage::census, QueryStage::votes})
    if (name == QueryStageName(s)) return s;
  ThrowInvalid("query stage must be full, census or votes, got '" + name + "'");
}

void QueryOptions::Check() const {
  STRATVIEW_CHECK(top_k > 0, "top_k must be positive");
  STRATVIEW_CHECK(std::isfinite(tolerance_sigmas) && tolerance_sigmas > 0, "tolerance_sigmas must be positive");
  STRATVIEW_CHECK(std::isfinite(inlier_px) && inlier_px >= 0, "inlier_px must be ≥ 0 (0: 3·sigma + 1 px)");
  STRATVIEW_CHECK(detection_probability > 0 && detection_probability < 1, "detection_probability must lie in (0, 1)");
  STRATVIEW_CHECK(std::isfinite(accept_log_lr), "accept_log_lr must be finite");
  STRATVIEW_CHECK(max_hypotheses_per_model >= 0 && max_votes_per_code >= 0 && max_hits_per_code >= 0 && max_models >= 0 &&
                      min_points >= 0 && query_neighbours >= 0,
                  "max_hypotheses_per_model, max_votes_per_code, max_hits_per_code, max_models, min_points and "
                  "query_neighbours must be ≥ 0");
  STRATVIEW_CHECK(std::isfinite(min_vote_weight) && min_vote_weight >= 0, "min_vote_weight must be finite and ≥ 0");
  for (const double l : code_vote_limits) STRATVIEW_CHECK(!std::isnan(l), "code_vote_limits must not hold NaN");
}

QueryResult InvariantIndex::Query(const Vector2dList& q, const QueryOptions& o) const {
  const Impl& m = *impl_;
  STRATVIEW_CHECK(m.options.kind == IndexKind::plane,
                  "a space index is queried with a SpaceQuery (3D points, cameras, observations)");
  STRATVIEW_CHECK(m.built, "build() the index before querying it");
  o.Check();
  for (const auto& p : q) CheckFinite(p, "query point");
  QueryResult r;
  if (static_cast<int>(q.size()) < std::max(m.gsize, o.min_points)) {
    r.status = "too few query points (" + std::to_string(q.size()) + "; at least " +
               std::to_string(std::max(m.gsize, o.min_points)) + ")";
    return r;
  }
  // Codes of the query groups with their propagated tolerances.
  const Stratum level = m.options.level;
  Impl::Votes votes;
  std::vector<std::uint32_t> hits;
  std::vector<int> order;
  const int qn = o.query_neighbours > 0 ? o.query_neighbours : m.options.neighbours;
  auto cast = [&](const auto& g) {
    Vector2dList sub;
    for (const int i : g) sub.push_back(q[static_cast<size_t>(i)]);
    CodeBox b;
    try {
      b = PlaneBox(sub, level, m.options.sigma, o.tolerance_sigmas, &order);  // and the canonical labelling
    } catch (const std::invalid_argument&) {
      return;
    }
    m.CastGroup(b, g, order, o, votes, hits, r);
  };
  if (m.gsize == 5)
    for (const auto& g : Groups(q, qn)) cast(g);
  else
    for (const auto& g : SixGroups(q, qn)) cast(g);
  if (r.query_codes == 0) {
    r.status = "no non-degenerate group in the query";
    return r;
  }
  STRATVIEW_CHECK(o.code_vote_limits.empty() || o.code_vote_limits.size() == static_cast<size_t>(r.query_codes),
                  "code_vote_limits holds " << o.code_vote_limits.size() << " limits, the query has " << r.query_codes
                                            << " codes");
  if (o.stage == QueryStage::census) {
    r.status = "ok";
    return r;
  }
  const std::vector<std::uint32_t> models = m.Rank(votes, o, r);
  if (o.stage == QueryStage::votes) {
    r.status = "ok";
    return r;
  }
  const double radius = m.InlierRadius(o);
  const PointGrid grid(q, radius), wide(q, 3 * radius);
  const double p0 = grid.Density();
  const double p1 = std::max(p0 + 1e-6, o.detection_probability);

  long hypotheses = 0;
  std::vector<RecognitionMatch> matches;
  for (const std::uint32_t model : models) {
    const Vector2dList mp = m.Plane(model);
    RecognitionMatch best = m.NewMatch(model, votes.at(model).size());
    double best_sse = std::numeric_limits<double>::infinity();
    Vector3dList best_a, best_b;  // the best hypothesis's inlier correspondences
    // The model points T maps inside the query's extent (n_visible) and their nearest query points
    // within the inlier radius, one-to-one (ia ↔ ib; sse their squared distances).
    auto match = [&](const Eigen::Matrix3d& T, Vector3dList& ia, Vector3dList& ib, int& n_visible, double& sse,
                     const PointGrid& grid) {
      n_visible = 0;
      sse = 0;
      std::vector<char> used(q.size(), 0);  // one-to-one: a query point supports one model point
      for (const auto& p : mp) {
        const Eigen::Vector3d y = T * p.homogeneous();
        if (!(std::abs(y(2)) > 1e-12)) continue;
        const Eigen::Vector2d z = y.hnormalized();
        if (!grid.Inside(z)) continue;
        ++n_visible;
        const int j = grid.Nearest(z);
        if (j >= 0 && !used[static_cast<size_t>(j)]) {
          used[static_cast<size_t>(j)] = 1;
          sse += (q[static_cast<size_t>(j)] - z).squaredNorm();
          ia.push_back(p.homogeneous());
          ib.push_back(q[static_cast<size_t>(j)].homogeneous());
        }
      }
      return static_cast<int>(ia.size());
    };
    auto evaluate = [&](Eigen::Matrix3d T) {
      ++hypotheses;
      for (int pass = 0; pass < 3; ++pass) {  // score, refine on the inliers, rescore, refine, rescore
        Vector3dList ia, ib;
        int n_visible = 0;
        double sse = 0;
        const int k_in = match(T, ia, ib, n_visible, sse, grid);
        const double llr = LogLikelihoodRatio(k_in, n_visible, 5, p1, p0);
        if (llr > best.score || (llr == best.score && sse < best_sse)) {  // ties: the smaller residual
          best_sse = sse;
          best.score = llr;
          best.transform = T;
          best.inliers = k_in;
          best_a = ia;
          best_b = ib;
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
    auto fit = [&](const std::vector<std::pair<std::uint32_t, int>>& pairs) {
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
    const int minimal = level == Stratum::projective ? 4 : level == Stratum::affine ? 3 : 2;
    m.Hypotheses(model, votes.at(model), q.size(), minimal, o, fit);
    // The score is the best hypothesis's evidence; the reported transform is the least-squares
    // fit to its inliers (the hypothesis itself may gain likelihood by mapping unmatched model
    // points out of the query's extent, which biases it).
    if (best_a.size() >= 6) {
      try {
        best.transform = EstimateTransform2D(best_a, best_b, level);
      } catch (const std::invalid_argument&) {
      }
    }
    // A plane and its image are related by a homography whatever the index level: the reported
    // transform is the homography fitted to the matches of the current map within three times
    // the inlier radius — first the level's map, then each new homography while the matches grow —
    // and finally to its matches within the inlier radius. (A perspective view is affine only
    // locally: the level's inliers may cover a band only, and the matches grow outwards.)
    if (o.homography_pose && level != Stratum::projective && best_a.size() >= 8) {
      // Start: the map with the most matches among the level's and homographies of 4-pair
      // samples of the model's most voted pairs (local groups match under perspective too, so
      // those pairs cover the model where the level's map does not).
      auto matches_of = [&](const Eigen::Matrix3d& T, const PointGrid& g) {
        std::pair<Vector3dList, Vector3dList> ab;
        int n_visible = 0;
        double sse = 0;
        match(T, ab.first, ab.second, n_visible, sse, g);
        return ab;
      };
      Eigen::Matrix3d T = best.transform;
      size_t most = matches_of(T, wide).first.size();
      const auto top = m.TopPairs(model, votes.at(model), q.size());
      std::mt19937 sampler(m.ModelSeed(model, 3u));
      for (int it = 0; top.size() >= 6 && it < 64; ++it) {
        Vector3dList a, b;
        for (const auto& [mi, qi] : Impl::Sample(top, 4, sampler)) {
          a.push_back(mp[mi].homogeneous());
          b.push_back(q[static_cast<size_t>(qi)].homogeneous());
        }
        try {
          const Eigen::Matrix3d H = EstimateTransform2D(a, b, Stratum::projective);
          const size_t n = matches_of(H, wide).first.size();
          if (n > most) {
            most = n;
            T = H;
          }
        } catch (const std::invalid_argument&) {
        }
      }
      size_t matched = 0;
      for (int pass = 0; pass < 8; ++pass) {
        const auto [na, nb] = matches_of(T, wide);
        if (na.size() < 8 || (pass > 0 && na.size() <= matched)) break;
        try {
          T = EstimateTransform2D(na, nb, Stratum::projective);
        } catch (const std::invalid_argument&) {
          break;
        }
        matched = na.size();
      }
      const auto [na, nb] = matches_of(T, grid);
      if (matched > 0 && na.size() >= 8) {
        try {
          best.transform = EstimateTransform2D(na, nb, Stratum::projective);
        } catch (const std::invalid_argument&) {
        }
      }
    }
    if (std::isfinite(best.score)) matches.push_back(best);
  }
  Impl::Finish(matches, hypotheses, o, r);
  return r;
}

QueryResult InvariantIndex::Query(const SpaceQuery& sq, const QueryOptions& o) const {
  const Impl& m = *impl_;
  STRATVIEW_CHECK(m.options.kind == IndexKind::space, "a plane index is queried with 2D points");
  STRATVIEW_CHECK(m.built, "build() the index before querying it");
  o.Check();
  const size_t n = sq.points.size(), nc = sq.cameras.size();
  STRATVIEW_CHECK(nc >= 1, "a space query needs at least one camera (verification projects the model)");
  STRATVIEW_CHECK(sq.observations.size() == nc, "observations must hold one list per camera (" << nc << " cameras, "
                                                                                            << sq.observations.size() << " lists)");
  for (size_t c = 0; c < nc; ++c) {
    CheckFinite(sq.cameras[c], "camera");
    STRATVIEW_CHECK(sq.observations[c].size() == n, "observations of camera " << c << " have " << sq.observations[c].size()
                                                                              << " entries for " << n << " points");
    for (const auto& x : sq.observations[c])
      STRATVIEW_CHECK(std::isfinite(x.x()) == std::isfinite(x.y()), "an observation must have both coordinates or none (NaN)");
  }
  for (const auto& X : sq.points) CheckFinite(X, "query point");
  QueryResult r;
  // Points with ≥ 2 observations: their code covariance comes from the image noise through triangulation.
  std::vector<int> usable;
  std::vector<std::vector<int>> seen(n);
  for (size_t i = 0; i < n; ++i) {
    for (size_t c = 0; c < nc; ++c)
      if (std::isfinite(sq.observations[c][i].x())) seen[i].push_back(static_cast<int>(c));
    if (seen[i].size() >= 2) usable.push_back(static_cast<int>(i));
  }
  const int need = std::max(6, o.min_points);
  if (static_cast<int>(usable.size()) < need) {
    r.status = "too few query points seen in two views (" + std::to_string(usable.size()) + "; at least " +
               std::to_string(need) + ")";
    return r;
  }
  const Stratum level = m.options.level;
  const int qn = o.query_neighbours > 0 ? o.query_neighbours : m.options.neighbours;
  std::vector<std::array<int, 6>> groups;
  if (level == Stratum::projective) {
    // A projective frame has no meaningful distances: neighbours in the first camera's image.
    Vector2dList z;
    for (int i : usable) {
      const Eigen::Vector3d y = sq.cameras[0] * sq.points[static_cast<size_t>(i)];
      z.push_back(std::abs(y(2)) > 1e-12 * y.norm() ? Eigen::Vector2d(y.hnormalized()) : Eigen::Vector2d(1e12, 1e12));
    }
    groups = NearestGroups<6>(z, qn);
  } else {
    Vector3dList z;
    for (int i : usable) {
      const Eigen::Vector4d& X = sq.points[static_cast<size_t>(i)];
      STRATVIEW_CHECK(std::abs(X(3)) > 1e-12 * X.norm(), "a query at the " << StratumName(level) << " level needs finite points");
      z.push_back(X.hnormalized());
    }
    groups = NearestGroups<6>(level == Stratum::affine ? Whitened(z) : z, qn);
  }
  // Each usable point triangulated from (at most three of) its observations, with the covariance
  // of its homogeneous (unit) vector from σ on each image coordinate (first order, numeric); a
  // group's code covariance follows by the chain rule through the block-diagonal point covariances.
  std::vector<Eigen::Vector4d> tri(n, Eigen::Vector4d::Zero());
  std::vector<Eigen::Matrix4d> tri_cov(n, Eigen::Matrix4d::Zero());
  std::vector<char> tri_ok(n, 0);
  for (int i : usable) {
    const auto& vs = seen[static_cast<size_t>(i)];
    const size_t nv = std::min<size_t>(3, vs.size());
    Matrix34dList Ps;
    Eigen::VectorXd x(2 * static_cast<Eigen::Index>(nv));
    for (size_t k = 0; k < nv; ++k) {
      Ps.push_back(sq.cameras[static_cast<size_t>(vs[k])]);
      x.segment<2>(2 * static_cast<Eigen::Index>(k)) = sq.observations[static_cast<size_t>(vs[k])][static_cast<size_t>(i)];
    }
    try {
      const Eigen::Vector4d X0 = TriangulatePointUnchecked(Ps, [&] {
        Vector3dList xs;
        for (size_t k = 0; k < nv; ++k) xs.push_back(x.segment<2>(2 * static_cast<Eigen::Index>(k)).homogeneous());
        return xs;
      }());
      const Uncertain u = PropagateCovariance(
          [&](const Eigen::VectorXd& v) {
            Vector3dList xs;
            for (size_t k = 0; k < nv; ++k) xs.push_back(v.segment<2>(2 * static_cast<Eigen::Index>(k)).homogeneous());
            Eigen::Vector4d X = TriangulatePointUnchecked(Ps, xs);
            if (X.dot(X0) < 0) X = -X;  // one sign, so the numeric derivative is continuous
            return Eigen::VectorXd(X);
          },
          x, IsotropicCovariance(static_cast<int>(x.size()), m.options.sigma));
      tri[static_cast<size_t>(i)] = u.value;
      tri_cov[static_cast<size_t>(i)] = u.covariance;
      tri_ok[static_cast<size_t>(i)] = 1;
    } catch (const std::invalid_argument&) {
    }
  }
  Impl::Votes votes;
  std::vector<std::uint32_t> hits;
  std::vector<int> order;
  for (auto& g : groups) {
    for (int& i : g) i = usable[static_cast<size_t>(i)];
    Vector4dList X;
    bool ok = true;
    for (int i : g) {
      X.push_back(sq.points[static_cast<size_t>(i)]);
      ok = ok && tri_ok[static_cast<size_t>(i)];
    }
    if (!ok) continue;
    Eigen::VectorXd x(24);
    Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(24, 24);
    for (int k = 0; k < 6; ++k) {
      x.segment<4>(4 * k) = tri[static_cast<size_t>(g[static_cast<size_t>(k)])];
      cov.block<4, 4>(4 * k, 4 * k) = tri_cov[static_cast<size_t>(g[static_cast<size_t>(k)])];
    }
    // The box about the code of the query's points (the covariance of its values is that of
    // their re-triangulation from the observations, whose codes differ from the points' own).
    CodeBox b;
    try {
      const std::vector<double> at = SpaceValues(X, level, &order);
      Uncertain raw = PropagateCovariance(
          [&](const Eigen::VectorXd& v) {
            Vector4dList T;
            for (int k = 0; k < 6; ++k) T.push_back(v.segment<4>(4 * k));
            return AsVector(SpaceValues(T, level, nullptr));
          },
          x, cov);
      raw.value = AsVector(at);
      b = SortedBox(raw, o.tolerance_sigmas);
    } catch (const std::invalid_argument&) {
      continue;
    }
    m.CastGroup(b, g, order, o, votes, hits, r);
  }
  if (r.query_codes == 0) {
    r.status = "no non-degenerate group in the query";
    return r;
  }
  STRATVIEW_CHECK(o.code_vote_limits.empty() || o.code_vote_limits.size() == static_cast<size_t>(r.query_codes),
                  "code_vote_limits holds " << o.code_vote_limits.size() << " limits, the query has " << r.query_codes
                                            << " codes");
  if (o.stage == QueryStage::census) {
    r.status = "ok";
    return r;
  }
  const std::vector<std::uint32_t> models = m.Rank(votes, o, r);
  if (o.stage == QueryStage::votes) {
    r.status = "ok";
    return r;
  }
  const double radius = m.InlierRadius(o);
  std::vector<PointGrid> grids;
  double p0 = 0;
  for (size_t c = 0; c < nc; ++c) {
    grids.emplace_back(sq.observations[c], radius);
    p0 = std::max(p0, grids.back().Density());
  }
  p0 = std::max(p0, 1e-9);
  const double p1 = std::max(p0 + 1e-6, o.detection_probability);
  const double r2 = radius * radius;

  long hypotheses = 0;
  std::vector<RecognitionMatch> matches;
  for (const std::uint32_t model : models) {
    const Vector3dList mp = m.Space(model);
    RecognitionMatch best = m.NewMatch(model, votes.at(model).size());
    double best_sse = std::numeric_limits<double>::infinity();
    using Pairs = std::vector<std::pair<std::uint32_t, int>>;
    Pairs best_pairs;
    // The map of the level from (model point, query point) pairs: projective — linear in H from
    // the query's image observations (the query frame's 3D coordinates carry no metric);
    // affine/similarity — from the query's 3D points.
    auto estimate = [&](const Pairs& pairs) {
      if (level == Stratum::projective) {
        std::vector<std::tuple<int, Eigen::Vector3d, Eigen::Vector2d>> obs;
        for (const auto& [mi, qi] : pairs)
          for (int c : seen[static_cast<size_t>(qi)]) obs.emplace_back(c, mp[mi], sq.observations[static_cast<size_t>(c)][static_cast<size_t>(qi)]);
        return SpaceHomographyFromImages(sq.cameras, obs);
      }
      Vector4dList a, b;
      for (const auto& [mi, qi] : pairs) {
        a.push_back(mp[mi].homogeneous());
        b.push_back(sq.points[static_cast<size_t>(qi)]);
      }
      return EstimateTransform3D(a, b, level);
    };
    auto evaluate = [&](Eigen::Matrix4d H) {
      ++hypotheses;
      for (int pass = 0; pass < 3; ++pass) {
        Pairs inl;
        int n_visible = 0, k_in = 0;
        double sse = 0;
        std::vector<char> used(n, 0);
        for (size_t mi = 0; mi < mp.size(); ++mi) {
          const Eigen::Vector4d Y = H * mp[mi].homogeneous();
          bool visible = false;
          int found = -1;
          for (size_t c = 0; c < nc && found < 0; ++c) {
            const Eigen::Vector3d y = sq.cameras[c] * Y;
            if (!(std::abs(y(2)) > 1e-12 * y.norm())) continue;
            const Eigen::Vector2d z = y.hnormalized();
            if (!grids[c].Inside(z)) continue;
            visible = true;
            const int j = grids[c].Nearest(z);
            if (j < 0 || used[static_cast<size_t>(j)]) continue;
            // Every observation of the query point must agree with the projection.
            double e = 0;
            bool ok = true;
            for (int c2 : seen[static_cast<size_t>(j)]) {
              const Eigen::Vector3d y2 = sq.cameras[static_cast<size_t>(c2)] * Y;
              const double d = std::abs(y2(2)) > 1e-12 * y2.norm()
                                   ? (y2.hnormalized() - sq.observations[static_cast<size_t>(c2)][static_cast<size_t>(j)]).squaredNorm()
                                   : std::numeric_limits<double>::infinity();
              if (!(d <= r2)) {
                ok = false;
                break;
              }
              e += d;
            }
            if (ok) {
              found = j;
              sse += e;
            }
          }
          if (visible) ++n_visible;
          if (found >= 0) {
            used[static_cast<size_t>(found)] = 1;
            ++k_in;
            inl.push_back({static_cast<std::uint32_t>(mi), found});
          }
        }
        const double llr = LogLikelihoodRatio(k_in, n_visible, 6, p1, p0);
        if (llr > best.score || (llr == best.score && sse < best_sse)) {
          best_sse = sse;
          best.score = llr;
          best.transform3d = H;
          best.inliers = k_in;
          best_pairs = inl;
        }
        if (pass < 2) {
          if (inl.size() < 7) break;
          try {
            H = estimate(inl);
          } catch (const std::invalid_argument&) {
            break;
          }
        }
      }
    };
    auto fit = [&](const Pairs& pairs) {
      Eigen::Matrix4d H;
      try {
        H = estimate(pairs);
      } catch (const std::invalid_argument&) {
        return;  // degenerate sample
      }
      evaluate(H);
    };
    const int minimal = level == Stratum::projective ? 5 : level == Stratum::affine ? 4 : 3;
    m.Hypotheses(model, votes.at(model), n, minimal, o, fit);
    if (best_pairs.size() >= 7) {  // the least-squares map on the best hypothesis's inliers (as for planes)
      try {
        best.transform3d = estimate(best_pairs);
      } catch (const std::invalid_argument&) {
      }
    }
    best.camera = sq.cameras[0] * best.transform3d;
    if (std::isfinite(best.score)) matches.push_back(best);
  }
  Impl::Finish(matches, hypotheses, o, r);
  return r;
}

std::vector<std::uint32_t> InvariantIndex::Candidates(const Eigen::VectorXd& code, const Eigen::VectorXd& tol,
                                                      size_t closest, size_t max_hits) const {
  const Impl& m = *impl_;
  STRATVIEW_CHECK(m.built, "build() the index before looking codes up");
  STRATVIEW_CHECK(code.size() == m.dims && tol.size() == m.dims, "code and tolerance must have " << m.dims << " entries");
  STRATVIEW_CHECK(code.allFinite() && tol.allFinite() && (tol.array() > 0).all(),
                  "code and tolerance must be finite, the tolerance positive");
  return Candidates(CodeBox{code, code - tol, code + tol, tol}, closest, max_hits);
}

std::vector<std::uint32_t> InvariantIndex::Candidates(const CodeBox& b, size_t closest, size_t max_hits) const {
  const Impl& m = *impl_;
  STRATVIEW_CHECK(m.built, "build() the index before looking codes up");
  STRATVIEW_CHECK(b.code.size() == m.dims && b.lo.size() == m.dims && b.hi.size() == m.dims,
                  "code and box must have " << m.dims << " entries");
  STRATVIEW_CHECK(b.code.allFinite() && b.lo.allFinite() && b.hi.allFinite() && (b.lo.array() <= b.code.array()).all() &&
                      (b.code.array() <= b.hi.array()).all() && (b.lo.array() < b.hi.array()).all(),
                  "code and box must be finite, lo ≤ code ≤ hi and lo < hi");
  std::vector<std::uint32_t> hits;
  std::vector<std::pair<double, std::uint32_t>> scored;
  if (!m.Closest(b.code, Impl::HalfWidth(b), b.lo, b.hi, closest, max_hits, hits, scored, false)) return {};
  if (closest == 0) return hits;
  std::sort(scored.begin(), scored.end());
  std::vector<std::uint32_t> out;
  for (const auto& x : scored) out.push_back(x.second);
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
  w.Put<std::uint32_t>(static_cast<std::uint32_t>(m.options.kind));
  w.Put<std::uint32_t>(static_cast<std::uint32_t>(m.options.level));
  w.Put<std::uint32_t>(static_cast<std::uint32_t>(m.dims));
  w.Put<std::uint32_t>(static_cast<std::uint32_t>(m.options.neighbours));
  w.Put<std::uint32_t>(static_cast<std::uint32_t>(m.options.structure));
  w.Put<std::uint64_t>(m.names.size());
  w.Put<std::uint64_t>(m.entries.size());
  w.Put<std::uint64_t>(m.num_points_total());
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
  STRATVIEW_CHECK(version == kVersion || version == 1, path << ": index format version " << version
                                                             << ", this library reads 1 to " << kVersion);
  STRATVIEW_CHECK(Fnv1a(s.data(), s.size() - 8) == stored, path << ": checksum mismatch (corrupted index file)");
  const auto kind = r.Get<std::uint32_t>("kind");
  STRATVIEW_CHECK(kind <= 1, path << ": unknown index kind " << kind);
  IndexOptions o;
  o.kind = static_cast<IndexKind>(kind);
  const auto level = r.Get<std::uint32_t>("level");
  STRATVIEW_CHECK(level <= 2, path << ": bad level " << level);
  o.level = static_cast<Stratum>(level);
  const auto dims = r.Get<std::uint32_t>("dims");
  // A plane index's group size follows from its code dimension (5 or 6 points).
  if (o.kind == IndexKind::plane) o.group = static_cast<int>(dims) == CodeDimension(o.level, o.kind, 6) ? 6 : 5;
  STRATVIEW_CHECK(static_cast<int>(dims) == CodeDimension(o.level, o.kind, o.group), path << ": code dimension mismatch");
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
  STRATVIEW_CHECK(n_points <= s.size() / (8 * static_cast<size_t>(m.pdim)), path << ": point count exceeds the file size");
  m.coords.resize(n_points * static_cast<size_t>(m.pdim));
  for (auto& v : m.coords) v = r.Get<double>("points");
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
  STRATVIEW_CHECK(n_codes <= s.size() / (4 * (1 + static_cast<size_t>(m.gsize))), path << ": entry count exceeds the file size");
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
  if (version == 1) {
    m.leaf = 8;
    m.widest_split = false;
  }
  m.MakeExtent(m.codes.data(), m.size());
  m.BuildBounds();
  if (o.structure == IndexStructure::hash) m.BuildHash();
  m.built = true;
  return idx;
}

}  // namespace stratview
