// Space queries of the invariant index (index.h): a 3D structure with the cameras that saw it,
// its groups' codes with tolerances from re-triangulation, verification by projection.
#include <Eigen/Dense>
#include <algorithm>
#include <map>
#include <optional>
#include <stdexcept>
#include <tuple>

#include "index_internal.h"
#include "stratview/base/decompositions.h"
#include "stratview/base/homogeneous.h"
#include "stratview/invariants/primitives.h"
#include "stratview/invariants/space.h"
#include "stratview/projective/reconstruction.h"
#include "stratview/recognition/index.h"

namespace stratview {

using namespace index_internal;

namespace {

// Normalised linear estimate of the 4×4 H with x_c ∼ P_c H X for observations (camera c, X, x):
// two rows of [x]ₓ P_c H X = 0 per observation (model points and images Hartley-normalised);
// std::nullopt for a degenerate sample (too few observations, coincident points, rank < 15).
std::optional<Eigen::Matrix4d> SpaceHomographyFromImages(
    const Matrix34dList& P,
    const std::vector<std::tuple<int, Eigen::Vector3d, Eigen::Vector2d>>& obs) {
  if (obs.size() < 8) return std::nullopt;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& o : obs) c += std::get<1>(o);
  c /= static_cast<double>(obs.size());
  double d = 0;
  for (const auto& o : obs) d += (std::get<1>(o) - c).norm();
  d /= static_cast<double>(obs.size());
  if (!(d > 0)) return std::nullopt;  // the model points coincide
  Eigen::Matrix4d N = Eigen::Matrix4d::Identity();
  N.topLeftCorner<3, 3>() *= std::sqrt(3.0) / d;
  N.topRightCorner<3, 1>() = -std::sqrt(3.0) / d * c;
  std::vector<Vector3dList> per_camera(P.size());
  for (const auto& o : obs)
    per_camera[static_cast<size_t>(std::get<0>(o))].push_back(std::get<2>(o).homogeneous());
  std::vector<Eigen::Matrix3d> T(P.size(), Eigen::Matrix3d::Identity());
  std::vector<Matrix3x4d> Pn(P.size());
  for (size_t k = 0; k < P.size(); ++k) {
    if (per_camera[k].size() >= 2) {
      const Eigen::Vector2d first = per_camera[k].front().hnormalized();
      if (std::none_of(per_camera[k].begin(), per_camera[k].end(),
                       [&](const Eigen::Vector3d& x) { return x.hnormalized() != first; }))
        return std::nullopt;  // every observation in this image coincides
      T[k] = HartleyNormalization(per_camera[k]);
    }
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
  if (!(sv(14) > 1e-10 * sv(0))) return std::nullopt;
  const Eigen::VectorXd h = svd.matrixV().col(15);
  Eigen::Matrix4d H;
  for (int a = 0; a < 4; ++a) H.row(a) = h.segment<4>(4 * a).transpose();
  H = H * N;
  return Eigen::Matrix4d(H / H.norm());
}

}  // namespace

QueryResult InvariantIndex::Query(const SpaceQuery& sq, const QueryOptions& o) const {
  const Impl& m = *impl_;
  STRATVIEW_CHECK(m.options.kind == IndexKind::space, "a plane index is queried with 2D points");
  STRATVIEW_CHECK(m.built, "build() the index before querying it");
  o.Check();
  const size_t n = sq.points.size(), nc = sq.cameras.size();
  STRATVIEW_CHECK(nc >= 1,
                  "a space query needs at least one camera (verification projects the model)");
  STRATVIEW_CHECK(sq.observations.size() == nc, "observations must hold one list per camera ("
                                                    << nc << " cameras, " << sq.observations.size()
                                                    << " lists)");
  for (size_t c = 0; c < nc; ++c) {
    CheckFinite(sq.cameras[c], "camera");
    STRATVIEW_CHECK(sq.observations[c].size() == n,
                    "observations of camera " << c << " have " << sq.observations[c].size()
                                              << " entries for " << n << " points");
    for (const auto& x : sq.observations[c])
      STRATVIEW_CHECK(std::isfinite(x.x()) == std::isfinite(x.y()),
                      "an observation must have both coordinates or none (NaN)");
  }
  for (const auto& X : sq.points) CheckFinite(X, "query point");
  QueryResult r;
  // Points with ≥ 2 observations: their code covariance comes from the image noise through
  // triangulation.
  std::vector<int> usable;
  std::vector<std::vector<int>> seen(n);
  for (size_t i = 0; i < n; ++i) {
    for (size_t c = 0; c < nc; ++c)
      if (std::isfinite(sq.observations[c][i].x())) seen[i].push_back(static_cast<int>(c));
    if (seen[i].size() >= 2) usable.push_back(static_cast<int>(i));
  }
  const int need = std::max(6, o.min_points);
  if (static_cast<int>(usable.size()) < need) {
    r.status = "too few query points seen in two views (" + std::to_string(usable.size()) +
               "; at least " + std::to_string(need) + ")";
    return r;
  }
  const Stratum level = m.options.level;
  // Local affine codes (projective level): the query in the frame that maps the first camera's
  // principal plane to infinity — X ↦ (P₀¹X, P₀²X, C₀ᵀX, P₀³X), the first image's coordinates and
  // an affine function of inverse depth (C₀ the camera's centre, so the map is regular). That
  // frame is a projective image of the true structure whose deviation from an affinity over a
  // group of depth Z and depth range ΔZ is of order ΔZ / Z, as in a perspective image; its
  // points' affine codes are compared with the models' (measured on the VGG structures, first
  // views: median 0.6–1.5 % of a group's radius, 90 % below 1.2–3.2 %).
  const bool local = m.options.local_affine;
  Eigen::Matrix4d H0 = Eigen::Matrix4d::Identity();
  Vector3dList yq(n, Eigen::Vector3d::Zero());
  std::vector<char> y_ok(n, 0);
  if (local) {
    const Matrix3x4d& P0 = sq.cameras[0];
    const Eigen::JacobiSVD<Matrix3x4d> svd(P0, Eigen::ComputeFullV);
    STRATVIEW_CHECK(svd.singularValues()(2) > 1e-12 * svd.singularValues()(0),
                    "the first camera of a projective query must have rank 3");
    H0.row(0) = P0.row(0);
    H0.row(1) = P0.row(1);
    H0.row(2) = svd.matrixV().col(3).transpose() * P0.norm();
    H0.row(3) = P0.row(2);
    for (size_t i = 0; i < n; ++i) {
      const Eigen::Vector4d Y = H0 * sq.points[i];
      if (!(std::abs(Y(3)) > 1e-12 * Y.norm())) continue;  // on the first principal plane
      yq[i] = Y.hnormalized();
      y_ok[i] = 1;
    }
    usable.erase(std::remove_if(usable.begin(), usable.end(),
                                [&](int i) { return !y_ok[static_cast<size_t>(i)]; }),
                 usable.end());
    if (static_cast<int>(usable.size()) < need) {
      r.status = "too few query points off the first camera's principal plane (" +
                 std::to_string(usable.size()) + "; at least " + std::to_string(need) + ")";
      return r;
    }
  }
  const Stratum code_level = m.code_level;
  const int qn = o.query_neighbours > 0 ? o.query_neighbours : m.options.neighbours;
  std::vector<std::array<int, 6>> groups;
  if (local) {
    // Neighbours in the affinely normalised local affine frame (the models' groups are those of
    // their affinely normalised points): measured on the benchmark's structures, σ 0.5 px, recall
    // 0.70 with neighbours in the first image, 1.00 with these.
    Vector3dList z;
    for (int i : usable) z.push_back(yq[static_cast<size_t>(i)]);
    groups = NearestGroups<6>(Whitened(z), qn);
  } else if (level == Stratum::projective) {
    // A projective frame has no meaningful distances: neighbours in the first camera's image.
    Vector2dList z;
    for (int i : usable) {
      const Eigen::Vector3d y = sq.cameras[0] * sq.points[static_cast<size_t>(i)];
      z.push_back(std::abs(y(2)) > 1e-12 * y.norm() ? Eigen::Vector2d(y.hnormalized())
                                                    : Eigen::Vector2d(1e12, 1e12));
    }
    groups = NearestGroups<6>(z, qn);
  } else {
    Vector3dList z;
    for (int i : usable) {
      const Eigen::Vector4d& X = sq.points[static_cast<size_t>(i)];
      STRATVIEW_CHECK(std::abs(X(3)) > 1e-12 * X.norm(),
                      "a query at the " << StratumName(level) << " level needs finite points");
      z.push_back(X.hnormalized());
    }
    groups = NearestGroups<6>(level == Stratum::affine ? Whitened(z) : z, qn);
  }
  // Each usable point triangulated from all its observations by least squares on the
  // reprojection error (Ceres, TriangulatePointRefined) with the first-order covariance of that
  // estimate, σ² (JᵀJ)⁺ over its unit homogeneous vector (J = ∂π(P_c X)/∂X, 2m × 4, null along
  // X); a group's code covariance follows by the chain rule through the block-diagonal point
  // covariances. The linear (DLT) triangulation, propagated before 2026-12-25, is far from that
  // optimum under forward motion: on the VGG Corridor's views 0 and 10 its spread at σ 0.35 px
  // was 1.17 / 6.0 (median / p90, units of the structure, neighbour spacing 0.56) against
  // 0.43 / 0.96 for the least-squares point — and a third view made the DLT's worse.
  std::vector<Eigen::Vector4d> tri(n, Eigen::Vector4d::Zero());
  std::vector<Eigen::Matrix4d> tri_cov(n, Eigen::Matrix4d::Zero());
  std::vector<char> tri_ok(n, 0);
  const double sigma2 = m.options.sigma * m.options.sigma;
  for (int i : usable) {
    const auto& vs = seen[static_cast<size_t>(i)];
    Matrix34dList Ps;
    Vector3dList xs;
    for (int c : vs) {
      Ps.push_back(sq.cameras[static_cast<size_t>(c)]);
      xs.push_back(sq.observations[static_cast<size_t>(c)][static_cast<size_t>(i)].homogeneous());
    }
    Eigen::Vector4d X;
    try {
      X = TriangulatePointRefined(Ps, xs);  // quiet when Ceres stops early (reconstruction.cc)
    } catch (const std::invalid_argument&) {
      continue;  // the rays do not determine the point
    }
    X.normalize();
    Eigen::Matrix4d N = Eigen::Matrix4d::Zero();
    bool finite = true;
    for (const Matrix3x4d& P : Ps) {
      const Eigen::Vector3d y = P * X;
      if (!(std::abs(y(2)) > 1e-12 * y.norm())) {
        finite = false;  // a point on a camera's principal plane
        break;
      }
      Eigen::Matrix<double, 2, 4> J;
      J.row(0) = (P.row(0) * y(2) - y(0) * P.row(2)) / (y(2) * y(2));
      J.row(1) = (P.row(1) * y(2) - y(1) * P.row(2)) / (y(2) * y(2));
      N += J.transpose() * J;
    }
    if (!finite) continue;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(N);
    const Eigen::Vector4d ev = es.eigenvalues();  // ascending; ev(0) ≈ 0 along X
    if (!(ev(1) > 1e-12 * ev(3))) continue;       // rays (nearly) parallel: not determined
    Eigen::Matrix4d C = Eigen::Matrix4d::Zero();
    for (int k = 1; k < 4; ++k)
      C += es.eigenvectors().col(k) * es.eigenvectors().col(k).transpose() / ev(k);
    tri[static_cast<size_t>(i)] = X;
    tri_cov[static_cast<size_t>(i)] = sigma2 * C;
    tri_ok[static_cast<size_t>(i)] = 1;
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
    if (local) {
      // The group in the local affine frame, each point as (y, 1): its covariance through H0 and
      // the division, plus the frame's deviation from an affinity, ρ² times the group's own
      // second moments (an affine-covariant deviation of ρ of the group's radius).
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (int i : g) mean += yq[static_cast<size_t>(i)] / 6.0;
      Eigen::Matrix3d spread = Eigen::Matrix3d::Zero();
      for (int i : g) {
        const Eigen::Vector3d d = yq[static_cast<size_t>(i)] - mean;
        spread += d * d.transpose() / 6.0;
      }
      for (int k = 0; k < 6; ++k) {
        const Eigen::Vector4d Y = H0 * x.segment<4>(4 * k);
        if (!(std::abs(Y(3)) > 1e-12 * Y.norm())) {
          ok = false;
          break;
        }
        Eigen::Matrix4d J = Eigen::Matrix4d::Zero();
        J.topLeftCorner<3, 3>() = Eigen::Matrix3d::Identity() / Y(3);
        J.topRightCorner<3, 1>() = -Y.head<3>() / (Y(3) * Y(3));
        const Eigen::Matrix4d JH = J * H0;
        Eigen::Matrix4d c = JH * cov.block<4, 4>(4 * k, 4 * k) * JH.transpose();
        c.topLeftCorner<3, 3>() += o.affine_deviation * o.affine_deviation * spread;
        cov.block<4, 4>(4 * k, 4 * k) = c;
        x.segment<4>(4 * k) = Y / Y(3);
        X[static_cast<size_t>(k)] =
            yq[static_cast<size_t>(g[static_cast<size_t>(k)])].homogeneous();
      }
      if (!ok) continue;
    }
    // The box about the code of the query's points (the covariance of its values is that of
    // their re-triangulation from the observations, whose codes differ from the points' own).
    const std::optional<std::vector<double>> at = TrySpaceValues(X, code_level, &order);
    if (!at) continue;  // a degenerate group: no code
    const int dims = InvariantIndex::CodeDimension(code_level, IndexKind::space);
    std::optional<Uncertain> raw = TryPropagateCovariance(
        [&](const Eigen::VectorXd& v) {
          Vector4dList T;
          for (int k = 0; k < 6; ++k) T.push_back(v.segment<4>(4 * k));
          const std::optional<std::vector<double>> values = TrySpaceValues(T, code_level, nullptr);
          if (!values) return Eigen::VectorXd::Constant(dims, std::nan("")).eval();
          return AsVector(*values);
        },
        x, cov);
    if (!raw) continue;  // degenerate next to the query's points
    raw->value = AsVector(*at);
    const CodeBox box = SortedBox(*raw, o.tolerance_sigmas);
    m.CastGroup(local ? TaggedSpaceBox(box) : box, g, order, o, votes, hits, r);
  }
  if (local) {
    // Flat model groups (index_internal.h): the plane codes of the first view's image groups,
    // tolerances widened as a plane index's local affine codes are (the view of a flat group is a
    // homography of it, affine over the group up to ≈ δ r). (The second view's groups as well
    // lost Merton-College-II from views 0, 2 and found no Corridor.)
    std::vector<int> in_view;
    Vector2dList z;
    for (int i : usable)
      if (std::isfinite(sq.observations[0][static_cast<size_t>(i)].x())) {
        in_view.push_back(i);
        z.push_back(sq.observations[0][static_cast<size_t>(i)]);
      }
    for (auto g : NearestGroups<6>(z, qn)) {
      Vector2dList sub;
      for (int i : g) sub.push_back(z[static_cast<size_t>(i)]);
      const std::optional<CodeBox> b = TryPlaneBox(
          sub, Stratum::affine, LocalAffineSigma(sub, m.options.sigma, o.affine_deviation),
          o.tolerance_sigmas, &order);
      if (!b) continue;  // collinear image points: no code
      for (int& i : g) i = in_view[static_cast<size_t>(i)];
      m.CastGroup(*b, g, order, o, votes, hits, r);
    }
  }
  std::vector<std::uint32_t> models;
  if (!m.ModelsToVerify(votes, o, r, models)) return r;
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
    auto estimate = [&](const Pairs& pairs) -> std::optional<Eigen::Matrix4d> {
      if (level == Stratum::projective) {
        std::vector<std::tuple<int, Eigen::Vector3d, Eigen::Vector2d>> obs;
        for (const auto& [mi, qi] : pairs)
          for (int c : seen[static_cast<size_t>(qi)])
            obs.emplace_back(c, mp[mi],
                             sq.observations[static_cast<size_t>(c)][static_cast<size_t>(qi)]);
        return SpaceHomographyFromImages(sq.cameras, obs);
      }
      Vector4dList a, b;
      for (const auto& [mi, qi] : pairs) {
        a.push_back(mp[mi].homogeneous());
        b.push_back(sq.points[static_cast<size_t>(qi)]);
      }
      return TryEstimateTransform3D(a, b, level);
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
              const double d =
                  std::abs(y2(2)) > 1e-12 * y2.norm()
                      ? (y2.hnormalized() -
                         sq.observations[static_cast<size_t>(c2)][static_cast<size_t>(j)])
                            .squaredNorm()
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
          const std::optional<Eigen::Matrix4d> refit = estimate(inl);
          if (!refit) break;
          H = *refit;
        }
      }
    };
    // A flat group's match determines no map of space (its points are coplanar): the first
    // kFlatPairs of them are combined two by two (two planes of the structure, or one plane and
    // points off it) after the other hypotheses. (VGG Merton-College-I and II from two of their
    // views: 10 found 4 of 4 queries with the default options, 2 of 4 with affine_deviation 0.01
    // or max_hits_per_code 5000; 20 found 4 of 4 with all three; 40 the same, slower.)
    constexpr size_t kFlatPairs = 20;
    std::vector<Pairs> flat_matches;
    auto fit = [&](Pairs pairs) {
      if (local && static_cast<int>(pairs.size()) == m.gsize) {
        Vector3dList six;
        for (const auto& pr : pairs) six.push_back(mp[pr.first]);
        if (FlatGroupPlane(six, kFlatGroup)) {
          if (flat_matches.size() < kFlatPairs) flat_matches.push_back(pairs);
          return;
        }
        // A group match of local affine codes: its labelling corrected by an affinity between
        // the model's points and the query's in the local affine frame.
        AffineRelabel(mp, yq, pairs);
      }
      const std::optional<Eigen::Matrix4d> H = estimate(pairs);
      if (H) evaluate(*H);  // else a degenerate sample
    };
    const int minimal = level == Stratum::projective ? 5 : level == Stratum::affine ? 4 : 3;
    m.Hypotheses(model, votes.at(model), n, minimal, o, fit);
    for (size_t a = 0; a < flat_matches.size(); ++a)
      for (size_t b = a + 1; b < flat_matches.size(); ++b) {
        // The union, one-to-one (a point of both groups kept once, conflicting pairs dropped).
        Pairs both = flat_matches[a];
        for (const auto& pr : flat_matches[b]) {
          const auto same = std::find_if(both.begin(), both.end(), [&](const auto& x) {
            return x.first == pr.first || x.second == pr.second;
          });
          if (same == both.end())
            both.push_back(pr);
          else if (*same != pr)
            both.erase(same);
        }
        if (both.size() < 8) continue;
        const std::optional<Eigen::Matrix4d> H = estimate(both);
        // Scored only when the map fits the two groups (every pair projects within the inlier
        // radius in the views that see it): most combinations hold a wrong match.
        if (!H || !std::all_of(both.begin(), both.end(), [&](const auto& pr) {
              const Eigen::Vector4d Y = *H * mp[pr.first].homogeneous();
              return std::all_of(
                  seen[static_cast<size_t>(pr.second)].begin(),
                  seen[static_cast<size_t>(pr.second)].end(), [&](int c) {
                    const Eigen::Vector3d y = sq.cameras[static_cast<size_t>(c)] * Y;
                    return std::abs(y(2)) > 1e-12 * y.norm() &&
                           (y.hnormalized() -
                            sq.observations[static_cast<size_t>(c)][static_cast<size_t>(pr.second)])
                                   .squaredNorm() <= r2;
                  });
            }))
          continue;
        evaluate(*H);
      }
    if (best_pairs.size() >=
        7) {  // the least-squares map on the best hypothesis's inliers (as for planes)
      if (const auto H = estimate(best_pairs)) best.transform3d = *H;
    }
    best.camera = sq.cameras[0] * best.transform3d;
    if (std::isfinite(best.score)) matches.push_back(best);
  }
  Impl::Finish(matches, hypotheses, o, r);
  return r;
}

}  // namespace stratview
