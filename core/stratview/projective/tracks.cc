#include "stratview/projective/tracks.h"

#include <algorithm>
#include <numeric>

#include "stratview/base/check.h"

namespace stratview {

namespace {

// Union–find whose components carry the sorted set of their views; a union of two components
// sharing a view is refused.
class ViewDisjointSets {
 public:
  explicit ViewDisjointSets(const std::vector<int>& node_view)
      : node_view_(node_view),
        parent_(node_view.size()),
        views_(node_view.size()),
        ambiguous_(node_view.size(), 0) {
    std::iota(parent_.begin(), parent_.end(), 0);
  }
  int Find(int a) {
    while (parent_[a] != a) a = parent_[a] = parent_[parent_[a]];
    return a;
  }
  // False when a and b are in different components that share a view (nothing merged).
  bool Unite(int a, int b) {
    a = Find(a), b = Find(b);
    if (a == b) return true;
    const int one_a = node_view_[a], one_b = node_view_[b];  // a root's view set when it is alone
    const int* pa = views_[a].empty() ? &one_a : views_[a].data();
    const int* pb = views_[b].empty() ? &one_b : views_[b].data();
    const size_t na = std::max<size_t>(views_[a].size(), 1),
                 nb = std::max<size_t>(views_[b].size(), 1);
    std::vector<int> merged(na + nb);
    std::merge(pa, pa + na, pb, pb + nb, merged.begin());
    if (std::adjacent_find(merged.begin(), merged.end()) != merged.end()) return false;
    if (na < nb) std::swap(a, b);
    parent_[b] = a;
    ambiguous_[a] = ambiguous_[a] || ambiguous_[b];
    views_[a] = std::move(merged);
    std::vector<int>().swap(views_[b]);
    return true;
  }

  // The component of a is marked (and so is every component it is merged into).
  void MarkAmbiguous(int a) { ambiguous_[Find(a)] = 1; }
  bool Ambiguous(int a) { return ambiguous_[Find(a)] != 0; }

 private:
  const std::vector<int>& node_view_;
  std::vector<int> parent_;
  std::vector<std::vector<int>> views_;  // at roots; empty: the root's own view only
  std::vector<char> ambiguous_;          // at roots
};

}  // namespace

std::vector<std::vector<int>> BuildTracks(const std::vector<int>& node_view,
                                          const std::vector<std::pair<int, int>>& matches,
                                          int min_length, TrackStatistics* stats) {
  STRATVIEW_CHECK(min_length >= 2, "min_length must be ≥ 2, got " << min_length);
  const int n = static_cast<int>(node_view.size());
  for (int v : node_view) STRATVIEW_CHECK(v >= 0, "node views must be ≥ 0, got " << v);
  // Distinct matches as (low, high, first position in the input).
  struct Edge {
    int a, b, first;
  };
  std::vector<Edge> edges;
  edges.reserve(matches.size());
  for (size_t k = 0; k < matches.size(); ++k) {
    const auto [a, b] = matches[k];
    STRATVIEW_CHECK(a >= 0 && a < n && b >= 0 && b < n, "match " << k << " (" << a << ", " << b
                                                                 << ") has a node out of range [0, "
                                                                 << n << ")");
    STRATVIEW_CHECK(node_view[a] != node_view[b], "match " << k << " (" << a << ", " << b
                                                           << ") joins two features of view "
                                                           << node_view[a]);
    edges.push_back({std::min(a, b), std::max(a, b), static_cast<int>(k)});
  }
  std::sort(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) {
    return x.a != y.a ? x.a < y.a : x.b != y.b ? x.b < y.b : x.first < y.first;
  });
  edges.erase(std::unique(edges.begin(), edges.end(),
                          [](const Edge& x, const Edge& y) { return x.a == y.a && x.b == y.b; }),
              edges.end());
  // Adjacency (CSR, sorted lists: the edges are sorted by (a, b), so b's lists fill in order
  // only for the a side — sort each list afterwards).
  std::vector<int> start(n + 1, 0);
  for (const Edge& e : edges) ++start[e.a + 1], ++start[e.b + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<int> adj(start.back()), fill(start.begin(), start.end() - 1);
  for (const Edge& e : edges) adj[fill[e.a]++] = e.b, adj[fill[e.b]++] = e.a;
  for (int i = 0; i < n; ++i) std::sort(adj.begin() + start[i], adj.begin() + start[i + 1]);
  // Support: common neighbours of the two ends (sorted-list intersection).
  std::vector<int> support(edges.size(), 0);
  for (size_t k = 0; k < edges.size(); ++k) {
    const int* p = adj.data() + start[edges[k].a];
    const int* pe = adj.data() + start[edges[k].a + 1];
    const int* q = adj.data() + start[edges[k].b];
    const int* qe = adj.data() + start[edges[k].b + 1];
    while (p < pe && q < qe) {
      if (*p < *q) {
        ++p;
      } else if (*q < *p) {
        ++q;
      } else {
        ++support[k], ++p, ++q;
      }
    }
  }
  std::vector<int> order(edges.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int x, int y) {
    return support[x] != support[y] ? support[x] > support[y] : edges[x].first < edges[y].first;
  });
  ViewDisjointSets sets(node_view);
  TrackStatistics st;
  st.matches = static_cast<int>(edges.size());
  for (int k : order) {
    st.supported += support[k] > 0;
    if (sets.Unite(edges[k].a, edges[k].b)) continue;
    ++st.refused;
    // A refused match that closes a triangle is no random mismatch: the two tracks are linked
    // by at least two matches (repeated structure); both are dropped.
    if (support[k] > 0) sets.MarkAmbiguous(edges[k].a), sets.MarkAmbiguous(edges[k].b);
  }
  std::vector<int> root(n), count(n, 0);
  for (int i = 0; i < n; ++i) ++count[root[i] = sets.Find(i)];
  std::vector<int> track_of(n, -1);  // −2: an ambiguous component
  std::vector<std::vector<int>> tracks;
  for (int i = 0; i < n; ++i) {  // ascending nodes: tracks ordered by first node, each sorted
    const int r = root[i];
    if (count[r] < min_length) continue;
    if (track_of[r] == -1 && sets.Ambiguous(r)) track_of[r] = -2, ++st.ambiguous;
    if (track_of[r] == -2) {
      ++st.ambiguous_features;
      continue;
    }
    if (track_of[r] < 0) track_of[r] = static_cast<int>(tracks.size()), tracks.emplace_back();
    tracks[track_of[r]].push_back(i);
  }
  st.tracks = static_cast<int>(tracks.size());
  if (stats) *stats = st;
  return tracks;
}

}  // namespace stratview
