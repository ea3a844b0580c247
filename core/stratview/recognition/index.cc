// The invariant index (index.h): models, build, plane queries and raw look-ups. Codes are in
// index_codes.cc, space queries in index_space_query.cc, the file format in index_file.cc.
#include "stratview/recognition/index.h"

#include <Eigen/Dense>
#include <map>
#include <optional>

#include "index_internal.h"
#include "stratview/invariants/plane.h"
#include "stratview/invariants/primitives.h"
#include "stratview/projective/plane_homography.h"

namespace stratview {

using namespace index_internal;

namespace index_internal {

double LogLikelihoodRatio(int k_in, int n_visible, int fitted, double p1, double p0) {
  // The points the hypothesis was fitted to are inliers by construction: they are not evidence,
  // so they are left out of both counts.
  const int k_ev = std::max(0, k_in - fitted), n_ev = std::max(k_ev, n_visible - fitted);
  return k_ev * std::log(p1 / p0) + (n_ev - k_ev) * std::log((1 - p1) / (1 - p0));
}

}  // namespace index_internal

void IndexOptions::Check() const {
  const bool local = local_affine && level == Stratum::projective;
  const Stratum code_level = local ? Stratum::affine : level;
  InvariantIndex::CodeDimension(code_level, kind, group);  // the level and the group size
  const int g = group > 0 ? group : local ? 6 : GroupSize(kind, code_level, 0);
  STRATVIEW_CHECK(neighbours == 0 || (neighbours >= g - 1 && neighbours <= 12),
                  "neighbours must be 0 (the default) or in ["
                      << g - 1 << ", 12] for groups of " << g << " points, got " << neighbours);
  CheckPositive(sigma, "sigma");
}

InvariantIndex::InvariantIndex(const IndexOptions& o) : impl_(std::make_unique<Impl>()) {
  o.Check();
  IndexOptions r = o;
  r.local_affine = o.local_affine && o.level == Stratum::projective;
  const Stratum code_level = r.local_affine ? Stratum::affine : o.level;
  // Local affine codes group six points by default (measured on 30 small objects, 100 px, σ 0.5
  // px: rank 1 for 30 of 30 queries with six, 27 with five).
  r.group = o.group > 0 ? o.group : r.local_affine ? 6 : GroupSize(o.kind, code_level, 0);
  if (r.neighbours == 0) r.neighbours = DefaultNeighbours(o.kind, r.group);
  impl_->options = r;
  impl_->code_level = code_level;
  impl_->dims = r.local_affine && o.kind == IndexKind::space
                    ? kSpaceLocalDims
                    : CodeDimension(code_level, o.kind, r.group);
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
             impl_->coords.size() * sizeof(double) + impl_->BoxBytes();
  for (const auto& kv : impl_->hash) b += sizeof(kv) + kv.second.size() * sizeof(std::uint32_t);
  return b;
}

namespace {

template <typename List>
void CheckNewModel(const std::vector<std::string>& names, bool built, const std::string& name,
                   const List& pts, size_t need) {
  STRATVIEW_CHECK(!built, "the index is built: models cannot be added any more");
  STRATVIEW_CHECK(!name.empty(), "a model needs a name");
  STRATVIEW_CHECK(std::find(names.begin(), names.end(), name) == names.end(),
                  "duplicate model name '" << name << "'");
  STRATVIEW_CHECK(pts.size() >= need, "model '" << name << "' has " << pts.size()
                                                << " points; at least " << need << " are needed");
  for (const auto& p : pts) CheckFinite(p, "model point");
}

// A matched group's labelling corrected by an affinity: the canonical labelling of a code
// (points by their share of the code's values) swaps points whose shares lie close — under noise,
// and more often under the perspective a local affine code tolerates (measured on small objects:
// 8 of 34 correctly matched groups kept the model's labelling) —, and a homography of swapped
// pairs is no hypothesis at all.
template <typename List>
void RelabelByAffinity(const List& mp, const List& q,
                       std::vector<std::pair<std::uint32_t, int>>& pairs) {
  constexpr int D = List::value_type::RowsAtCompileTime;
  const int n = static_cast<int>(pairs.size());
  Eigen::MatrixXd M(n, D + 1), Y(n, D);
  for (int i = 0; i < n; ++i) {
    M.row(i) << mp[pairs[static_cast<size_t>(i)].first].transpose(), 1.0;
    Y.row(i) = q[static_cast<size_t>(pairs[static_cast<size_t>(i)].second)].transpose();
  }
  // Residual projector I − M M⁺ (M of full rank: the group is not collinear / coplanar).
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(M, Eigen::ComputeThinU);
  if (!(svd.singularValues()(D) > 1e-9 * svd.singularValues()(0))) return;
  const Eigen::MatrixXd R =
      Eigen::MatrixXd::Identity(n, n) - svd.matrixU() * svd.matrixU().transpose();
  double best = (R * Y).squaredNorm();
  for (int round = 0; round < n; ++round) {
    int bi = -1, bj = -1;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        Y.row(i).swap(Y.row(j));
        const double r = (R * Y).squaredNorm();
        Y.row(i).swap(Y.row(j));
        if (r < best) {
          best = r;
          bi = i;
          bj = j;
        }
      }
    if (bi < 0) return;
    Y.row(bi).swap(Y.row(bj));
    std::swap(pairs[static_cast<size_t>(bi)].second, pairs[static_cast<size_t>(bj)].second);
  }
}

}  // namespace

void index_internal::AffineRelabel(const Vector2dList& model, const Vector2dList& query,
                                   std::vector<std::pair<std::uint32_t, int>>& pairs) {
  RelabelByAffinity(model, query, pairs);
}
void index_internal::AffineRelabel(const Vector3dList& model, const Vector3dList& query,
                                   std::vector<std::pair<std::uint32_t, int>>& pairs) {
  RelabelByAffinity(model, query, pairs);
}

void InvariantIndex::AddModel(const std::string& name, const Vector2dList& pts) {
  STRATVIEW_CHECK(impl_->options.kind == IndexKind::plane,
                  "a space index takes 3D model points (N × 3)");
  CheckNewModel(impl_->names, impl_->built, name, pts, static_cast<size_t>(impl_->gsize));
  impl_->names.push_back(name);
  impl_->first_point.push_back(impl_->num_points_total());
  impl_->num_points.push_back(pts.size());
  for (const auto& p : pts) impl_->coords.insert(impl_->coords.end(), {p.x(), p.y()});
}

void InvariantIndex::AddModel(const std::string& name, const Vector3dList& pts) {
  STRATVIEW_CHECK(impl_->options.kind == IndexKind::space,
                  "a plane index takes 2D model points (N × 2)");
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
  index_internal::LargeVector<float> raw;  // the codes, in the order the groups were made
  std::vector<Entry> entries;
  std::vector<int> order;
  const bool plane = m.options.kind == IndexKind::plane;
  // A group's code, its points in the canonical labelling `order`.
  auto store = [&](size_t mi, const auto& g, const Eigen::VectorXd& c) {
    for (int d = 0; d < m.dims; ++d) raw.push_back(static_cast<float>(c(d)));
    Entry e{static_cast<std::uint32_t>(mi), {}};
    for (int k = 0; k < m.gsize; ++k)
      e.p[static_cast<size_t>(k)] =
          static_cast<std::uint32_t>(g[static_cast<size_t>(order[static_cast<size_t>(k)])]);
    entries.push_back(e);
  };
  auto add = [&](size_t mi, const auto& g, const auto& pts) {
    std::remove_cv_t<std::remove_reference_t<decltype(pts)>> sub;
    for (int i : g) sub.push_back(pts[static_cast<size_t>(i)]);
    const std::optional<Eigen::VectorXd> c = TryGroupCode(sub, m.code_level, &order);
    if (c) store(mi, g, *c);  // else a degenerate group (collinear / coplanar points): no code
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
      for (const auto& g : Groups(grouping, m.options.neighbours)) {
        if (!m.options.local_affine) {
          add(mi, g, pts);
          continue;
        }
        // Local affine codes: a flat group by its plane's area shares, any other by its tagged
        // volume shares (index_internal.h).
        Vector3dList sub;
        for (int i : g) sub.push_back(pts[static_cast<size_t>(i)]);
        std::optional<Eigen::VectorXd> c;
        if (const std::optional<Vector2dList> flat = FlatGroupPlane(sub, kFlatGroup)) {
          c = TryGroupCode(*flat, Stratum::affine, &order);
        } else if (const auto c15 = TryGroupCode(sub, Stratum::affine, &order)) {
          c = TaggedSpaceCode(*c15);
        }
        if (c) store(mi, g, *c);
      }
    }
  }
  STRATVIEW_CHECK(!entries.empty(), "no model gave a single non-degenerate group");
  m.codes = std::move(raw);
  m.entries = std::move(entries);
  m.Order();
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
  STRATVIEW_CHECK(std::isfinite(tolerance_sigmas) && tolerance_sigmas > 0,
                  "tolerance_sigmas must be positive");
  STRATVIEW_CHECK(std::isfinite(inlier_px) && inlier_px >= 0,
                  "inlier_px must be ≥ 0 (0: 3·sigma + 1 px)");
  STRATVIEW_CHECK(detection_probability > 0 && detection_probability < 1,
                  "detection_probability must lie in (0, 1)");
  STRATVIEW_CHECK(std::isfinite(accept_log_lr), "accept_log_lr must be finite");
  STRATVIEW_CHECK(
      max_hypotheses_per_model >= 0 && max_votes_per_code >= 0 && max_hits_per_code >= 0 &&
          max_models >= 0 && min_points >= 0 && query_neighbours >= 0,
      "max_hypotheses_per_model, max_votes_per_code, max_hits_per_code, max_models, min_points and "
      "query_neighbours must be ≥ 0");
  STRATVIEW_CHECK(std::isfinite(affine_deviation) && affine_deviation >= 0,
                  "affine_deviation must be finite and ≥ 0");
  STRATVIEW_CHECK(std::isfinite(min_vote_weight) && min_vote_weight >= 0,
                  "min_vote_weight must be finite and ≥ 0");
  for (const double l : code_vote_limits)
    STRATVIEW_CHECK(!std::isnan(l), "code_vote_limits must not hold NaN");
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
    // Local affine codes: widened by the view's deviation from an affinity over the group.
    const double sigma = m.options.local_affine
                             ? LocalAffineSigma(sub, m.options.sigma, o.affine_deviation)
                             : m.options.sigma;
    const std::optional<CodeBox> b =
        TryPlaneBox(sub, m.code_level, sigma, o.tolerance_sigmas, &order);  // and the labelling
    if (!b) return;  // a degenerate group: no code
    m.CastGroup(*b, g, order, o, votes, hits, r);
  };
  if (m.gsize == 5)
    for (const auto& g : Groups(q, qn)) cast(g);
  else
    for (const auto& g : SixGroups(q, qn)) cast(g);
  std::vector<std::uint32_t> models;
  if (!m.ModelsToVerify(votes, o, r, models)) return r;
  const double radius = m.InlierRadius(o);
  const PointGrid grid(q, radius), wide(q, 3 * radius);
  const double p0 = grid.Density();
  const double p1 = std::max(p0 + 1e-6, o.detection_probability);
  // With the default radius (3σ + 1 px) each hypothesis is also scored with the tight radius 3σ,
  // and the larger log LR less log 2 (the choice between two tests) is its score: the 1 px margin
  // absorbs feature errors larger than σ, while small objects — where the query points are dense
  // and p0 of the wide radius leaves each inlier little evidence — gain from the tight one.
  const double tight = o.inlier_px > 0 ? 0.0 : 3 * m.options.sigma;
  const double p0_tight = tight > 0 ? PointGrid(q, tight).Density() : 0.0;
  const double p1_tight = std::max(p0_tight + 1e-6, o.detection_probability);
  auto score = [&](int k_in, int k_tight, int n_visible) {
    const double wide_llr = LogLikelihoodRatio(k_in, n_visible, 5, p1, p0);
    if (!(tight > 0)) return wide_llr;
    return std::max(wide_llr, LogLikelihoodRatio(k_tight, n_visible, 5, p1_tight, p0_tight)) -
           std::log(2.0);
  };

  long hypotheses = 0;
  std::vector<RecognitionMatch> matches;
  for (const std::uint32_t model : models) {
    const Vector2dList mp = m.Plane(model);
    RecognitionMatch best = m.NewMatch(model, votes.at(model).size());
    double best_sse = std::numeric_limits<double>::infinity();
    Vector3dList best_a, best_b;  // the best hypothesis's inlier correspondences
    // The model points T maps inside the query's extent (n_visible) and their nearest query points
    // within the inlier radius, one-to-one (ia ↔ ib; sse their squared distances).
    auto match = [&](const Eigen::Matrix3d& T, Vector3dList& ia, Vector3dList& ib, int& n_visible,
                     double& sse, const PointGrid& grid, int* k_tight = nullptr) {
      n_visible = 0;
      sse = 0;
      if (k_tight) *k_tight = 0;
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
          const double d2 = (q[static_cast<size_t>(j)] - z).squaredNorm();
          sse += d2;
          if (k_tight && d2 <= tight * tight) ++*k_tight;
          ia.push_back(p.homogeneous());
          ib.push_back(q[static_cast<size_t>(j)].homogeneous());
        }
      }
      return static_cast<int>(ia.size());
    };
    // A hypothesis is scored, then twice refitted to its inliers and rescored. (Growing the best
    // hypotheses as well — refits to the matches within 3× the inlier radius while they grow —
    // found 1 more of 30 small objects but accepted absent patterns in rendered images: not done.)
    auto evaluate = [&](Eigen::Matrix3d T) {
      ++hypotheses;
      for (int pass = 0; pass < 3; ++pass) {
        Vector3dList ia, ib;
        int n_visible = 0, k_tight = 0;
        double sse = 0;
        const int k_in = match(T, ia, ib, n_visible, sse, grid, &k_tight);
        const double llr = score(k_in, k_tight, n_visible);
        if (llr > best.score ||
            (llr == best.score && sse < best_sse)) {  // ties: the smaller residual
          best_sse = sse;
          best.score = llr;
          best.transform = T;
          best.inliers = k_in;
          best_a = ia;
          best_b = ib;
        }
        if (pass < 2) {
          if (ia.size() < 6) break;
          const std::optional<Eigen::Matrix3d> refit = TryEstimateTransform2D(ia, ib, level);
          if (!refit) break;
          T = *refit;
        }
      }
    };
    // Group matches of affine codes (every level but the projective codes): their labelling
    // corrected by an affinity.
    const bool relabel = m.code_level != Stratum::projective;
    auto fit = [&](std::vector<std::pair<std::uint32_t, int>> pairs) {
      if (relabel && static_cast<int>(pairs.size()) == m.gsize) AffineRelabel(mp, q, pairs);
      Vector3dList a, b;
      for (const auto& [mi, qi] : pairs) {
        a.push_back(mp[mi].homogeneous());
        b.push_back(q[static_cast<size_t>(qi)].homogeneous());
      }
      const std::optional<Eigen::Matrix3d> T = TryEstimateTransform2D(a, b, level);
      if (T) evaluate(*T);  // else a degenerate sample
    };
    const int minimal = level == Stratum::projective ? 4 : level == Stratum::affine ? 3 : 2;
    m.Hypotheses(model, votes.at(model), q.size(), minimal, o, fit);
    // The score is the best hypothesis's evidence; the reported transform is the least-squares
    // fit to its inliers (the hypothesis itself may gain likelihood by mapping unmatched model
    // points out of the query's extent, which biases it).
    if (best_a.size() >= 6)
      if (const auto T = TryEstimateTransform2D(best_a, best_b, level)) best.transform = *T;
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
        if (const auto H = TryEstimateHomography(a, b)) {
          const size_t n = matches_of(*H, wide).first.size();
          if (n > most) {
            most = n;
            T = *H;
          }
        }
      }
      size_t matched = 0;
      for (int pass = 0; pass < 8; ++pass) {
        const auto [na, nb] = matches_of(T, wide);
        if (na.size() < 8 || (pass > 0 && na.size() <= matched)) break;
        const std::optional<Eigen::Matrix3d> H = TryEstimateHomography(na, nb);
        if (!H) break;
        T = *H;
        matched = na.size();
      }
      const auto [na, nb] = matches_of(T, grid);
      if (matched > 0 && na.size() >= 8)
        if (const auto H = TryEstimateHomography(na, nb)) best.transform = *H;
    }
    if (std::isfinite(best.score)) matches.push_back(best);
  }
  Impl::Finish(matches, hypotheses, o, r);
  return r;
}

std::vector<std::uint32_t> InvariantIndex::Candidates(const Eigen::VectorXd& code,
                                                      const Eigen::VectorXd& tol, size_t closest,
                                                      size_t max_hits) const {
  const Impl& m = *impl_;
  STRATVIEW_CHECK(m.built, "build() the index before looking codes up");
  STRATVIEW_CHECK(code.size() == m.dims && tol.size() == m.dims,
                  "code and tolerance must have " << m.dims << " entries");
  STRATVIEW_CHECK(code.allFinite() && tol.allFinite() && (tol.array() > 0).all(),
                  "code and tolerance must be finite, the tolerance positive");
  return Candidates(CodeBox{code, code - tol, code + tol, tol}, closest, max_hits);
}

std::vector<std::uint32_t> InvariantIndex::Candidates(const CodeBox& b, size_t closest,
                                                      size_t max_hits) const {
  const Impl& m = *impl_;
  STRATVIEW_CHECK(m.built, "build() the index before looking codes up");
  STRATVIEW_CHECK(b.code.size() == m.dims && b.lo.size() == m.dims && b.hi.size() == m.dims,
                  "code and box must have " << m.dims << " entries");
  STRATVIEW_CHECK(b.code.allFinite() && b.lo.allFinite() && b.hi.allFinite() &&
                      (b.lo.array() <= b.code.array()).all() &&
                      (b.code.array() <= b.hi.array()).all() && (b.lo.array() < b.hi.array()).all(),
                  "code and box must be finite, lo ≤ code ≤ hi and lo < hi");
  std::vector<std::uint32_t> hits;
  std::vector<std::pair<double, std::uint32_t>> scored;
  if (!m.Closest(b.code, Impl::HalfWidth(b), b.lo, b.hi, closest, max_hits, hits, scored, false))
    return {};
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

}  // namespace stratview
