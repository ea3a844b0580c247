// Invariant-based indexing and recognition of planar point models (seed 001 §8: grouping →
// indexing → verification; a hash table of invariants, O(iᵏ) look-ups instead of matching every
// model in every alignment, O(λ iᵏ mᵏ)).
//
// Grouping rule (stated, linear in the number of points): every point with each 4-subset of its
// `neighbours` nearest neighbours (default 6 → 15 groups per point).
// Codes of a 5-point group, labelling-free, one per level:
//   projective — the five pencil j-invariants (seed 001 §7.2, plane.h), sorted, as log(j − 27/4 + 1)
//                (2 degrees of freedom);
//   affine     — the 10 triangle areas over their sum, sorted (4 dof);
//   similarity — the 10 pairwise distances over their sum, sorted (6 dof).
// Each code also fixes a canonical labelling of its five points (projective: by pencil j;
// affine/similarity: by the share of areas/distances at each point), which turns a code match
// into five point correspondences.
// Tolerances: each query code's covariance is propagated from the pixel noise σ (uncertainty.h);
// a candidate must lie within `tolerance_sigmas` standard deviations in every dimension.
// Look-up structures: a k-d tree (box range search) or a hash of quantile (equal-population) bins
// on the four dimensions of largest spread, probing every bucket the tolerance box overlaps.
// Verification: the transformation of the level (homography / affinity / similarity) from the
// matched correspondences, the model points mapped into the query, inliers within `inlier_px`;
// acceptance by a likelihood ratio: each mapped model point is an inlier with probability
// p1 = `detection_probability` if the model is there, p0 = (query point density)·π r² if not;
// log LR = k log(p1/p0) + (n − k) log((1 − p1)/(1 − p0)) over the n mapped model points inside
// the query's extent, k of them inliers, the five the hypothesis was fitted to left out; accepted if log LR exceeds
// `accept_log_lr` + log(number of hypotheses tested) (a Bonferroni-style false-alarm control).
//
// File format (little-endian, every array 8-byte aligned, no pointers: memory-mappable; one file
// holds a self-contained set of models, so an index can be sharded into several files):
//   "SVINDEX\0" · u32 version · u32 kind · u32 level · u32 dims · u32 neighbours · u32 reserved ·
//   u64 models · u64 codes · u64 points · f64 sigma · f64 bin_width[2] ·
//   model table (u64 first_point, u64 num_points, u64 name_offset, u64 name_length) ·
//   points (f64 x, y) · names (bytes, padded) · codes (f32 × dims) · entries (u32 model, u32 p[5]) ·
//   k-d tree (u32 permutation) · u64 FNV-1a checksum of everything before it.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "stratview/base/types.h"
#include "stratview/invariants/primitives.h"
#include "stratview/invariants/uncertainty.h"

namespace stratview {

enum class IndexStructure { kdtree, hash };

struct IndexOptions {
  Stratum level = Stratum::projective;  // projective, affine or similarity
  int neighbours = 6;                   // grouping: 4-subsets of this many nearest neighbours
  double sigma = 1.0;                   // expected pixel noise (tolerances, bin widths)
  IndexStructure structure = IndexStructure::kdtree;
};

struct QueryOptions {
  int top_k = 5;
  double tolerance_sigmas = 3.0;
  double inlier_px = 0;               // 0: 3·sigma + 1 px
  double detection_probability = 0.5;
  double accept_log_lr = 20.0;        // log likelihood ratio needed (plus log #hypotheses)
  int max_hypotheses_per_model = 50;
  // Models verified, most voted first (0: max(4 · top_k, 64)). The projective code (2 dof) votes
  // almost uniformly, so the true model is often not among the first few: measured on 120 models,
  // recall without clutter 0.33 verifying 20, 1.0 verifying all.
  int max_models = 0;
  int min_points = 5;
  // Query grouping: 4-subsets of this many nearest neighbours (0: the index's). Larger values let
  // a model group survive clutter inserted into its neighbourhood (the LLAH idea) but multiply
  // the look-ups; measured: it does not help the 2-dof projective code (more random votes).
  int query_neighbours = 0;
};

struct RecognitionMatch {
  std::string name;
  double score = 0;                 // log likelihood ratio of the best hypothesis
  Eigen::Matrix3d transform = Eigen::Matrix3d::Identity();  // model → query (x_q ∼ T x_m)
  bool accepted = false;
  int inliers = 0;
  int model_points = 0;
  int votes = 0;
};

struct QueryResult {
  std::vector<RecognitionMatch> matches;  // ranked by score
  int query_codes = 0;
  long candidates = 0;                    // code look-up hits
  std::string status;                     // "ok", or why nothing could be looked up
};

class InvariantIndex {
 public:
  explicit InvariantIndex(const IndexOptions& options = {});
  ~InvariantIndex();
  InvariantIndex(InvariantIndex&&) noexcept;
  InvariantIndex& operator=(InvariantIndex&&) noexcept;

  // Throws for an empty name, a duplicate name, fewer than 5 points, non-finite points, or after build().
  void AddModel(const std::string& name, const Vector2dList& points);
  void Build();  // computes codes and the look-up structure; throws if no model gave a code
  QueryResult Query(const Vector2dList& points, const QueryOptions& options = {}) const;

  // The indices of the stored codes inside the box code ± tolerance (the raw look-up, for
  // benchmarks and custom voting). Requires Build().
  std::vector<std::uint32_t> Candidates(const Eigen::VectorXd& code, const Eigen::VectorXd& tolerance) const;
  Eigen::VectorXd StoredCode(size_t i) const;

  void Save(const std::string& path) const;  // requires Build()
  static InvariantIndex Load(const std::string& path);  // throws on any corruption / mismatch

  const IndexOptions& options() const;
  size_t num_models() const;
  size_t num_codes() const;
  size_t memory_bytes() const;
  std::vector<std::string> model_names() const;
  bool built() const;

  // The labelling-free code of five points at a level, and its canonical labelling.
  static Eigen::VectorXd GroupCode(const Vector2dList& five, Stratum level, std::vector<int>* order = nullptr);
  static int CodeDimension(Stratum level);
  // GroupCode and its covariance for isotropic noise σ on the ten coordinates (the tolerances).
  static Uncertain GroupCodeWithCovariance(const Vector2dList& five, Stratum level, double sigma);
  // The file's trailing checksum (FNV-1a 64) of `n` bytes.
  static std::uint64_t FileChecksum(const char* data, size_t n);
  // The groups (indices of 5 points, centre first) of a point set under the grouping rule.
  static std::vector<std::array<int, 5>> Groups(const Vector2dList& points, int neighbours);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

std::string IndexStructureName(IndexStructure s);
IndexStructure IndexStructureFromName(const std::string& name);

}  // namespace stratview
