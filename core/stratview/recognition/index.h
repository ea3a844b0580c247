// Invariant-based indexing and recognition of planar and space models (seed 001 §8: grouping →
// indexing → verification; a hash table of invariants, O(iᵏ) look-ups instead of matching every
// model in every alignment, O(λ iᵏ mᵏ)).
//
// kind = plane (points in an image plane; transform: 3×3, x_q ∼ T x_m)
//   Grouping rule (stated, linear in the number of points): every point with each 4-subset of
//   its `neighbours` nearest neighbours (default 6 → 15 groups per point); with group = 6 (the
//   default at the projective level), each 5-subset (default 7 neighbours → 21 groups per point).
//   Codes of a 5-point group, labelling-free, one per level:
//     projective — the five pencil j-invariants (seed 001 §7.2, plane.h), sorted, as
//                  log(j − 27/4 + 1) (2 degrees of freedom);
//     affine     — the 10 triangle areas over their sum, sorted (4 dof);
//     similarity — the 10 pairwise distances over their sum, sorted (6 dof).
//   Codes of a 6-point group (group = 6): projective — the 30 pencil j's (each point with each 4
//   of the other five: the five-point j's of the six five-point subsets), sorted, as above (4
//   dof); affine — the 20 triangle areas over their sum (6 dof); similarity — the 15 distances
//   over their sum (8 dof). More degrees of freedom make a code far more selective at the price
//   of groups that need six points to survive clutter and occlusion.
//   Local affine codes (IndexOptions::local_affine, the default at the projective level): the
//   affine codes of the groups, the query's tolerances widened by the view's deviation from an
//   affinity over the group (QueryOptions::affine_deviation), hypotheses and verification by
//   homographies. The projective codes need groups many σ across (a perspective view's depth
//   changes little over a group, so its affine code is nearly invariant; its projective code is
//   invariant but far noisier).
//   The measurements behind these defaults: benchmarks/results/defaults.md.
// kind = space (points of a 3D structure; transform: 4×4, X_q ∼ T X_m, and the 3×4 camera
//   P_0 T that projects the model into the query's first view)
//   Grouping: every point with each 5-subset of its `neighbours` nearest neighbours (default 7 →
//   21 groups per point); nearest in space (similarity), in the affinely normalised structure
//   (affine: centroid at the origin, second moments the identity, so neighbourhoods survive an
//   affinity), and for projective queries — whose frame has no meaningful distances — nearest
//   among the points' images in the first view (models: in space).
//   Codes of a 6-point group:
//     projective — for each of the 15 lines x_a x_b the j-invariant of the pencil of planes
//                  through it and the other four points (seed 001 §10.1, eq. 17 type; space.h),
//                  sorted, as log(j − 27/4 + 1) (3 dof);
//     affine     — the 15 tetrahedron volumes over their sum, sorted (6 dof);
//     similarity — the 15 pairwise distances over their sum, sorted (11 dof).
//   Local affine codes (IndexOptions::local_affine, the default at the projective level): the
//   models' affine codes; a query's groups are coded in the frame that sends its first camera's
//   principal plane to infinity (X ↦ (P₀¹X, P₀²X, C₀ᵀX, P₀³X): image coordinates and an affine
//   function of inverse depth, a projective image of the structure that is affine over a group
//   up to about ΔZ / Z, as a perspective view is), their tolerances widened by
//   QueryOptions::affine_deviation; hypotheses, verification and acceptance stay projective
//   (x ∼ P_c H X from the query's image observations).
// Each code also fixes a canonical labelling of its points (by the share of the j's / areas /
// volumes / distances at each point), which turns a code match into point correspondences.
// Tolerances: the covariance of the values a query code sorts (areas, distances, j's in the
// points' order) is propagated from the noise σ of the query's coordinates (uncertainty.h); each
// value's interval ± `tolerance_sigmas` σ is sorted end by end into the code's box (sorting is
// monotone, so the box holds the code whenever every value lies in its interval — also where
// values tie and swap under noise, which the sorted code's own first-order covariance misses).
// A candidate must lie in the box.
// Look-up structures: `kdtree`, a packed box tree in k-d order (leaves of 4 consecutive codes,
// nodes of 8 consecutive children, the order made by median splits on the widest dimension; box
// range search level by level), or a hash of quantile (equal-population) bins on the four
// dimensions of largest spread, probing every bucket the tolerance box overlaps.
// Verification: the transformation of the level (homography / affinity / similarity of the plane
// or of space) from the matched correspondences; plane: the model points mapped into the query,
// inliers within `inlier_px`; space: the model points mapped into the query frame and projected by
// every query camera; a model point is an inlier if a query point's observations all lie within
// `inlier_px` of its projections. Acceptance by a likelihood ratio: each mapped model point is an
// inlier with probability p1 = `detection_probability` if the model is there, p0 = (query point
// density)·π r² if not (space: the densest view's, ignoring the other views' extra evidence);
// log LR = k log(p1/p0) + (n − k) log((1 − p1)/(1 − p0)) over the n mapped model points inside
// the query's extent, k of them inliers, the points the hypothesis was fitted to left out;
// accepted if log LR exceeds `accept_log_lr` + log(number of hypotheses tested) (a
// Bonferroni-style false-alarm control).
//
// File format (little-endian, every array 8-byte aligned, no pointers: memory-mappable; one file
// holds a self-contained set of models, so an index can be sharded into several files):
//   "SVINDEX\0" · u32 version · u32 kind (0 plane, 1 space) · u32 level · u32 dims ·
//   u32 neighbours · u32 structure · u64 models · u64 codes · u64 points · f64 sigma ·
//   f64 reserved[2] (written as 1; once unused bin widths) · model table (u64 first_point, u64
//   num_points, u64 name_offset, u64 name_length) · points (f64 × 2 or 3) · names (u64 length,
//   bytes, padded) · codes (f32 × dims) · entries (u32 model, u32 p[group]) · u64 FNV-1a checksum
//   of everything before it. (The tree is the order of the codes — format 3; formats 1 and 2 hold
//   an implicit binary k-d tree's order and are reordered at load —; the hash is rebuilt on load.
//   A plane index's group size follows from dims: 5 / 10 / 10 for five points at the projective /
//   affine / similarity level, 30 / 20 / 15 for six; format 2 files hold five-point plane indexes.)
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "stratview/base/types.h"
#include "stratview/invariants/primitives.h"
#include "stratview/invariants/uncertainty.h"

namespace stratview {

enum class IndexStructure { kdtree, hash };
enum class IndexKind { plane, space };

struct IndexOptions {
  IndexKind kind = IndexKind::plane;
  Stratum level = Stratum::projective;  // projective, affine or similarity
  // Points per group: 5 or 6 (plane), 6 (space); 0 — 6 for projective planes (the 2-dof
  // five-point projective code is not selective enough under clutter), 5 for affine and
  // similarity planes, 6 for space.
  int group = 0;
  // Grouping: (group size − 1)-subsets of this many nearest neighbours; 0: 6 (plane, 5-point
  // groups), 7 (6-point groups, space).
  int neighbours = 0;
  // Expected noise of the query's image points in pixels (plane: the query points; space: the
  // observations, propagated through triangulation) — the code tolerances.
  double sigma = 1.0;
  IndexStructure structure = IndexStructure::kdtree;
  // Indexes at the projective level: group codes of the affine level — a perspective view is
  // affine over a small neighbourhood, up to a deviation of about δ·r at a group of radius r
  // where the depth (the homography's w) changes by a fraction δ across it — with the query
  // tolerances widened by that deviation (QueryOptions::affine_deviation); verification and
  // acceptance stay projective (homographies; space: 4×4 maps fitted to the query's images).
  // Projective codes of nearby points are uninformative where the points are few pixels apart (a
  // query box holds most of the index); a space query is coded in the local affine frame of its
  // first camera (see kind = space above). Ignored at the other levels (false in options()).
  bool local_affine = true;
  // std::invalid_argument for a level, group size, neighbour count or σ out of range.
  void Check() const;
};

enum class QueryStage { full, census, votes };
const char* QueryStageName(QueryStage s);
QueryStage QueryStageFromName(const std::string& name);  // std::invalid_argument if unknown

struct QueryOptions {
  int top_k = 5;
  double tolerance_sigmas = 3.0;
  double inlier_px = 0;  // 0: 3·sigma + 1 px
  double detection_probability = 0.5;
  // Log likelihood ratio needed, plus log(#hypotheses): under the absent-model hypothesis a
  // likelihood ratio has mean 1, so by Markov's inequality and the union over the hypotheses a
  // query accepts a false model with probability ≤ exp(−accept_log_lr) (10: ≤ 4.5e-5).
  double accept_log_lr = 10.0;
  // Hypotheses per verified model: its closest group matches, and as many minimal samples of its
  // most voted point pairs. Small objects need the larger budget (the log of the hypotheses
  // scored raises the acceptance threshold with it): benchmarks/results/defaults.md.
  int max_hypotheses_per_model = 100;
  // Votes per query code: its closest hits only, with every hit as close as the last (0: every
  // hit). An uninformative code (a noisy one whose tolerance box holds a large share of the index)
  // would otherwise cast millions of votes.
  int max_votes_per_code = 200;
  // A query code whose tolerance box holds more than this many codes is skipped as uninformative
  // (0: no limit): its votes would spread over the index, and collecting them dominates the
  // look-up time (an informative code's box holds tens of codes).
  int max_hits_per_code = 2000;
  // Plane indexes at the affine and similarity levels: report the homography fitted to the
  // verified matches (re-matched with it) — a plane's image is a homography of it, and a
  // perspective view is only approximately affine — rather than the level's map. The score and
  // acceptance are the level's either way.
  bool homography_pose = true;
  // Models verified, most voted first (0: max(4 · top_k, 64)). The projective code (2 dof) votes
  // almost uniformly, so the true model is often not among the first few.
  int max_models = 0;
  int min_points = 5;  // (space: at least 6)
  // Query grouping: (group − 1)-subsets of this many nearest neighbours (0: the index's). Larger
  // values let a model group survive clutter inserted into its neighbourhood (the LLAH idea) but
  // multiply the look-ups (and add random votes to the 2-dof projective code).
  int query_neighbours = 0;
  // Local affine codes (IndexOptions::local_affine): the deviation of the view of a group from an
  // affinity, as a fraction ρ of the group's radius r in the query; each point's tolerance σ
  // becomes √(σ² + (ρ r)²) (space: each point's covariance in the local affine frame grows by ρ²
  // times the group's second moments).
  double affine_deviation = 0.02;

  // Sharded queries (stratview.distributed.ShardedIndex): the three stages by which shards answer
  // exactly what one index over all their models answers. `census` looks the query codes up and
  // returns their hit counts and closest distances (QueryResult::code_hits / code_distances);
  // `votes` casts the votes and returns the models to verify with their weights
  // (QueryResult::model_votes); `full` (the default) also verifies.
  QueryStage stage = QueryStage::full;
  // Per query code, in look-up order (empty: max_votes_per_code / max_hits_per_code apply): the
  // squared scaled distance its votes may reach — the global max_votes_per_code-th closest —, or
  // < 0 for a code skipped as uninformative over all shards. Its size must equal the query's codes.
  std::vector<double> code_vote_limits;
  // Models are verified only when their weighted votes reach this (the global max_models-th).
  double min_vote_weight = 0;

  void Check() const;  // std::invalid_argument for an option out of its range
};

struct RecognitionMatch {
  std::string name;
  IndexKind kind = IndexKind::plane;
  double score = 0;  // log likelihood ratio of the best hypothesis
  Eigen::Matrix3d transform = Eigen::Matrix3d::Identity();  // plane: model → query (x_q ∼ T x_m)
  Eigen::Matrix4d transform3d = Eigen::Matrix4d::Identity();  // space: model → query (X_q ∼ T X_m)
  Matrix3x4d camera = Matrix3x4d::Zero();                     // space: P_0 T (model → first view)
  bool accepted = false;
  int inliers = 0;
  int model_points = 0;
  int votes = 0;
};

// A code with its tolerance box [lo, hi] (InvariantIndex::GroupCodeBox) and, per place, the
// first-order σ of the value sorted there (what votes are ranked and weighted by).
struct CodeBox {
  Eigen::VectorXd code, lo, hi, sd;
};

struct QueryResult {
  std::vector<RecognitionMatch> matches;  // ranked by score
  int query_codes = 0;
  long candidates = 0;  // votes cast (code hits kept, ≤ max_votes_per_code per query code)
  int uninformative_codes = 0;  // query codes skipped: more than max_hits_per_code hits
  long hypotheses = 0;          // hypotheses scored (the acceptance threshold adds their log)
  std::string status;           // "ok", or why nothing could be looked up
  // Stage census, per query code in look-up order: the codes in its box (max_hits_per_code + 1
  // when there are more) and the squared scaled distances of its closest max_votes_per_code of
  // them, ascending (empty when over the limit).
  std::vector<int> code_hits;
  std::vector<std::vector<double>> code_distances;
  // Stages votes and full: the models chosen for verification with their weighted votes (a vote
  // at d σ weighs exp(−d²/2)), most voted first.
  std::vector<std::pair<std::string, double>> model_votes;
};

// A space query: a 3D structure in the frame of the index level (projective: any frame) with the
// cameras that observed it, for verification by projection. observations[c][i] is point i's
// image in camera c, NaN where camera c does not see it.
struct SpaceQuery {
  Vector4dList points;  // homogeneous (a projective frame may hold points at its infinity)
  Matrix34dList cameras;
  std::vector<Vector2dList> observations;
};

class InvariantIndex {
 public:
  explicit InvariantIndex(const IndexOptions& options = {});
  ~InvariantIndex();
  InvariantIndex(InvariantIndex&&) noexcept;
  InvariantIndex& operator=(InvariantIndex&&) noexcept;

  // Throws for an empty name, a duplicate name, fewer than 5 points, non-finite points, or after
  // build().
  void AddModel(const std::string& name, const Vector2dList& points);  // plane index
  void AddModel(const std::string& name, const Vector3dList& points);  // space index (≥ 6 points)
  void Build();  // computes codes and the look-up structure; throws if no model gave a code
  QueryResult Query(const Vector2dList& points, const QueryOptions& options = {}) const;  // plane
  // Space index. Throws for inconsistent sizes (cameras vs observations vs points), no camera, or
  // non-finite input; too few points give an empty result with a status.
  QueryResult Query(const SpaceQuery& query, const QueryOptions& options = {}) const;

  // The indices of the stored codes inside the box code ± tolerance (the raw look-up, for
  // benchmarks and custom voting; requires Build(), a finite code and a positive tolerance):
  // with `closest` > 0 only that many, closest first in the tolerance-scaled distance
  // Σ ((x − code)/tolerance)² — what a query code votes with (QueryOptions::max_votes_per_code);
  // 0: all, unordered — and none when the box holds more than `max_hits` (> 0) codes
  // (QueryOptions::max_hits_per_code).
  std::vector<std::uint32_t> Candidates(const Eigen::VectorXd& code,
                                        const Eigen::VectorXd& tolerance, size_t closest = 0,
                                        size_t max_hits = 0) const;
  // The same for a box [lo, hi] about a code (what a query group casts, GroupCodeBox); closest
  // first in Σ ((x − code)/h)², h the larger of code − lo and hi − code per dimension.
  std::vector<std::uint32_t> Candidates(const CodeBox& box, size_t closest = 0,
                                        size_t max_hits = 0) const;
  Eigen::VectorXd StoredCode(size_t i) const;

  void Save(const std::string& path) const;             // requires Build()
  static InvariantIndex Load(const std::string& path);  // throws on any corruption / mismatch

  const IndexOptions& options() const;
  size_t num_models() const;
  size_t num_codes() const;
  size_t memory_bytes() const;
  std::vector<std::string> model_names() const;
  bool built() const;

  // The labelling-free code of five (or six) points at a level, and its canonical labelling.
  static Eigen::VectorXd GroupCode(const Vector2dList& five, Stratum level,
                                   std::vector<int>* order = nullptr);
  // The same for six points in space.
  static Eigen::VectorXd GroupCode(const Vector3dList& six, Stratum level,
                                   std::vector<int>* order = nullptr);
  static int CodeDimension(Stratum level, IndexKind kind = IndexKind::plane,
                           int group = 0);  // 0: the default group
  // GroupCode and its covariance for isotropic noise σ on the coordinates (the tolerances).
  static Uncertain GroupCodeWithCovariance(const Vector2dList& five, Stratum level, double sigma);
  static Uncertain GroupCodeWithCovariance(const Vector3dList& six, Stratum level, double sigma);
  // GroupCode with the tolerance box a query casts for it: the unsorted values' intervals
  // ± sigmas σ (isotropic noise σ on the coordinates), sorted end by end.
  static CodeBox GroupCodeBox(const Vector2dList& five, Stratum level, double sigma, double sigmas);
  // The file's trailing checksum (FNV-1a 64) of `n` bytes.
  static std::uint64_t FileChecksum(const char* data, size_t n);
  // The groups (indices of 5 points, centre first) of a point set under the grouping rule.
  static std::vector<std::array<int, 5>> Groups(const Vector2dList& points, int neighbours);
  // Plane, group = 6: indices of 6 points (centre first), 5-subsets of the `neighbours` nearest.
  static std::vector<std::array<int, 6>> SixGroups(const Vector2dList& points, int neighbours);
  // Space: indices of 6 points (centre first), 5-subsets of the `neighbours` nearest.
  static std::vector<std::array<int, 6>> Groups(const Vector3dList& points, int neighbours);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

std::string IndexStructureName(IndexStructure s);
IndexStructure IndexStructureFromName(const std::string& name);
std::string IndexKindName(IndexKind k);
IndexKind IndexKindFromName(const std::string& name);

}  // namespace stratview
