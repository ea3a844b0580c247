#include "stratview/projective/tracks.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <stdexcept>

namespace stratview {
namespace {

// Every track holds at most one feature of each view.
void ExpectOneFeaturePerView(const std::vector<std::vector<int>>& tracks,
                             const std::vector<int>& node_view) {
  for (const auto& t : tracks) {
    std::set<int> views;
    for (int node : t) EXPECT_TRUE(views.insert(node_view[node]).second);
  }
}

TEST(BuildTracks, AWrongMatchThatClosesNoTriangleDoesNotJoinTwoTracks) {
  // Views 0, 1, 2; point A seen as nodes 0, 1, 2 and point B as 3, 4, 5 (views 0, 1, 2 each).
  // All true matches within A and within B, and one wrong match 0–4 (view 0 of A to view 1 of
  // B), given first: plain union–find would make one track of all six and drop it.
  const std::vector<int> node_view{0, 1, 2, 0, 1, 2};
  const std::vector<std::pair<int, int>> matches{{0, 4}, {0, 1}, {1, 2}, {0, 2},
                                                 {3, 4}, {4, 5}, {3, 5}, {2, 1}};
  TrackStatistics st;
  const auto tracks = BuildTracks(node_view, matches, 2, &st);
  ASSERT_EQ(tracks.size(), 2u);
  EXPECT_EQ(tracks[0], (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(tracks[1], (std::vector<int>{3, 4, 5}));
  EXPECT_EQ(st.matches, 7);    // 2–1 is 1–2 again
  EXPECT_EQ(st.supported, 6);  // the true matches each close one triangle, the wrong one none
  EXPECT_EQ(st.refused, 1);
  EXPECT_EQ(st.tracks, 2);
  EXPECT_EQ(st.ambiguous, 0);
  // min_length 4: neither track is long enough.
  EXPECT_TRUE(BuildTracks(node_view, matches, 4).empty());
}

TEST(BuildTracks, TwoTracksLinkedByMatchesThatCloseTrianglesAreDropped) {
  // Repeated structure: point A (nodes 0, 1, 2 in views 0, 1, 2) and point B (3, 4, 5 in the
  // same views), and B's view-1 feature also matched to A's view-0 and view-2 features (0–4,
  // 2–4: each closes the triangle 0–4–2 with the true match 0–2). A third track C (6, 7) is
  // left alone.
  const std::vector<int> node_view{0, 1, 2, 0, 1, 2, 0, 1};
  const std::vector<std::pair<int, int>> matches{{0, 1}, {1, 2}, {0, 2}, {3, 4}, {4, 5},
                                                 {3, 5}, {0, 4}, {2, 4}, {6, 7}};
  TrackStatistics st;
  const auto tracks = BuildTracks(node_view, matches, 2, &st);
  ASSERT_EQ(tracks.size(), 1u);
  EXPECT_EQ(tracks[0], (std::vector<int>{6, 7}));
  EXPECT_EQ(st.ambiguous, 2);
  EXPECT_EQ(st.ambiguous_features, 6);
  EXPECT_GE(st.refused, 1);
}

TEST(BuildTracks, RecoversTheTracksOfALoopWithFivePercentWrongMatches) {
  // A loop of 60 views; each of 3000 points is seen in 8 consecutive views, every pair of its
  // features matched, and 5 % of the matches replaced by a match to a random feature of the
  // same second view (seeded). Plain connected components percolate (one holds most features).
  std::mt19937 rng(7);
  const int views = 60, points = 3000, length = 8;
  std::vector<int> node_view, node_point;
  std::vector<std::vector<int>> features_of_view(views);
  std::vector<std::vector<int>> point_nodes(points);
  for (int p = 0; p < points; ++p) {
    const int first = static_cast<int>(rng() % views);
    for (int k = 0; k < length; ++k) {
      const int v = (first + k) % views;
      point_nodes[p].push_back(static_cast<int>(node_view.size()));
      features_of_view[v].push_back(static_cast<int>(node_view.size()));
      node_view.push_back(v), node_point.push_back(p);
    }
  }
  std::vector<std::pair<int, int>> matches;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int p = 0; p < points; ++p)
    for (int i = 0; i < length; ++i)
      for (int j = i + 1; j < length; ++j) {
        const int a = point_nodes[p][i];
        int b = point_nodes[p][j];
        if (u(rng) < 0.05) {
          const auto& f = features_of_view[node_view[b]];
          b = f[rng() % f.size()];
        }
        matches.emplace_back(a, b);
      }
  std::shuffle(matches.begin(), matches.end(), rng);
  TrackStatistics st;
  const auto tracks = BuildTracks(node_view, matches, 2, &st);
  ExpectOneFeaturePerView(tracks, node_view);
  // Features in a track whose other features are mostly of their own point.
  int correct = 0;
  for (const auto& t : tracks) {
    std::map<int, int> votes;
    for (int node : t) ++votes[node_point[node]];
    for (int node : t) correct += 2 * votes[node_point[node]] > static_cast<int>(t.size());
  }
  const double recovered = static_cast<double>(correct) / static_cast<double>(node_view.size());
  EXPECT_GT(recovered, 0.95) << st.tracks << " tracks, " << st.refused << " refused";
  EXPECT_GT(st.refused, 0);
  // The same matches under plain union–find, conflicting components dropped.
  std::vector<int> parent(node_view.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  for (const auto& [a, b] : matches) parent[find(a)] = find(b);
  std::map<int, std::vector<int>> comp;
  for (int i = 0; i < static_cast<int>(node_view.size()); ++i) comp[find(i)].push_back(i);
  int kept = 0;
  for (const auto& [r, nodes] : comp) {
    std::set<int> vs;
    bool conflict = false;
    for (int node : nodes) conflict |= !vs.insert(node_view[node]).second;
    if (!conflict && nodes.size() >= 2) kept += static_cast<int>(nodes.size());
  }
  EXPECT_LT(kept, static_cast<int>(node_view.size()) / 2)
      << "the scene no longer percolates: the test shows nothing";
}

TEST(BuildTracks, BadInputIsAClearError) {
  const std::vector<int> node_view{0, 1, 1};
  EXPECT_THROW(BuildTracks(node_view, {{0, 3}}), std::invalid_argument);   // out of range
  EXPECT_THROW(BuildTracks(node_view, {{-1, 1}}), std::invalid_argument);  // negative node
  EXPECT_THROW(BuildTracks(node_view, {{1, 2}}), std::invalid_argument);   // one view
  EXPECT_THROW(BuildTracks(node_view, {{0, 1}}, 1), std::invalid_argument);
  EXPECT_THROW(BuildTracks({0, -1}, {{0, 1}}), std::invalid_argument);
  EXPECT_TRUE(BuildTracks({}, {}).empty());
}

}  // namespace
}  // namespace stratview
