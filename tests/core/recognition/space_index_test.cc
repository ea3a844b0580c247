// Invariant index of space models (seed 001 §8 with the six-point invariants of §10): 3D point
// structures recognised from a two-view reconstruction known up to the index level's group
// (projective / affine / similarity), with image noise, clutter and occlusion; codes and the
// estimate of the map of space checked against their definitions.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <filesystem>
#include <iostream>

#include "stratview/base/random.h"
#include "stratview/invariants/primitives.h"
#include "stratview/projective/reconstruction.h"
#include "stratview/recognition/index.h"
#include "testing/scale.h"

namespace stratview {
namespace {

// A point structure: points scattered in a random box. (Four coplanar points make the
// projective and affine six-point codes degenerate, so points on planar faces give few codes at
// those levels; see the VGG test for real, mostly planar structures.)
Vector3dList RandomStructure(Random& rng, int n) {
  const Eigen::Vector3d half(rng.Uniform(0.5, 1.0), rng.Uniform(0.5, 1.0), rng.Uniform(0.5, 1.0));
  Vector3dList p;
  for (int i = 0; i < n; ++i)
    p.push_back(Eigen::Vector3d(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1))
                    .cwiseProduct(half));
  return p;
}

Eigen::Matrix4d LevelTransform(Random& rng, Stratum level) {
  if (level == Stratum::projective) return rng.SpaceHomography();
  if (level == Stratum::affine) return rng.SpaceAffinity();
  Eigen::Matrix4d S = Eigen::Matrix4d::Identity();
  S.topLeftCorner<3, 3>() = rng.Uniform(0.2, 5) * rng.Rotation();
  S.topRightCorner<3, 1>() =
      Eigen::Vector3d(rng.Uniform(-3, 3), rng.Uniform(-3, 3), rng.Uniform(-3, 3));
  return S;
}

// Two views of the model (a share occluded) plus clutter points of the scene around it, noisy
// images, triangulated, everything expressed in a frame changed by a random map of the level.
SpaceQuery TwoViewQuery(Random& rng, const Vector3dList& model, Stratum level, double sigma,
                        double clutter, double occlusion) {
  const Eigen::Matrix3d A = rng.Intrinsics();
  Matrix34dList P = {rng.CameraWithIntrinsics(A), rng.CameraWithIntrinsics(A)};
  Vector3dList X;
  for (const auto& p : model)
    if (rng.Uniform(0, 1) >= occlusion) X.push_back(p);
  const int extra = static_cast<int>(clutter * static_cast<double>(model.size()));
  for (int i = 0; i < extra; ++i)
    X.emplace_back(rng.Uniform(-1.2, 1.2), rng.Uniform(-1.2, 1.2), rng.Uniform(-1.2, 1.2));
  std::shuffle(X.begin(), X.end(), rng.engine());
  const Eigen::Matrix4d H = LevelTransform(rng, level);
  SpaceQuery q;
  q.observations.resize(2);
  for (const auto& x : X) {
    Vector3dList xs;
    for (int c = 0; c < 2; ++c) {
      const Eigen::Vector2d y = (P[static_cast<size_t>(c)] * x.homogeneous()).hnormalized() +
                                Eigen::Vector2d(rng.Normal(0, sigma), rng.Normal(0, sigma));
      q.observations[static_cast<size_t>(c)].push_back(y);
      xs.push_back(y.homogeneous());
    }
    q.points.push_back(H * TriangulatePoint(P, xs));
  }
  const Eigen::Matrix4d Hi = H.inverse();
  for (const auto& p : P) q.cameras.push_back(p * Hi);
  return q;
}

TEST(EstimateTransform3D, RecoversEveryLevelExactly) {
  Random rng(3);
  for (Stratum level : {Stratum::projective, Stratum::affine, Stratum::similarity}) {
    const Eigen::Matrix4d H = LevelTransform(rng, level);
    Vector4dList a, b;
    for (int i = 0; i < 12; ++i) {
      a.push_back(rng.PointNearOrigin());
      b.push_back(H * a.back());
    }
    const Eigen::Matrix4d E = EstimateTransform3D(a, b, level);
    const double s = (E.array() * H.array()).sum() / E.squaredNorm();
    EXPECT_LT((s * E - H).norm() / H.norm(), 1e-9) << StratumName(level);
  }
  Vector4dList coplanar, other;
  for (int i = 0; i < 8; ++i) {
    coplanar.emplace_back(rng.Uniform(-1, 1), rng.Uniform(-1, 1), 0, 1);
    other.push_back(rng.PointNearOrigin());
  }
  EXPECT_THROW(EstimateTransform3D(coplanar, other, Stratum::projective), std::invalid_argument);
  EXPECT_THROW(EstimateTransform3D(coplanar, other, Stratum::affine), std::invalid_argument);
  EXPECT_THROW(
      EstimateTransform3D(Vector4dList(2, Eigen::Vector4d(0, 0, 0, 1)),
                          Vector4dList(2, Eigen::Vector4d(0, 0, 0, 1)), Stratum::similarity),
      std::invalid_argument);
}

TEST(SpaceGroupCode, IsInvariantUnderTheLevelAndIndependentOfTheLabelling) {
  Random rng(4);
  for (Stratum level : {Stratum::projective, Stratum::affine, Stratum::similarity}) {
    for (int t = 0; t < 20; ++t) {
      Vector3dList six;
      for (int i = 0; i < 6; ++i) six.push_back(rng.PointNearOrigin().head<3>());
      std::vector<int> order;
      const Eigen::VectorXd c = InvariantIndex::GroupCode(six, level, &order);
      ASSERT_EQ(c.size(), InvariantIndex::CodeDimension(level, IndexKind::space));
      const Eigen::Matrix4d H = LevelTransform(rng, level);
      Vector3dList moved;
      std::vector<int> perm = {3, 0, 5, 1, 4, 2};
      for (int i : perm)
        moved.push_back((H * six[static_cast<size_t>(i)].homogeneous()).hnormalized());
      std::vector<int> order2;
      const Eigen::VectorXd c2 = InvariantIndex::GroupCode(moved, level, &order2);
      EXPECT_LT((c - c2).norm() / c.norm(), 1e-9) << StratumName(level);
      // The canonical labelling names the same points.
      for (int k = 0; k < 6; ++k)
        EXPECT_EQ(perm[static_cast<size_t>(order2[static_cast<size_t>(k)])],
                  order[static_cast<size_t>(k)]);
    }
  }
  Vector3dList coplanar;
  for (int i = 0; i < 6; ++i) coplanar.emplace_back(rng.Uniform(-1, 1), rng.Uniform(-1, 1), 0);
  for (Stratum level : {Stratum::projective, Stratum::affine})
    EXPECT_THROW(InvariantIndex::GroupCode(coplanar, level), std::invalid_argument)
        << StratumName(level);
}

struct SpaceLibrary {
  std::vector<Vector3dList> models;
  InvariantIndex index;
};

SpaceLibrary MakeSpaceLibrary(int n, const IndexOptions& o, std::uint64_t seed) {
  Random rng(seed);
  SpaceLibrary lib{{}, InvariantIndex(o)};
  for (int m = 0; m < n; ++m) {
    // 40 points per structure; 20 under the sanitizers (memory safety, ~50× slower codes).
    lib.models.push_back(RandomStructure(rng, testing::Trials(40, 20)));
    lib.index.AddModel("structure" + std::to_string(m), lib.models.back());
  }
  lib.index.Build();
  return lib;
}

IndexOptions ProjectiveSpaceOptions(double sigma) {
  IndexOptions o;
  o.kind = IndexKind::space;
  o.level = Stratum::projective;
  o.sigma = sigma;
  return o;
}

// `trials` two-view queries (20 % clutter and occlusion) of random structures of the library:
// (accepted at rank 1, other models accepted). An accepted match's camera must project the model
// onto the first view.
std::pair<int, int> CountRecognised(const SpaceLibrary& lib, Random& rng, Stratum level,
                                    double sigma, int trials) {
  int correct = 0, false_alarms = 0;
  for (int t = 0; t < trials; ++t) {
    const int m = static_cast<int>(rng.Uniform(0, static_cast<double>(lib.models.size()) - 1e-9));
    const SpaceQuery q =
        TwoViewQuery(rng, lib.models[static_cast<size_t>(m)], level, sigma, 0.2, 0.2);
    const QueryResult r = lib.index.Query(q);
    EXPECT_EQ(r.status, "ok");
    if (!r.matches.empty() && r.matches[0].name == "structure" + std::to_string(m) &&
        r.matches[0].accepted) {
      ++correct;
      const RecognitionMatch& best = r.matches[0];
      EXPECT_LT((best.camera - q.cameras[0] * best.transform3d).norm(), 1e-9 * best.camera.norm());
    }
    for (size_t k = 1; k < r.matches.size(); ++k) false_alarms += r.matches[k].accepted;
  }
  return {correct, false_alarms};
}

// Each level at the image noise it is claimed for: the similarity code (11 dof) at σ = 0.5 px; the
// affine (6 dof) and projective (3 dof) six-point codes of two-view reconstructions are far more
// sensitive to depth noise — measured recall@1 over σ is in benchmarks/results/recognition.md
// (at σ = 0.5 px, 20 % clutter + occlusion: projective ≈ 0, affine ≈ 0.8) — so they are asserted at
// σ = 0.05 px here, which checks codes, labelling, hypotheses and verification end to end.
// The projective level is run with both codes: the local affine ones (the default, asserted at
// σ = 0.5 px in the next test too) and the projective ones (local_affine = false).
TEST(SpaceIndex, RecognisesStructuresFromTwoViewReconstructionsAtEveryLevel) {
  for (const auto& [level, local] :
       std::vector<std::pair<Stratum, bool>>{{Stratum::projective, true},
                                             {Stratum::projective, false},
                                             {Stratum::affine, true},
                                             {Stratum::similarity, true}}) {
    IndexOptions o;
    o.kind = IndexKind::space;
    o.level = level;
    o.local_affine = local;
    o.sigma = level == Stratum::similarity ? 0.5 : 0.05;
    SpaceLibrary lib = MakeSpaceLibrary(testing::Trials(24, 6), o, 11);
    Random rng(23);
    const int trials = testing::Trials(10, 2);
    const auto [correct, false_alarms] = CountRecognised(lib, rng, level, o.sigma, trials);
    std::cout << StratumName(level)
              << (local && level == Stratum::projective ? " (local affine)" : "") << ": " << correct
              << "/" << trials << "\n";
    EXPECT_GE(correct, trials - 1) << StratumName(level);
    EXPECT_EQ(false_alarms, 0) << StratumName(level);
  }
}

// Local affine codes (the projective default): the query's groups coded in the frame that sends
// its first camera's principal plane to infinity. At σ = 0.5 px, where the projective codes of
// two-view reconstructions find almost nothing (benchmark: recall 0.05), they find the structure
// (benchmark: 1.00 / 0.95 on two draws of 20 queries).
TEST(SpaceIndex, ProjectiveLocalAffineCodesRecogniseAtHalfAPixel) {
  SpaceLibrary lib = MakeSpaceLibrary(testing::Trials(24, 6), ProjectiveSpaceOptions(0.5), 31);
  ASSERT_TRUE(lib.index.options().local_affine);
  Random rng(32);
  const int trials = testing::Trials(10, 2);
  const auto [correct, false_alarms] = CountRecognised(lib, rng, Stratum::projective, 0.5, trials);
  std::cout << "projective, local affine codes, σ 0.5 px: " << correct << "/" << trials << "\n";
  EXPECT_GE(correct, trials - 2);
  EXPECT_EQ(false_alarms, 0);
}

TEST(SpaceIndex, AnAbsentStructureIsNotAccepted) {
  SpaceLibrary lib = MakeSpaceLibrary(testing::Trials(24, 6), ProjectiveSpaceOptions(0.5), 12);
  Random rng(24);
  int false_alarms = 0;
  for (int t = 0; t < testing::Trials(4, 1); ++t) {
    const Vector3dList other = RandomStructure(rng, testing::Trials(40, 20));  // not in the index
    const QueryResult r =
        lib.index.Query(TwoViewQuery(rng, other, Stratum::projective, 0.5, 0.2, 0.0));
    ASSERT_EQ(r.status, "ok");
    for (const auto& m : r.matches) false_alarms += m.accepted;
  }
  EXPECT_EQ(false_alarms, 0);
}

TEST(SpaceIndex, SaveLoadRoundTripAndBadInput) {
  IndexOptions o;
  o.kind = IndexKind::space;
  o.level = Stratum::similarity;
  o.sigma = 0.5;
  o.structure = IndexStructure::hash;
  SpaceLibrary lib = MakeSpaceLibrary(5, o, 13);
  const auto dir = std::filesystem::temp_directory_path() / "stratview_space_index_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "space.svx").string();
  lib.index.Save(path);
  const InvariantIndex loaded = InvariantIndex::Load(path);
  EXPECT_EQ(loaded.options().kind, IndexKind::space);
  EXPECT_EQ(loaded.num_codes(), lib.index.num_codes());
  Random rng(25);
  const SpaceQuery q = TwoViewQuery(rng, lib.models[2], Stratum::similarity, 0.5, 0.2, 0.1);
  const QueryResult a = lib.index.Query(q), b = loaded.Query(q);
  ASSERT_FALSE(a.matches.empty());
  EXPECT_EQ(a.matches[0].name, "structure2");
  EXPECT_EQ(a.matches[0].name, b.matches[0].name);
  EXPECT_DOUBLE_EQ(a.matches[0].score, b.matches[0].score);
  // A projective index records which codes it holds (15 values either way).
  for (const bool local : {true, false}) {
    IndexOptions po = o;
    po.level = Stratum::projective;
    po.local_affine = local;
    SpaceLibrary plib = MakeSpaceLibrary(3, po, 14);
    const std::string ppath = (dir / "projective.svx").string();
    plib.index.Save(ppath);
    const InvariantIndex back = InvariantIndex::Load(ppath);
    EXPECT_EQ(back.options().local_affine, local);
    const SpaceQuery pq = TwoViewQuery(rng, plib.models[1], Stratum::projective, 0.05, 0.2, 0.1);
    const QueryResult pa = plib.index.Query(pq), pb = back.Query(pq);
    ASSERT_EQ(pa.matches.size(), pb.matches.size());
    if (!pa.matches.empty()) EXPECT_DOUBLE_EQ(pa.matches[0].score, pb.matches[0].score);
    EXPECT_EQ(pa.query_codes, pb.query_codes);
  }
  std::filesystem::remove_all(dir);
  // Files written before local affine space codes hold projective ones; the dimension tells.
  for (const auto& [name, kind_local] :
       std::vector<std::pair<std::string, bool>>{{"seed_space_projective_hash.svx", false},
                                                 {"seed_space_projective_local_hash.svx", true}}) {
    const InvariantIndex seed =
        InvariantIndex::Load(std::string(STRATVIEW_SOURCE_DIR) + "/data/fuzz/index/" + name);
    EXPECT_EQ(seed.options().local_affine, kind_local) << name;
    EXPECT_EQ(seed.StoredCode(0).size(), kind_local ? 20 : 15) << name;
  }

  // Wrong kinds of input.
  EXPECT_THROW(lib.index.Query(Vector2dList(10, Eigen::Vector2d(1, 2))), std::invalid_argument);
  InvariantIndex fresh(o);
  EXPECT_THROW(fresh.AddModel("flat", Vector2dList(10, Eigen::Vector2d(1, 2))),
               std::invalid_argument);
  EXPECT_THROW(fresh.AddModel("few", Vector3dList(5, Eigen::Vector3d(1, 2, 3))),
               std::invalid_argument);
  InvariantIndex plane;
  EXPECT_THROW(plane.AddModel("solid", Vector3dList(10, Eigen::Vector3d(1, 2, 3))),
               std::invalid_argument);
  SpaceQuery bad = q;
  bad.cameras.clear();
  EXPECT_THROW(lib.index.Query(bad), std::invalid_argument);
  bad = q;
  bad.observations[1].pop_back();
  EXPECT_THROW(lib.index.Query(bad), std::invalid_argument);
  bad = q;
  bad.points[0](0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(lib.index.Query(bad), std::invalid_argument);
  SpaceQuery few = q;
  few.points.resize(5);
  for (auto& ob : few.observations) ob.resize(5);
  EXPECT_EQ(lib.index.Query(few).status.rfind("too few", 0), 0u);
  // Points seen in one view only cannot be coded.
  SpaceQuery one = q;
  for (auto& x : one.observations[1]) x.setConstant(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(lib.index.Query(one).status.rfind("too few", 0), 0u);
  // Coplanar structures give no projective/affine code.
  IndexOptions po = o;
  po.level = Stratum::affine;
  InvariantIndex flat(po);
  Vector3dList pts;
  for (int i = 0; i < 20; ++i) pts.emplace_back(rng.Uniform(-1, 1), rng.Uniform(-1, 1), 0);
  flat.AddModel("flat", pts);
  EXPECT_THROW(flat.Build(), std::invalid_argument);
}

}  // namespace
}  // namespace stratview
