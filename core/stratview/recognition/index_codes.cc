// The codes of the invariant index (index.h): feature groups, the values their codes sort and
// the canonical labelling, first-order tolerance boxes, code dimensions and names.
#include <ceres/jet.h>

#include <Eigen/Dense>

#include "index_internal.h"
#include "stratview/base/decompositions.h"
#include "stratview/base/homogeneous.h"
#include "stratview/invariants/plane.h"
#include "stratview/invariants/space.h"
#include "stratview/recognition/index.h"

namespace stratview {

using namespace index_internal;

namespace index_internal {

// Plane projective indexes group six points by default (measured on 120 planar models, σ 0.5 /
// 1 px, 20 % clutter and occlusion: recall 0.47 / 0.12 with five, 0.97 / 0.57 with six).
int GroupSize(IndexKind k, Stratum level, int group) {
  return group > 0 ? group : k == IndexKind::plane && level != Stratum::projective ? 5 : 6;
}
int DefaultNeighbours(IndexKind k, int group) {
  return k == IndexKind::plane && group != 6 ? 6 : 7;
}

std::uint64_t Fnv1a(const char* data, size_t n) {
  std::uint64_t h = 1469598103934665603ull;
  for (size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 1099511628211ull;
  }
  return h;
}

double Volume6(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
               const Eigen::Vector3d& d) {
  return std::abs((b - a).dot((c - a).cross(d - a)));
}

// Labelling: the points sorted by their share of the code's terms.
template <size_t N>
void ShareOrder(const std::array<double, N>& share, std::vector<int>* order, size_t n = N) {
  if (!order) return;
  order->resize(n);
  std::iota(order->begin(), order->end(), 0);
  std::stable_sort(order->begin(), order->end(), [&](int a, int b) {
    return share[static_cast<size_t>(a)] < share[static_cast<size_t>(b)];
  });
}

// Affine normalisation: centroid to the origin, second moments to the identity. Two affinely
// related point sets become related by an orthogonal map, so nearest neighbours (the grouping)
// survive an affinity (up to the moments' change under clutter and occlusion).
std::optional<Vector2dList> FlatGroupPlane(const Vector3dList& six, double flat) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : six) mean += p / static_cast<double>(six.size());
  Eigen::MatrixXd C(static_cast<Eigen::Index>(six.size()), 3);
  for (size_t i = 0; i < six.size(); ++i)
    C.row(static_cast<Eigen::Index>(i)) = (six[i] - mean).transpose();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(C, Eigen::ComputeThinV);
  const Eigen::Vector3d s = svd.singularValues();
  if (!(s(2) < flat * s(0)) || !(s(1) > 1e-9 * s(0))) return std::nullopt;
  Vector2dList out;
  for (Eigen::Index i = 0; i < C.rows(); ++i)
    out.emplace_back(C.row(i).dot(svd.matrixV().col(0)), C.row(i).dot(svd.matrixV().col(1)));
  return out;
}

Eigen::VectorXd TaggedSpaceCode(const Eigen::VectorXd& code15) {
  Eigen::VectorXd c = Eigen::VectorXd::Constant(kSpaceLocalDims, kSpaceCodeTag);
  c.head(code15.size()) = code15;
  return c;
}

CodeBox TaggedSpaceBox(const CodeBox& b) {
  // The tag dimensions: ± 0.5 about the tag (never reaching a share ≤ 1), unit scale (a tagged
  // code sits at the tag exactly, so they add nothing to a vote's distance).
  CodeBox t{TaggedSpaceCode(b.code), TaggedSpaceCode(b.lo), TaggedSpaceCode(b.hi),
            TaggedSpaceCode(b.sd)};
  const Eigen::Index k = b.code.size(), rest = kSpaceLocalDims - k;
  t.lo.tail(rest).array() -= 0.5;
  t.hi.tail(rest).array() += 0.5;
  t.sd.tail(rest).setOnes();
  return t;
}

double LocalAffineSigma(const Vector2dList& group, double sigma, double rho) {
  double r2 = 0;
  for (const auto& x : group) r2 = std::max(r2, (x - group[0]).squaredNorm());
  return std::sqrt(sigma * sigma + rho * rho * r2);
}

Vector3dList Whitened(const Vector3dList& p) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& x : p) c += x;
  c /= static_cast<double>(p.size());
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  for (const auto& x : p) S += (x - c) * (x - c).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(S / static_cast<double>(p.size()));
  if (!(es.eigenvalues().minCoeff() > 1e-12 * es.eigenvalues().maxCoeff()))
    return p;  // flat: leave as is
  const Eigen::Matrix3d W = es.operatorInverseSqrt();
  Vector3dList out;
  for (const auto& x : p) out.push_back(W * (x - c));
  return out;
}

// The values the space code of six homogeneous points sorts (projective: any frame;
// affine/similarity: finite), in the points' order, and the canonical labelling; none for a
// degenerate group (not in general position, or a point at infinity for a finite code).
std::optional<std::vector<double>> TrySpaceValues(const Vector4dList& X, Stratum level,
                                                  std::vector<int>* order) {
  STRATVIEW_CHECK(X.size() == 6, "a space group has 6 points, got " << X.size());
  std::array<double, 6> share{};
  std::vector<double> v;
  if (level == Stratum::projective) {
    const std::optional<Eigen::Matrix<double, 15, 1>> j = TrySixPointLinePencilJ(X);
    if (!j) return std::nullopt;
    int n = 0;
    for (int a = 0; a < 6; ++a)
      for (int b = a + 1; b < 6; ++b) {
        const double t = std::log((*j)(n++) - 27.0 / 4.0 + 1.0);
        v.push_back(t);
        share[static_cast<size_t>(a)] += t;
        share[static_cast<size_t>(b)] += t;
      }
  } else {
    std::array<Eigen::Vector3d, 6> p;
    for (int k = 0; k < 6; ++k) {
      const auto& x = X[static_cast<size_t>(k)];
      if (!x.allFinite() || !(std::abs(x(3)) > 1e-12 * x.norm())) return std::nullopt;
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
    if (!(std::isfinite(total) && total > 0)) return std::nullopt;  // all coincide / coplanar
    for (double& x : v) x /= total;
    // Four coplanar points make one volume vanish: unstable (like the projective case).
    if (level == Stratum::affine && !(*std::min_element(v.begin(), v.end()) > 1e-6))
      return std::nullopt;
  }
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

Eigen::VectorXd SpaceCode(const Vector4dList& X, Stratum level, std::vector<int>* order) {
  for (const auto& x : X) CheckFinite(x, "point");
  std::optional<std::vector<double>> v = TrySpaceValues(X, level, order);
  STRATVIEW_CHECK(v.has_value(),
                  "degenerate group: "
                      << (level == Stratum::projective
                              ? "the six points are not in general position (three collinear or "
                                "four coplanar)"
                          : level == Stratum::affine
                              ? "four of the six points are coplanar (or one is at infinity)"
                              : "all points coincide (or one is at infinity)"));
  return Sorted(*std::move(v));
}

// The scalar part of a double or of a ceres::Jet.
inline double ValueOf(double x) { return x; }
template <typename T, int N>
double ValueOf(const ceres::Jet<T, N>& x) {
  return x.a;
}

// The values the code of n = 5 or 6 points p = (x, y) sorts, in the points' order: T = double
// for the code, ceres::Jet for its gradients (one implementation of both). Projective: per
// five-point subset (the point left out 0…5; n = 5: the only one), per base point b of the
// subset, log(j(λ) − 27/4 + 1) with λ = |b c a||b d e| / (|b c e||b d a|) the cross ratio of the
// pencil of lines from b to the other four (a, e, c, d in order; eq. 13 with brackets through the
// base) and j(λ) = (λ² − λ + 1)³ / (λ²(λ − 1)²) — λ is unchanged by a similarity of the points,
// so no conditioning is needed; affine: every triangle's area (i < j < k) over their sum;
// similarity: every distance (i < j) over their sum. `share`, if given, receives each point's
// share of the values (before the division by the sum) for the canonical labelling. No degeneracy
// checks (TryPlaneValues makes them).
template <typename T>
std::vector<T> PlaneValuesOf(const std::vector<std::array<T, 2>>& p, Stratum level,
                             std::array<double, 6>* share) {
  using std::abs;
  using std::log;
  using std::sqrt;
  const int n = static_cast<int>(p.size());
  auto at = [&](int i) -> const std::array<T, 2>& { return p[static_cast<size_t>(i)]; };
  auto det = [&](int a, int b, int c) {  // |a b c| of the points (x, y, 1)
    return (at(b)[0] - at(a)[0]) * (at(c)[1] - at(a)[1]) -
           (at(b)[1] - at(a)[1]) * (at(c)[0] - at(a)[0]);
  };
  auto add_share = [&](int i, const T& x) {
    if (share) (*share)[static_cast<size_t>(i)] += ValueOf(x);
  };
  std::vector<T> v;
  if (level == Stratum::projective) {
    for (int out = n == 6 ? 0 : -1; out < (n == 6 ? 6 : 0); ++out) {
      std::array<int, 5> id{};
      for (int i = 0, k = 0; i < n; ++i)
        if (i != out) id[static_cast<size_t>(k++)] = i;
      for (int base = 0; base < 5; ++base) {
        std::array<int, 4> o{};
        for (int k = 0, m = 0; k < 5; ++k)
          if (k != base) o[static_cast<size_t>(m++)] = id[static_cast<size_t>(k)];
        const int b = id[static_cast<size_t>(base)];
        const T l =
            det(b, o[2], o[0]) * det(b, o[3], o[1]) / (det(b, o[2], o[1]) * det(b, o[3], o[0]));
        const T q = l * l - l + 1.0;
        v.push_back(log(q * q * q / (l * l * (l - 1.0) * (l - 1.0)) - 27.0 / 4.0 + 1.0));
        add_share(b, v.back());
      }
    }
    return v;
  }
  T total(0.0);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      if (level == Stratum::affine) {
        for (int k = j + 1; k < n; ++k) {
          v.push_back(abs(det(i, j, k)));  // twice the area
          for (int w : {i, j, k}) add_share(w, v.back());
          total += v.back();
        }
      } else {
        const T dx = at(i)[0] - at(j)[0], dy = at(i)[1] - at(j)[1];
        v.push_back(sqrt(dx * dx + dy * dy));
        for (int w : {i, j}) add_share(w, v.back());
        total += v.back();
      }
    }
  for (T& x : v) x /= total;
  return v;
}

// Whether three points of a five-point subset of five or six plane points are collinear (after
// Hartley conditioning, a bracket below 1e-10 of the subset's largest — as the five-point
// invariants test): the projective code is then undefined.
bool CollinearInSomeFive(const Vector2dList& f) {
  const int n = static_cast<int>(f.size());
  for (int out = n == 6 ? 0 : -1; out < (n == 6 ? 6 : 0); ++out) {
    Eigen::Matrix<double, 3, 5> h;
    for (int i = 0, k = 0; i < n; ++i)
      if (i != out) h.col(k++) = f[static_cast<size_t>(i)].homogeneous();
    const Eigen::MatrixXd M = ConditionHomogeneous(h);
    std::array<double, 10> d{};
    int t = 0;
    for (int i = 0; i < 5; ++i)
      for (int j = i + 1; j < 5; ++j)
        for (int k = j + 1; k < 5; ++k) {
          Eigen::Matrix3d S;
          S << M.col(i), M.col(j), M.col(k);
          d[static_cast<size_t>(t++)] = std::abs(S.determinant());
        }
    const double largest = *std::max_element(d.begin(), d.end());
    for (double x : d)
      if (!(x > 1e-10 * largest)) return true;
  }
  return false;
}

// The gradients of the plane values (PlaneValuesOf, unsorted) of N = 5 or 6 points with respect
// to their 2N coordinates, by automatic differentiation (ceres::Jet), one row per value; NaN rows
// where a value is not differentiable. One pass instead of 4N evaluations.
template <int N>
Eigen::MatrixXd PlaneValueGradients(const Vector2dList& f, Stratum level) {
  using J = ceres::Jet<double, 2 * N>;
  std::vector<std::array<J, 2>> p;
  for (int k = 0; k < N; ++k)
    p.push_back(
        {J(f[static_cast<size_t>(k)].x(), 2 * k), J(f[static_cast<size_t>(k)].y(), 2 * k + 1)});
  const std::vector<J> v = PlaneValuesOf(p, level, nullptr);
  Eigen::MatrixXd g(static_cast<Eigen::Index>(v.size()), 2 * N);
  for (size_t r = 0; r < v.size(); ++r) g.row(static_cast<Eigen::Index>(r)) = v[r].v.transpose();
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
  std::stable_sort(at.begin(), at.end(), [&](int a, int b) {
    return v[static_cast<size_t>(a)] < v[static_cast<size_t>(b)];
  });
  Eigen::VectorXd sorted_sd(sd.size());
  for (Eigen::Index k = 0; k < sd.size(); ++k) sorted_sd(k) = sd(at[static_cast<size_t>(k)]) + 1e-6;
  return {Sorted(v), Sorted(lo), Sorted(hi), sorted_sd};
}

}  // namespace index_internal

std::string IndexStructureName(IndexStructure s) {
  return s == IndexStructure::kdtree ? "kdtree" : "hash";
}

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
    case Stratum::projective:
      return six ? 30 : plane ? 5 : 15;
    case Stratum::affine:
      return six ? 20 : plane ? 10 : 15;
    case Stratum::similarity:
      return six ? 15 : plane ? 10 : 15;
    default:
      break;
  }
  STRATVIEW_CHECK(
      false, "an index level must be projective, affine or similarity, got " << StratumName(level));
  return 0;
}

namespace index_internal {

std::optional<std::vector<double>> TryPlaneValues(const Vector2dList& f, Stratum level,
                                                  std::vector<int>* order) {
  const int n = static_cast<int>(f.size());
  STRATVIEW_CHECK(n == 5 || n == 6, "a group has 5 or 6 points, got " << n);
  InvariantIndex::CodeDimension(level);  // a valid level
  for (const auto& x : f)
    if (!x.allFinite()) return std::nullopt;
  if (level == Stratum::projective && CollinearInSomeFive(f)) return std::nullopt;
  std::vector<std::array<double, 2>> p;
  for (const auto& x : f) p.push_back({x.x(), x.y()});
  std::array<double, 6> share{};
  std::vector<double> v = PlaneValuesOf(p, level, &share);
  for (double x : v)
    if (!std::isfinite(x)) return std::nullopt;  // all points coincide (or collinear: affine)
  // Three collinear points make one area vanish: unstable (like the projective case).
  if (level == Stratum::affine && !(*std::min_element(v.begin(), v.end()) > 1e-6))
    return std::nullopt;
  ShareOrder(share, order, static_cast<size_t>(n));
  return v;
}

std::vector<double> PlaneValues(const Vector2dList& f, Stratum level, std::vector<int>* order) {
  for (const auto& x : f) CheckFinite(x, "point");
  std::optional<std::vector<double>> v = TryPlaneValues(f, level, order);
  STRATVIEW_CHECK(
      v.has_value(),
      "degenerate group: " << (level == Stratum::similarity ? "all points coincide"
                                                            : "three of the points are collinear"));
  return *std::move(v);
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
// from their gradients (automatic differentiation; the box needs no covariances). None for a
// degenerate group (no code, or one not differentiable there: two points coincide).
std::optional<CodeBox> TryPlaneBox(const Vector2dList& f, Stratum level, double sigma,
                                   double sigmas, std::vector<int>* order) {
  const std::optional<std::vector<double>> v = TryPlaneValues(f, level, order);
  if (!v) return std::nullopt;
  const Eigen::MatrixXd g =
      f.size() == 6 ? PlaneValueGradients<6>(f, level) : PlaneValueGradients<5>(f, level);
  if (!g.allFinite()) return std::nullopt;
  Uncertain raw;
  raw.value = AsVector(*v);
  raw.covariance = (sigma * sigma * g.rowwise().squaredNorm()).asDiagonal();
  return SortedBox(raw, sigmas);
}

std::optional<Eigen::VectorXd> TryGroupCode(const Vector2dList& f, Stratum level,
                                            std::vector<int>* order) {
  std::optional<std::vector<double>> v = TryPlaneValues(f, level, order);
  if (!v) return std::nullopt;
  return Sorted(*std::move(v));
}

std::optional<Eigen::VectorXd> TryGroupCode(const Vector3dList& f, Stratum level,
                                            std::vector<int>* order) {
  Vector4dList X;
  for (const auto& p : f) X.push_back(p.homogeneous());
  std::optional<std::vector<double>> v = TrySpaceValues(X, level, order);
  if (!v) return std::nullopt;
  return Sorted(*std::move(v));
}

}  // namespace index_internal

Eigen::VectorXd InvariantIndex::GroupCode(const Vector2dList& f, Stratum level,
                                          std::vector<int>* order) {
  return Sorted(PlaneValues(f, level, order));
}

Eigen::VectorXd InvariantIndex::GroupCode(const Vector3dList& f, Stratum level,
                                          std::vector<int>* order) {
  STRATVIEW_CHECK(f.size() == 6, "a space group has 6 points, got " << f.size());
  Vector4dList X;
  for (const auto& p : f) {
    CheckFinite(p, "point");
    X.push_back(p.homogeneous());
  }
  return SpaceCode(X, level, order);
}

std::vector<std::array<int, 5>> InvariantIndex::Groups(const Vector2dList& pts, int neighbours) {
  STRATVIEW_CHECK(neighbours >= 4 && neighbours <= 12,
                  "neighbours must be in [4, 12], got " << neighbours);
  return NearestGroups<5>(pts, neighbours);
}

std::vector<std::array<int, 6>> InvariantIndex::SixGroups(const Vector2dList& pts, int neighbours) {
  STRATVIEW_CHECK(neighbours >= 5 && neighbours <= 12,
                  "neighbours must be in [5, 12], got " << neighbours);
  return NearestGroups<6>(pts, neighbours);
}

std::vector<std::array<int, 6>> InvariantIndex::Groups(const Vector3dList& pts, int neighbours) {
  STRATVIEW_CHECK(neighbours >= 5 && neighbours <= 12,
                  "neighbours must be in [5, 12] for space, got " << neighbours);
  return NearestGroups<6>(pts, neighbours);
}

Uncertain InvariantIndex::GroupCodeWithCovariance(const Vector2dList& five, Stratum level,
                                                  double sigma) {
  STRATVIEW_CHECK(five.size() == 5 || five.size() == 6,
                  "a group has 5 or 6 points, got " << five.size());
  return PropagateCovariance(
      [level](const Eigen::VectorXd& v) { return GroupCode(UnflatPoints(v), level); },
      FlatPoints(five), IsotropicCovariance(2 * static_cast<int>(five.size()), sigma));
}

CodeBox InvariantIndex::GroupCodeBox(const Vector2dList& five, Stratum level, double sigma,
                                     double sigmas) {
  STRATVIEW_CHECK(five.size() == 5 || five.size() == 6,
                  "a group has 5 or 6 points, got " << five.size());
  STRATVIEW_CHECK(std::isfinite(sigma) && sigma > 0 && std::isfinite(sigmas) && sigmas > 0,
                  "sigma and the box half-width in sigmas must be positive");
  const std::optional<CodeBox> b = TryPlaneBox(five, level, sigma, sigmas, nullptr);
  if (!b) PlaneValues(five, level, nullptr);  // the clear errors: non-finite points, degenerate
  STRATVIEW_CHECK(b.has_value(),
                  "the invariant is not differentiable at this input (two points coincide)");
  return *b;
}

Uncertain InvariantIndex::GroupCodeWithCovariance(const Vector3dList& six, Stratum level,
                                                  double sigma) {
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

}  // namespace stratview
