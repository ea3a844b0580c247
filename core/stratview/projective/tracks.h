// Feature tracks from pairwise matches: the input of the projective stage (multi-view issue).
// Nodes are features — (view, keypoint) pairs numbered 0 … n−1, node_view[i] the view of node
// i —, edges are matches between features of two different views. A track is a set of features,
// at most one per view, that are one scene point.
//
// Plain union–find over the matches (connected components) breaks at scale: every wrong match
// joins two tracks, and with a few per cent of wrong matches among the verified inliers the
// components percolate — on benchmarks/scale.py's 1000-view loop (5 % wrong matches) one
// component held 1.03 of the 1.25 million keypoints, and dropping every component with two
// features of one view (the usual rule) left 21 k of 156 k tracks (7.5 % of the observations);
// on a real set (Strecha entry-P10, pycolmap SIFT) 6 % of the observations were dropped that way.
// So components are grown under the constraint instead of checked after it:
//  1. each match is scored by its support — the number of features matched to both of its ends
//     (the triangles it closes: a true match of a track seen in three views closes one per extra
//     view, a wrong match to a random feature almost none);
//  2. matches are merged in order of decreasing support (ties in input order), and a merge that
//     would put two features of one view into one track is refused;
//  3. a refused match that closes a triangle is no random mismatch: its two tracks are linked by
//     more than one match (repeated structure — a façade's windows), and both are dropped, as
//     conflicting components were. On an entry-P10 database keeping them (3 % more
//     observations) led the projective stage to a reconstruction no camera model fitted; with
//     them dropped 55 787 of its 56 469 observations are kept (union–find: 53 260), and over
//     eight databases the focal error was 0.040–0.060 % (0.051–0.062 % with union–find).
// On the 1000-view loop: 146 907 tracks, 1.13 million observations (union–find: 21 186, 94 k).
// A wrong match can still join two tracks seen in disjoint sets of views; the projective stage's
// outlier rejection (incremental.h) is what removes its observations.
#pragma once

#include <utility>
#include <vector>

namespace stratview {

struct TrackStatistics {
  int matches = 0;    // distinct matches (an edge given twice, in either direction, counts once)
  int supported = 0;  // matches closing at least one triangle
  int refused = 0;    // merges refused (two features of one view in one track)
  int ambiguous = 0;  // components dropped: a refused match closing a triangle touched them
  int ambiguous_features = 0;  // their features
  int tracks = 0;              // tracks returned (≥ min_length features)
};

// Tracks (each a sorted list of nodes), ordered by their first node. node_view: the view of
// each node (≥ 0); matches: node pairs. Throws std::invalid_argument for a node out of range, a
// negative view, a match within one view, or min_length < 2.
std::vector<std::vector<int>> BuildTracks(const std::vector<int>& node_view,
                                          const std::vector<std::pair<int, int>>& matches,
                                          int min_length = 2, TrackStatistics* stats = nullptr);

}  // namespace stratview
