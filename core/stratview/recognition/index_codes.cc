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

double Area2(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return std::abs((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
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
      STRATVIEW_CHECK(std::abs(x(3)) > 1e-12 * x.norm(),
                      "an affine or similarity code needs finite points");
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
    STRATVIEW_CHECK(std::isfinite(total) && total > 0,
                    "degenerate group (all points coincide or are coplanar)");
    for (double& x : v) x /= total;
  }
  if (level == Stratum::affine)
    STRATVIEW_CHECK(*std::min_element(v.begin(), v.end()) > 1e-6,
                    "degenerate group: four of the six points are coplanar");
  STRATVIEW_CHECK(
      static_cast<int>(v.size()) == InvariantIndex::CodeDimension(level, IndexKind::space),
      "internal: space code size");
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
  return Sorted(SpaceValues(X, level, order));
}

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
    p[static_cast<size_t>(k)] = {J(f[static_cast<size_t>(k)].x(), 2 * k),
                                 J(f[static_cast<size_t>(k)].y(), 2 * k + 1), J(1.0)};
  auto det = [&](int a, int b, int c) {
    const auto &u = p[static_cast<size_t>(a)], &v = p[static_cast<size_t>(b)],
               &w = p[static_cast<size_t>(c)];
    return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
           u[2] * (v[0] * w[1] - v[1] * w[0]);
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
        const J l =
            det(b, o[2], o[0]) * det(b, o[3], o[1]) / (det(b, o[2], o[1]) * det(b, o[3], o[0]));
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
    STRATVIEW_CHECK(v[r].v.allFinite(),
                    "the invariant is not differentiable at this input (degenerate group)");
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
      for (int k = 0; k < 5; ++k)
        t[static_cast<size_t>(s.order[static_cast<size_t>(k)])] =
            std::log(s.j(k) - 27.0 / 4.0 + 1.0);
      for (int k = 0; k < 5; ++k) {
        v.push_back(t[static_cast<size_t>(k)]);
        share[static_cast<size_t>(id[static_cast<size_t>(k)])] += t[static_cast<size_t>(k)];
      }
      if (n == 5 && order)
        order->assign(s.order.begin(), s.order.end());  // as format 1 and 2 label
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
  STRATVIEW_CHECK(std::isfinite(total) && total > 0,
                  "degenerate group (all points coincide or are collinear)");
  for (double& x : v) x /= total;
  if (level == Stratum::affine) {
    // Three collinear points make one area vanish: unstable (like the projective case).
    STRATVIEW_CHECK(*std::min_element(v.begin(), v.end()) > 1e-6,
                    "degenerate group: three of the points are collinear");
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
CodeBox PlaneBox(const Vector2dList& f, Stratum level, double sigma, double sigmas,
                 std::vector<int>* order) {
  for (const auto& x : f) CheckFinite(x, "point");
  Uncertain raw;
  raw.value = AsVector(PlaneValues(f, level, order));  // and the degeneracy checks
  const Eigen::MatrixXd g =
      f.size() == 6 ? PlaneValueGradients<6>(f, level) : PlaneValueGradients<5>(f, level);
  raw.covariance = (sigma * sigma * g.rowwise().squaredNorm()).asDiagonal();
  return SortedBox(raw, sigmas);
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
  return PlaneBox(five, level, sigma, sigmas, nullptr);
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
