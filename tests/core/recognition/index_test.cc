// Invariant index (seed 001 §8): recognition of planar point models under perspective, noise,
// clutter and occlusion; false-alarm control; persistence and corrupted files.
#include "stratview/recognition/index.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <random>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "stratview/base/random.h"
#include "stratview/invariants/plane.h"
#include "testing/scale.h"

namespace stratview {
namespace {

Vector2dList RandomPattern(Random& rng, int n) {
  Vector2dList p;
  for (int i = 0; i < n; ++i) p.emplace_back(rng.Uniform(0, 640), rng.Uniform(0, 480));
  return p;
}

// A perspective view of the model plane: a homography close to a fronto-parallel similarity.
Eigen::Matrix3d RandomView(Random& rng) {
  const double th = rng.Uniform(-0.5, 0.5), s = rng.Uniform(0.7, 1.3);
  Eigen::Matrix3d S;
  S << s * std::cos(th), -s * std::sin(th), rng.Uniform(-50, 50), s * std::sin(th),
      s * std::cos(th), rng.Uniform(-50, 50), 0, 0, 1;
  Eigen::Matrix3d P = Eigen::Matrix3d::Identity();
  P(2, 0) = rng.Uniform(-4e-4, 4e-4);
  P(2, 1) = rng.Uniform(-4e-4, 4e-4);
  return P * S;
}

Vector2dList View(Random& rng, const Vector2dList& model, const Eigen::Matrix3d& H, double sigma,
                  double clutter, double occlusion) {
  Vector2dList q;
  for (const auto& p : model) {
    if (rng.Uniform(0, 1) < occlusion) continue;
    const Eigen::Vector2d y = (H * p.homogeneous()).hnormalized();
    q.emplace_back(y.x() + rng.Normal(0, sigma), y.y() + rng.Normal(0, sigma));
  }
  const int extra = static_cast<int>(clutter * static_cast<double>(model.size()));
  Eigen::Vector2d lo = q[0], hi = q[0];
  for (const auto& p : q) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  for (int i = 0; i < extra; ++i)
    q.emplace_back(rng.Uniform(lo.x(), hi.x()), rng.Uniform(lo.y(), hi.y()));
  std::shuffle(q.begin(), q.end(), rng.engine());
  return q;
}

struct Library {
  std::vector<Vector2dList> models;
  InvariantIndex index;
};

Library MakeLibrary(int n_models, const IndexOptions& o, std::uint64_t seed) {
  Random rng(seed);
  Library lib{{}, InvariantIndex(o)};
  for (int m = 0; m < n_models; ++m) {
    lib.models.push_back(RandomPattern(rng, 40));
    lib.index.AddModel("model" + std::to_string(m), lib.models.back());
  }
  lib.index.Build();
  return lib;
}

TEST(InvariantIndex, RecognisesEveryLevelUnderItsTransformationsWithClutterAndOcclusion) {
  // group 0: the level's default (six points at the projective level — local affine codes by
  // default —, five otherwise); the projective codes of six and five points are tested too.
  struct Case {
    Stratum level;
    int group;
    bool local_affine;
  };
  for (const auto& [level, group, local_affine] :
       std::vector<Case>{{Stratum::projective, 0, true},
                         {Stratum::projective, 6, false},
                         {Stratum::projective, 5, false},
                         {Stratum::affine, 0, false},
                         {Stratum::similarity, 0, false}}) {
    for (IndexStructure structure : {IndexStructure::kdtree, IndexStructure::hash}) {
      IndexOptions o;
      o.level = level;
      o.sigma = 0.5;
      o.structure = structure;
      o.group = group;
      o.local_affine = local_affine;
      // Six-point projective codes cost most (30 values, their gradients by automatic
      // differentiation): the sanitizer build runs fewer of them.
      const bool six = level == Stratum::projective && group != 5;
      Library lib = MakeLibrary(six ? testing::Trials(30, 6) : testing::Trials(30, 10), o, 5);
      Random rng(17);
      int correct = 0, trials = six ? testing::Trials(20, 2) : testing::Trials(20, 5);
      for (int t = 0; t < trials; ++t) {
        const int m =
            static_cast<int>(rng.Uniform(0, static_cast<double>(lib.models.size()) - 1e-9));
        Eigen::Matrix3d H = RandomView(rng);
        if (level != Stratum::projective) H.row(2) << 0, 0, 1;  // the level's own group
        if (level == Stratum::similarity) {
          const Eigen::Matrix2d A = H.topLeftCorner<2, 2>();
          H.topLeftCorner<2, 2>() =
              std::sqrt(std::abs(A.determinant())) *
              Eigen::Rotation2Dd(std::atan2(A(1, 0), A(0, 0))).toRotationMatrix();
        }
        // Affine and similarity codes (4 and 6 dof) and the six-point projective code (4 dof)
        // survive 20 % clutter and 20 % occlusion; the five-point projective code (2 dof) is
        // tested under perspective and noise only — its recall under clutter is measured in
        // benchmarks/recognition_benchmark.py, not asserted.
        const bool full = lib.index.options().group == 6 || level != Stratum::projective;
        const QueryResult r = lib.index.Query(View(rng, lib.models[static_cast<size_t>(m)], H, 0.5,
                                                   full ? 0.2 : 0.0, full ? 0.2 : 0.0));
        ASSERT_EQ(r.status, "ok");
        if (!r.matches.empty() && r.matches[0].name == "model" + std::to_string(m) &&
            r.matches[0].accepted)
          ++correct;
      }
      const std::string name = StratumName(level) + " " + IndexStructureName(structure) +
                               " groups of " + std::to_string(lib.index.options().group) +
                               (local_affine ? " local affine" : "");
      std::cout << name << ": " << correct << "/" << trials << "\n";
      EXPECT_GE(correct, trials - 1) << name;
    }
  }
}

// Median distance between where T and H put the model's points.
double MedianPoseError(const Eigen::Matrix3d& T, const Eigen::Matrix3d& H,
                       const Vector2dList& model) {
  std::vector<double> e;
  for (const auto& p : model)
    e.push_back(((T * p.homogeneous()).hnormalized() - (H * p.homogeneous()).hnormalized()).norm());
  std::nth_element(e.begin(), e.begin() + static_cast<long>(e.size() / 2), e.end());
  return e[e.size() / 2];
}

TEST(InvariantIndex, AffineIndexReportsTheHomographyOfAPerspectiveView) {
  IndexOptions o;
  o.level = Stratum::affine;
  o.sigma = 0.5;
  Library lib = MakeLibrary(testing::Trials(20, 6), o, 31);
  Random rng(32);
  int checked = 0;
  for (int t = 0; t < testing::Trials(10, 3); ++t) {
    const size_t m =
        static_cast<size_t>(rng.Uniform(0, static_cast<double>(lib.models.size()) - 1e-9));
    Eigen::Matrix3d H = RandomView(rng);
    H(2, 0) = std::copysign(2e-4, H(2, 0));  // perspective: ≈ ±12 % scale change across the model
    H(2, 1) = std::copysign(1.5e-4, H(2, 1));
    const Vector2dList q = View(rng, lib.models[m], H, 0.5, 0.0, 0.0);
    QueryOptions with, without;
    without.homography_pose = false;
    const QueryResult a = lib.index.Query(q, with), b = lib.index.Query(q, without);
    if (a.matches.empty() || !a.matches[0].accepted ||
        a.matches[0].name != "model" + std::to_string(m))
      continue;
    ++checked;
    ASSERT_FALSE(b.matches.empty());
    EXPECT_EQ(b.matches[0].name, a.matches[0].name);
    EXPECT_DOUBLE_EQ(b.matches[0].score,
                     a.matches[0].score);  // the pose does not change the evidence
    const double e_h = MedianPoseError(a.matches[0].transform, H, lib.models[m]);
    const double e_a = MedianPoseError(b.matches[0].transform, H, lib.models[m]);
    std::cout << "pose error: homography " << e_h << " px, affine " << e_a << " px; inliers "
              << a.matches[0].inliers << " of " << q.size() << "\n";
    EXPECT_LT(e_h, 0.5);
    EXPECT_LT(e_h, e_a);
  }
  EXPECT_GE(checked, testing::Trials(10, 3) - 2);
}

TEST(InvariantIndex, PureClutterIsNotAccepted) {
  IndexOptions o;  // projective, six-point groups
  o.sigma = 0.5;
  Library lib = MakeLibrary(testing::Trials(30, 6), o, 6);
  Random rng(18);
  int false_alarms = 0;
  for (int t = 0; t < testing::Trials(20, 2); ++t) {
    const QueryResult r = lib.index.Query(RandomPattern(rng, 50));
    for (const auto& m : r.matches) false_alarms += m.accepted;
  }
  EXPECT_EQ(false_alarms, 0);
}

// A small object: 25 points over 100 × 100 px, seen in perspective (the depth changes by up to
// ±30 % across it) with σ 0.5 px, 20 of its points and 6 clutter points. Its projective codes are
// noise (a six-point group spans ≈ 30 px); the local affine codes — the default at the projective
// level — find it, and absent objects of the same kind are not accepted.
TEST(InvariantIndex, LocalAffineCodesFindSmallObjectsInPerspective) {
  Random rng(41);
  const double extent = 100;
  auto pattern = [&] {
    Vector2dList p;
    for (int i = 0; i < 25; ++i) p.emplace_back(rng.Uniform(0, extent), rng.Uniform(0, extent));
    return p;
  };
  auto view = [&](const Vector2dList& model) {
    const double th = rng.Uniform(-0.5, 0.5), s = rng.Uniform(0.8, 1.2);
    Eigen::Matrix3d H;
    H << s * std::cos(th), -s * std::sin(th) + 0.2, 0, s * std::sin(th), s * std::cos(th), 0, 0, 0,
        1;
    Eigen::Matrix3d P = Eigen::Matrix3d::Identity();
    P(2, 0) = rng.Uniform(-0.3, 0.3) / extent;
    P(2, 1) = rng.Uniform(-0.3, 0.3) / extent;
    Vector2dList shown(model.begin(), model.begin() + 20);  // the others occluded
    return View(rng, shown, P * H, 0.5, 0.3, 0.0);
  };
  const int n_models = testing::Trials(20, 6);
  IndexOptions o;
  o.sigma = 0.5;
  InvariantIndex index(o);
  EXPECT_TRUE(index.options().local_affine);
  EXPECT_EQ(index.options().group, 6);
  std::vector<Vector2dList> models;
  for (int m = 0; m < n_models; ++m) {
    models.push_back(pattern());
    index.AddModel("m" + std::to_string(m), models.back());
  }
  index.Build();
  int found = 0, false_accepted = 0;
  const int trials = testing::Trials(20, 4);
  for (int t = 0; t < trials; ++t) {
    const int m = t % n_models;
    const QueryResult r = index.Query(view(models[static_cast<size_t>(m)]));
    found +=
        !r.matches.empty() && r.matches[0].accepted && r.matches[0].name == "m" + std::to_string(m);
    for (const auto& x : index.Query(view(pattern())).matches) false_accepted += x.accepted;
  }
  std::cout << "small objects found " << found << "/" << trials << ", absent accepted "
            << false_accepted << "\n";
  EXPECT_GE(found, trials - std::max(1, trials / 10));
  EXPECT_EQ(false_accepted, 0);
}

// The three query stages of a sharded index (stratview.distributed), run here on two indexes that
// split one library: with the global per-code limits from the census and the global
// max_models-th vote weight, the merged answer is the one index's (names, scores, poses).
TEST(InvariantIndex, ShardStagesAnswerWhatOneIndexAnswers) {
  IndexOptions o;
  o.level = Stratum::affine;
  o.sigma = 0.5;
  Random rng(31);
  InvariantIndex one(o), a(o), b(o);
  std::vector<Vector2dList> models;
  for (int m = 0; m < 16; ++m) {
    models.push_back(RandomPattern(rng, 30));
    const std::string name = "model" + std::to_string(m);
    one.AddModel(name, models.back());
    (m % 3 == 0 ? a : b).AddModel(name, models.back());
  }
  one.Build();
  a.Build();
  b.Build();
  const std::vector<const InvariantIndex*> shards = {&a, &b};
  for (int t = 0; t < 4; ++t) {
    const Vector2dList q =
        View(rng, models[static_cast<size_t>(5 * t % 16)], RandomView(rng), 0.5, 0.3, 0.2);
    QueryOptions qo;
    qo.top_k = 4;
    qo.max_votes_per_code = 2;  // limits that bind
    qo.max_models = 3;
    qo.max_hits_per_code = 60;
    const QueryResult ref = one.Query(q, qo);
    // Census: per code, the hits and closest distances of each shard → the global limits.
    QueryOptions census = qo;
    census.stage = QueryStage::census;
    std::vector<QueryResult> cs;
    for (const auto* s : shards) cs.push_back(s->Query(q, census));
    ASSERT_EQ(cs[0].code_hits.size(), static_cast<size_t>(ref.query_codes));
    std::vector<double> limits;
    for (size_t c = 0; c < cs[0].code_hits.size(); ++c) {
      std::vector<double> d;
      int hits = 0;
      for (const auto& r : cs) {
        hits += r.code_hits[c];
        d.insert(d.end(), r.code_distances[c].begin(), r.code_distances[c].end());
      }
      std::sort(d.begin(), d.end());
      limits.push_back(hits > qo.max_hits_per_code ? -1.0 : d.size() >= 2 ? d[1] : 1e300);
    }
    QueryOptions votes = qo;
    votes.stage = QueryStage::votes;
    votes.code_vote_limits = limits;
    std::vector<double> weights;
    for (const auto* s : shards)
      for (const auto& [name, w] : s->Query(q, votes).model_votes) weights.push_back(w);
    std::sort(weights.rbegin(), weights.rend());
    QueryOptions full = votes;
    full.stage = QueryStage::full;
    full.min_vote_weight = weights.size() >= 3 ? weights[2] : 0.0;
    std::vector<RecognitionMatch> merged;
    long hypotheses = 0;
    for (const auto* s : shards) {
      const QueryResult r = s->Query(q, full);
      merged.insert(merged.end(), r.matches.begin(), r.matches.end());
      hypotheses += r.hypotheses;
    }
    EXPECT_EQ(hypotheses, ref.hypotheses);
    std::sort(merged.begin(), merged.end(), [](const auto& x, const auto& y) {
      return x.score != y.score ? x.score > y.score : x.name < y.name;
    });
    merged.resize(std::min(merged.size(), ref.matches.size()));
    ASSERT_EQ(merged.size(), ref.matches.size());
    for (size_t i = 0; i < merged.size(); ++i) {
      EXPECT_EQ(merged[i].name, ref.matches[i].name);
      EXPECT_DOUBLE_EQ(merged[i].score, ref.matches[i].score);
      EXPECT_EQ(merged[i].votes, ref.matches[i].votes);
      EXPECT_LT((merged[i].transform - ref.matches[i].transform).norm(),
                1e-9 * ref.matches[i].transform.norm());
    }
  }
}

TEST(InvariantIndex, QueryOptionsAreChecked) {
  IndexOptions o;
  o.level = Stratum::affine;
  Library lib = MakeLibrary(2, o, 3);
  Random rng(4);
  const Vector2dList q = RandomPattern(rng, 20);
  QueryOptions bad;
  bad.detection_probability = 1.0;  // log(0) in the likelihood ratio
  EXPECT_THROW(lib.index.Query(q, bad), std::invalid_argument);
  bad = QueryOptions();
  bad.max_models = -1;
  EXPECT_THROW(lib.index.Query(q, bad), std::invalid_argument);
  bad = QueryOptions();
  bad.code_vote_limits = {1.0, 2.0};  // not one per query code
  EXPECT_THROW(lib.index.Query(q, bad), std::invalid_argument);
  bad = QueryOptions();
  bad.min_vote_weight = std::nan("");
  EXPECT_THROW(bad.Check(), std::invalid_argument);
  bad = QueryOptions();
  bad.affine_deviation = -0.1;
  EXPECT_THROW(lib.index.Query(q, bad), std::invalid_argument);
  EXPECT_THROW(QueryStageFromName("everything"), std::invalid_argument);
  EXPECT_EQ(QueryStageFromName(QueryStageName(QueryStage::census)), QueryStage::census);
}

TEST(InvariantIndex, SaveLoadRoundTripAndCorruptedFilesAreClearErrors) {
  IndexOptions o;
  o.sigma = 0.5;
  Library lib = MakeLibrary(8, o, 7);
  const auto dir = std::filesystem::temp_directory_path() / "stratview_index_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "index.svx").string();
  lib.index.Save(path);
  const InvariantIndex loaded = InvariantIndex::Load(path);
  EXPECT_EQ(loaded.num_codes(), lib.index.num_codes());
  EXPECT_EQ(loaded.model_names(), lib.index.model_names());
  Random rng(19);
  const Vector2dList q = View(rng, lib.models[3], RandomView(rng), 0.5, 0.2, 0.1);
  const QueryResult a = lib.index.Query(q), b = loaded.Query(q);
  ASSERT_FALSE(a.matches.empty());
  ASSERT_EQ(a.matches.size(), b.matches.size());
  EXPECT_EQ(a.matches[0].name, b.matches[0].name);
  EXPECT_DOUBLE_EQ(a.matches[0].score, b.matches[0].score);
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  auto write = [&](const std::string& s) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << s;
  };
  for (size_t n : {size_t{0}, size_t{7}, size_t{40}, bytes.size() / 2, bytes.size() - 1}) {
    write(bytes.substr(0, n));
    EXPECT_THROW(InvariantIndex::Load(path), std::invalid_argument) << n;
  }
  std::string flipped = bytes;
  flipped[bytes.size() / 3] ^= 0x20;
  write(flipped);
  try {
    InvariantIndex::Load(path);
    ADD_FAILURE() << "a corrupted file was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
  }
  std::string version = bytes;
  version[8] = 9;
  write(version);
  try {
    InvariantIndex::Load(path);
    ADD_FAILURE() << "a future version was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("version"), std::string::npos) << e.what();
  }
  EXPECT_THROW(InvariantIndex::Load((dir / "missing.svx").string()), std::invalid_argument);
  std::filesystem::remove_all(dir);
}

// Every stored code inside a box, by scanning them all (the reference for the tree and hash).
std::vector<std::uint32_t> BruteForce(const InvariantIndex& idx, const Eigen::VectorXd& lo,
                                      const Eigen::VectorXd& hi) {
  std::vector<std::uint32_t> out;
  for (size_t i = 0; i < idx.num_codes(); ++i) {
    const Eigen::VectorXd c = idx.StoredCode(i);
    if (((c - lo).array() >= 0).all() && ((hi - c).array() >= 0).all())
      out.push_back(static_cast<std::uint32_t>(i));
  }
  return out;
}

void ExpectLookUpsEqualBruteForce(const InvariantIndex& idx, std::uint64_t seed, int lookups) {
  Random rng(seed);
  Eigen::VectorXd lo = idx.StoredCode(0), hi = lo;
  for (size_t i = 1; i < idx.num_codes(); ++i) {
    lo = lo.cwiseMin(idx.StoredCode(i));
    hi = hi.cwiseMax(idx.StoredCode(i));
  }
  long found = 0;
  for (int k = 0; k < lookups; ++k) {
    // Boxes about stored codes (hits) and about random points, narrow to very wide.
    const double frac = std::pow(10.0, rng.Uniform(-3, -0.3));
    Eigen::VectorXd c = idx.StoredCode(
        static_cast<size_t>(rng.Uniform(0, 1) * static_cast<double>(idx.num_codes() - 1)));
    if (k % 2)
      for (int d = 0; d < c.size(); ++d) c(d) = rng.Uniform(lo(d), hi(d));
    const Eigen::VectorXd tol = frac * (hi - lo);
    std::vector<std::uint32_t> got = idx.Candidates(c, tol);
    std::sort(got.begin(), got.end());
    const std::vector<std::uint32_t> want = BruteForce(idx, c - tol, c + tol);
    std::vector<std::uint32_t> extra, missing;
    std::set_difference(got.begin(), got.end(), want.begin(), want.end(),
                        std::back_inserter(extra));
    std::set_difference(want.begin(), want.end(), got.begin(), got.end(),
                        std::back_inserter(missing));
    ASSERT_TRUE(extra.empty() && missing.empty())
        << extra.size() << " codes outside the box returned, " << missing.size()
        << " in the box missed (of " << want.size() << "); look-up " << k << " (box " << frac
        << " of the range)";
    found += static_cast<long>(want.size());
    // The k closest in the tolerance-scaled distance, closest first.
    std::vector<std::pair<double, std::uint32_t>> scored;
    for (const std::uint32_t i : want)
      scored.push_back({((idx.StoredCode(i) - c).array() / tol.array()).square().sum(), i});
    std::sort(scored.begin(), scored.end());
    const size_t k = 5;
    const std::vector<std::uint32_t> closest = idx.Candidates(c, tol, k);
    ASSERT_EQ(closest.size(), std::min(k, want.size()));
    for (size_t j = 0; j < closest.size(); ++j)
      EXPECT_NEAR(((idx.StoredCode(closest[j]) - c).array() / tol.array()).square().sum(),
                  scored[j].first, 1e-5 * (1 + scored[j].first))
          << "rank " << j;
    // An asymmetric box about c (what a query casts: sorted value intervals).
    CodeBox box{c, c, c, {}};
    for (int d = 0; d < c.size(); ++d) {
      box.lo(d) -= rng.Uniform(0.2, 1.0) * tol(d);
      box.hi(d) += rng.Uniform(0.2, 1.0) * tol(d);
    }
    std::vector<std::uint32_t> in_box = idx.Candidates(box);
    std::sort(in_box.begin(), in_box.end());
    ASSERT_EQ(in_box, BruteForce(idx, box.lo, box.hi))
        << "asymmetric box (" << frac << " of the range)";
  }
  EXPECT_GT(found, lookups);  // the boxes are not all empty
  // A box beyond the whole extent: every code once — the missing siblings of the packed tree's
  // last group (empty boxes) are not visited either.
  const Eigen::VectorXd mid = 0.5 * (lo + hi), wide = (hi - lo).array() + 1.0;
  std::vector<std::uint32_t> all = idx.Candidates(mid, wide);
  std::sort(all.begin(), all.end());
  ASSERT_EQ(all.size(), idx.num_codes());
  for (size_t i = 0; i < all.size(); ++i) ASSERT_EQ(all[i], i);
}

TEST(InvariantIndex, BoxLookUpsReturnExactlyTheCodesInTheBox) {
  struct Case {
    Stratum level;
    int group;
    bool local_affine;  // projective: affine codes (the default) or the projective ones
  };
  for (const IndexStructure s : {IndexStructure::kdtree, IndexStructure::hash})
    for (const Case& c : std::vector<Case>{{Stratum::projective, 5, false},
                                           {Stratum::projective, 6, false},
                                           {Stratum::projective, 6, true},
                                           {Stratum::affine, 5, false},
                                           {Stratum::affine, 6, false},
                                           {Stratum::similarity, 5, false},
                                           {Stratum::similarity, 6, false}}) {
      SCOPED_TRACE(IndexStructureName(s) + " " + StratumName(c.level) + " groups of " +
                   std::to_string(c.group) + (c.local_affine ? " local affine" : ""));
      IndexOptions o;
      o.level = c.level;
      o.structure = s;
      o.group = c.group;
      o.local_affine = c.local_affine;
      Library lib = MakeLibrary(testing::Trials(12, 4), o, 23);
      EXPECT_EQ(lib.index.options().group, c.group);
      EXPECT_EQ(lib.index.options().local_affine, c.local_affine);
      EXPECT_EQ(static_cast<int>(lib.index.StoredCode(0).size()),
                InvariantIndex::CodeDimension(c.local_affine ? Stratum::affine : c.level,
                                              IndexKind::plane, c.group));
      ExpectLookUpsEqualBruteForce(lib.index, 5, testing::Trials(200, 50));
      // The same after a save/load round trip (the tree is re-derived from the stored codes).
      const auto path =
          (std::filesystem::temp_directory_path() / "stratview_lookup_test.svx").string();
      lib.index.Save(path);
      const InvariantIndex loaded = InvariantIndex::Load(path);
      // The group size and the code level follow from the level and the code dimension.
      EXPECT_EQ(loaded.options().group, c.group);
      EXPECT_EQ(loaded.options().local_affine, c.local_affine);
      ExpectLookUpsEqualBruteForce(loaded, 5, testing::Trials(100, 25));
      std::filesystem::remove(path);
    }
}

// The unsorted values of a five- or six-point group, computed independently of the index.
// Projective (from the library's symmetric five-point invariants): per five-point subset (the
// point left out 0…5), per point of the subset, log(j − 27/4 + 1) of the pencil at that point;
// affine: the triangle areas (i < j < k) over their sum; similarity: the distances (i < j) over
// their sum.
Eigen::VectorXd UnsortedValues(const Vector2dList& f, Stratum level) {
  const int n = static_cast<int>(f.size());
  std::vector<double> v;
  if (level == Stratum::projective) {
    for (int out = n == 6 ? 0 : -1; out < (n == 6 ? 6 : 0); ++out) {
      Vector3dList h;
      for (int i = 0; i < n; ++i)
        if (i != out) h.push_back(f[static_cast<size_t>(i)].homogeneous());
      const SymmetricFiveInvariants s = SymmetricFivePointInvariants(h);
      std::array<double, 5> t{};
      for (int k = 0; k < 5; ++k)
        t[static_cast<size_t>(s.order[static_cast<size_t>(k)])] =
            std::log(s.j(k) - 27.0 / 4.0 + 1.0);
      v.insert(v.end(), t.begin(), t.end());
    }
  } else {
    double total = 0;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        const Eigen::Vector2d a = f[static_cast<size_t>(i)], b = f[static_cast<size_t>(j)];
        if (level == Stratum::affine) {
          for (int k = j + 1; k < n; ++k) {
            const Eigen::Vector2d c = f[static_cast<size_t>(k)];
            v.push_back(0.5 * std::abs((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x()));
          }
        } else {
          v.push_back((a - b).norm());
        }
      }
    for (const double x : v) total += x;
    for (double& x : v) x /= total;
  }
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

TEST(InvariantIndex, QueryBoxesHaveTheVariancesOfTheValuesGradients) {
  // A query box differentiates the values automatically; the reference here by central
  // differences with Richardson extrapolation (error O(h⁴), h = 0.002 px): the per-value σ and
  // hence every box end agree to 1e-9 of the box width.
  Random rng(41);
  const double sigma = 0.7, sigmas = 3.0;
  for (int trial = 0; trial < 150; ++trial) {
    const int n = trial % 2 ? 5 : 6;
    const Stratum level = trial % 3 == 0   ? Stratum::projective
                          : trial % 3 == 1 ? Stratum::affine
                                           : Stratum::similarity;
    SCOPED_TRACE(StratumName(level) + ", " + std::to_string(n) + " points");
    Vector2dList f;
    for (int k = 0; k < n; ++k) f.emplace_back(rng.Uniform(0, 640), rng.Uniform(0, 480));
    const Eigen::VectorXd v = UnsortedValues(f, level);
    Eigen::VectorXd var = Eigen::VectorXd::Zero(v.size());
    for (int k = 0; k < n; ++k)
      for (int c = 0; c < 2; ++c) {
        auto diff = [&](double h) {
          Vector2dList a = f, b = f;
          a[static_cast<size_t>(k)](c) += h;
          b[static_cast<size_t>(k)](c) -= h;
          return ((UnsortedValues(a, level) - UnsortedValues(b, level)) / (2 * h)).eval();
        };
        const Eigen::VectorXd d = (4 * diff(0.001) - diff(0.002)) / 3;
        var += (sigma * d).cwiseAbs2();
      }
    std::vector<double> lo(static_cast<size_t>(v.size())), hi(lo.size());
    for (Eigen::Index i = 0; i < v.size(); ++i) {
      lo[static_cast<size_t>(i)] = v(i) - sigmas * std::sqrt(var(i)) - 1e-6;
      hi[static_cast<size_t>(i)] = v(i) + sigmas * std::sqrt(var(i)) + 1e-6;
    }
    std::sort(lo.begin(), lo.end());
    std::sort(hi.begin(), hi.end());
    const CodeBox box = InvariantIndex::GroupCodeBox(f, level, sigma, sigmas);
    ASSERT_EQ(box.lo.size(), v.size());
    for (Eigen::Index i = 0; i < v.size(); ++i) {
      const double width = hi[static_cast<size_t>(i)] - lo[static_cast<size_t>(i)];
      EXPECT_NEAR(box.lo(i), lo[static_cast<size_t>(i)], 1e-9 * width)
          << "trial " << trial << ", end " << i;
      EXPECT_NEAR(box.hi(i), hi[static_cast<size_t>(i)], 1e-9 * width)
          << "trial " << trial << ", end " << i;
    }
    EXPECT_TRUE(box.code.isApprox(InvariantIndex::GroupCode(f, level), 1e-12));
  }
  // Degenerate groups stay a clear error.
  Vector2dList line;
  for (int k = 0; k < 6; ++k) line.emplace_back(10.0 * k, 5.0 * k + 1);
  for (const Stratum level : {Stratum::projective, Stratum::affine})
    EXPECT_THROW(InvariantIndex::GroupCodeBox(line, level, 0.5, 3.0), std::invalid_argument);
  const Vector2dList same(5, Eigen::Vector2d(3, 4));
  EXPECT_THROW(InvariantIndex::GroupCodeBox(same, Stratum::similarity, 0.5, 3.0),
               std::invalid_argument);
}

TEST(InvariantIndex, SortedValueIntervalsHoldTheCodesOfNoisyPerspectiveViews) {
  // The box a query casts (GroupCodeBox: each unsorted value's ±kσ interval, sorted end by end)
  // against the ±kσ box of the sorted code's own first-order covariance: on the same groups of
  // noisy perspective views, the exact code of the model group must lie in the box. Sorting is
  // monotone, so the sorted box holds it whenever every value lies in its interval; the covariance
  // box misses it where values tie and swap (measured here, 600 groups: projective 0.94 → 0.97,
  // affine 0.98 → 0.99, similarity 0.998 both).
  Random rng(41);
  const double sigma = 0.5, k = 3.5;
  for (const Stratum level : {Stratum::projective, Stratum::affine, Stratum::similarity}) {
    SCOPED_TRACE(StratumName(level));
    int n = 0, in_sorted = 0, in_cov = 0;
    while (n < testing::Trials(600, 150)) {
      const Vector2dList model = RandomPattern(rng, 30);
      const Eigen::Matrix3d H = RandomView(rng);
      const auto groups = InvariantIndex::Groups(model, 6);
      const auto& g =
          groups[static_cast<size_t>(rng.Uniform(0, 1) * static_cast<double>(groups.size() - 1))];
      Vector2dList exact, noisy;
      for (const int i : g) {
        exact.push_back((H * model[static_cast<size_t>(i)].homogeneous()).hnormalized());
        noisy.push_back(exact.back() + Eigen::Vector2d(rng.Normal(0, sigma), rng.Normal(0, sigma)));
      }
      Eigen::VectorXd truth;
      CodeBox box;
      Uncertain u;
      try {
        truth = InvariantIndex::GroupCode(exact, level);
        box = InvariantIndex::GroupCodeBox(noisy, level, sigma, k);
        u = InvariantIndex::GroupCodeWithCovariance(noisy, level, sigma);
      } catch (const std::invalid_argument&) {
        continue;
      }
      ++n;
      ASSERT_LT((box.code - InvariantIndex::GroupCode(noisy, level)).cwiseAbs().maxCoeff(), 1e-12);
      ASSERT_TRUE((box.lo.array() <= box.code.array()).all() &&
                  (box.code.array() <= box.hi.array()).all());
      in_sorted +=
          (truth.array() >= box.lo.array()).all() && (truth.array() <= box.hi.array()).all();
      const Eigen::ArrayXd sd = u.covariance.diagonal().cwiseMax(0).cwiseSqrt().array() * k + 1e-6;
      in_cov += ((truth - u.value).array().abs() <= sd).all();
    }
    const double sorted = static_cast<double>(in_sorted) / n, cov = static_cast<double>(in_cov) / n;
    std::cout << StratumName(level) << ": true code in the sorted-interval box " << sorted
              << ", in the covariance box " << cov << " (" << n << " groups)\n";
    EXPECT_GE(in_sorted, in_cov);
    EXPECT_GE(sorted, level == Stratum::projective ? 0.96 : 0.98);
  }
  // Well separated values: the box is the covariance box (no value's interval crosses another's).
  Vector2dList five{{0, 0}, {100, 3}, {40, 90}, {170, 130}, {-60, 200}};
  const CodeBox box = InvariantIndex::GroupCodeBox(five, Stratum::similarity, 0.01, 3.0);
  const Uncertain u = InvariantIndex::GroupCodeWithCovariance(five, Stratum::similarity, 0.01);
  const Eigen::VectorXd sd = u.covariance.diagonal().cwiseSqrt();
  EXPECT_LT((box.hi - box.code - 3 * sd).cwiseAbs().maxCoeff(), 1e-5 * sd.maxCoeff() + 1.1e-6);
  EXPECT_LT((box.code - box.lo - 3 * sd).cwiseAbs().maxCoeff(), 1e-5 * sd.maxCoeff() + 1.1e-6);
  EXPECT_THROW(InvariantIndex::GroupCodeBox(five, Stratum::similarity, 0.0, 3.0),
               std::invalid_argument);
  EXPECT_THROW(InvariantIndex::GroupCodeBox(five, Stratum::similarity, 0.5, -1.0),
               std::invalid_argument);
  EXPECT_THROW(InvariantIndex::GroupCodeBox(Vector2dList(five.begin(), five.begin() + 4),
                                            Stratum::affine, 0.5, 3.0),
               std::invalid_argument);
}

TEST(InvariantIndex, SixPointCodesAreInvariantAndLabellingFree) {
  Random rng(51);
  Eigen::Matrix3d H;
  H << 1.1, 0.2, 30, -0.15, 0.9, 10, 3e-4, -2e-4, 1;
  Eigen::Matrix3d A = H;
  A.row(2) << 0, 0, 1;
  const double c = std::cos(0.7), s = std::sin(0.7);
  Eigen::Matrix3d S;
  S << 1.4 * c, -1.4 * s, -20, 1.4 * s, 1.4 * c, 5, 0, 0, 1;
  for (const auto& [level, T, dims] : std::vector<std::tuple<Stratum, Eigen::Matrix3d, int>>{
           {Stratum::projective, H, 30}, {Stratum::affine, A, 20}, {Stratum::similarity, S, 15}}) {
    SCOPED_TRACE(StratumName(level));
    EXPECT_EQ(InvariantIndex::CodeDimension(level, IndexKind::plane, 6), dims);
    for (int t = 0; t < 20; ++t) {
      const Vector2dList six = RandomPattern(rng, 6);
      Vector2dList moved;
      for (const auto& p : six) moved.push_back((T * p.homogeneous()).hnormalized());
      std::vector<int> perm{0, 1, 2, 3, 4, 5};
      std::shuffle(perm.begin(), perm.end(), rng.engine());
      Vector2dList shuffled;
      for (const int i : perm) shuffled.push_back(moved[static_cast<size_t>(i)]);
      std::vector<int> o1, o2;
      const Eigen::VectorXd a = InvariantIndex::GroupCode(six, level, &o1),
                            b = InvariantIndex::GroupCode(shuffled, level, &o2);
      ASSERT_EQ(a.size(), dims);
      EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-9 * (1 + a.cwiseAbs().maxCoeff()));
      // The canonical labelling follows the points: the k-th labelled point is the same point.
      for (int k = 0; k < 6; ++k)
        EXPECT_EQ(perm[static_cast<size_t>(o2[static_cast<size_t>(k)])],
                  o1[static_cast<size_t>(k)]);
    }
  }
  // The projective six-point code is the five-point codes of the six five-point subsets, pooled.
  const Vector2dList six = RandomPattern(rng, 6);
  std::vector<double> pooled;
  for (int out = 0; out < 6; ++out) {
    Vector2dList five;
    for (int i = 0; i < 6; ++i)
      if (i != out) five.push_back(six[static_cast<size_t>(i)]);
    const Eigen::VectorXd c5 = InvariantIndex::GroupCode(five, Stratum::projective);
    pooled.insert(pooled.end(), c5.data(), c5.data() + c5.size());
  }
  std::sort(pooled.begin(), pooled.end());
  EXPECT_LT((InvariantIndex::GroupCode(six, Stratum::projective) -
             Eigen::Map<const Eigen::VectorXd>(pooled.data(), 30))
                .cwiseAbs()
                .maxCoeff(),
            1e-12);
  // Bad group sizes and models too small for their groups.
  IndexOptions bad;
  bad.group = 4;
  EXPECT_THROW(InvariantIndex{bad}, std::invalid_argument);
  bad.group = 5;
  bad.kind = IndexKind::space;
  EXPECT_THROW(InvariantIndex{bad}, std::invalid_argument);
  IndexOptions six_groups;
  six_groups.group = 6;
  six_groups.neighbours = 4;
  EXPECT_THROW(InvariantIndex{six_groups}, std::invalid_argument);
  six_groups.neighbours = 0;
  InvariantIndex idx(six_groups);
  EXPECT_EQ(idx.options().neighbours, 7);
  EXPECT_THROW(idx.AddModel("five", RandomPattern(rng, 5)), std::invalid_argument);
  EXPECT_THROW(InvariantIndex::GroupCode(RandomPattern(rng, 7), Stratum::projective),
               std::invalid_argument);
  EXPECT_EQ(InvariantIndex(IndexOptions{}).options().group,
            6);  // projective planes: six by default
  // IndexOptions::Check is what the constructor applies.
  EXPECT_NO_THROW(IndexOptions().Check());
  EXPECT_THROW(bad.Check(), std::invalid_argument);
  IndexOptions o;
  o.neighbours = 13;
  EXPECT_THROW(o.Check(), std::invalid_argument);
  o.neighbours = 5;  // six-point groups (the projective default) need ≥ 5 neighbours
  EXPECT_NO_THROW(o.Check());
  o.neighbours = 4;
  EXPECT_THROW(o.Check(), std::invalid_argument);
  o.group = 5;  // five-point groups need ≥ 4
  EXPECT_NO_THROW(o.Check());
  o.sigma = 0;
  EXPECT_THROW(o.Check(), std::invalid_argument);
  o.sigma = 1;
  o.level = Stratum::euclidean;
  EXPECT_THROW(o.Check(), std::invalid_argument);
}

TEST(InvariantIndex, ReadsFormatOneAndTwoFiles) {
  // Files written by format 1 (k-d splits cycling over the dimensions, leaves of 8) and format 2
  // (an implicit binary k-d tree, widest-dimension splits, leaves of 16), kept in the fuzz
  // corpus: they load — reordered into the packed tree — and their look-ups are exact; saved
  // again (format 3) and loaded, the same codes in the same order.
  for (const char* name : {"seed_v1_affine_hash.svx", "seed_v1_projective_kdtree.svx",
                           "seed_v1_similarity_kdtree.svx", "seed_v1_space_similarity_kdtree.svx",
                           "seed_affine_hash.svx", "seed_projective6_kdtree.svx",
                           "seed_similarity_kdtree.svx", "seed_space_similarity_kdtree.svx"}) {
    SCOPED_TRACE(name);
    const InvariantIndex idx =
        InvariantIndex::Load(std::string(STRATVIEW_SOURCE_DIR) + "/data/fuzz/index/" + name);
    EXPECT_EQ(idx.num_models(), 2u);
    ExpectLookUpsEqualBruteForce(idx, 3, 100);
    const std::string path = ::testing::TempDir() + "/v3_" + name;
    idx.Save(path);
    const InvariantIndex again = InvariantIndex::Load(path);
    ASSERT_EQ(again.num_codes(), idx.num_codes());
    for (size_t i = 0; i < idx.num_codes(); ++i)
      ASSERT_EQ(again.StoredCode(i), idx.StoredCode(i)) << i;
  }
}

TEST(InvariantIndex, BadInputIsAClearError) {
  InvariantIndex idx;
  EXPECT_THROW(idx.AddModel("", RandomPattern(*std::make_unique<Random>(1), 10)),
               std::invalid_argument);
  Random rng(2);
  EXPECT_THROW(idx.AddModel("few", RandomPattern(rng, 4)), std::invalid_argument);
  EXPECT_THROW(idx.Build(), std::invalid_argument);                        // no models
  EXPECT_THROW(idx.Query(RandomPattern(rng, 10)), std::invalid_argument);  // not built
  idx.AddModel("a", RandomPattern(rng, 20));
  EXPECT_THROW(idx.AddModel("a", RandomPattern(rng, 20)), std::invalid_argument);  // duplicate
  idx.Build();
  EXPECT_THROW(idx.AddModel("b", RandomPattern(rng, 20)), std::invalid_argument);  // after build
  EXPECT_EQ(idx.Query(RandomPattern(rng, 3)).status.rfind("too few", 0), 0u);
  IndexOptions bad;
  bad.level = Stratum::euclidean;
  EXPECT_THROW(InvariantIndex{bad}, std::invalid_argument);
  bad.level = Stratum::projective;
  bad.sigma = -1;
  EXPECT_THROW(InvariantIndex{bad}, std::invalid_argument);
  // Collinear models give no code.
  InvariantIndex line;
  Vector2dList l;
  for (int i = 0; i < 10; ++i) l.emplace_back(i, 2 * i);
  line.AddModel("line", l);
  EXPECT_THROW(line.Build(), std::invalid_argument);
}

}  // namespace
}  // namespace stratview
