#include "stratview/recognition/features.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <set>

#include "stratview/base/check.h"

namespace stratview {

namespace {

// Calls f(i, j) once for each unordered pair of a segment i and one of its k nearest segments
// (by midpoint distance).
template <typename Point, typename F>
void ForNeighbourPairs(const std::vector<Point>& mid, int k_neighbours, F&& f) {
  const size_t n = mid.size();
  std::set<std::pair<size_t, size_t>> done;
  std::vector<std::pair<double, size_t>> d(n);
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j)
      d[j] = {j == i ? std::numeric_limits<double>::infinity() : (mid[j] - mid[i]).squaredNorm(),
              j};
    const size_t k = std::min(static_cast<size_t>(k_neighbours), n - 1);
    std::partial_sort(d.begin(), d.begin() + static_cast<long>(k), d.end());
    for (size_t t = 0; t < k; ++t) {
      const size_t j = d[t].second;
      if (done.insert({std::min(i, j), std::max(i, j)}).second) f(i, j);
    }
  }
}

}  // namespace

void DerivedPointOptions::Check() const {
  STRATVIEW_CHECK(neighbours >= 1, "neighbours must be ≥ 1, got " << neighbours);
  STRATVIEW_CHECK(reach > 0, "reach must be positive, got " << reach);
  STRATVIEW_CHECK(std::isfinite(merge_px) && merge_px >= 0,
                  "merge_px must be ≥ 0, got " << merge_px);
}

void JunctionOptions::Check() const {
  STRATVIEW_CHECK(neighbours >= 1, "neighbours must be ≥ 1, got " << neighbours);
  STRATVIEW_CHECK(reach > 0 && meet > 0, "reach and meet must be positive");
  STRATVIEW_CHECK(min_angle_deg >= 0 && min_angle_deg < 90, "min_angle_deg must be in [0, 90)");
  STRATVIEW_CHECK(std::isfinite(merge) && merge >= 0, "merge must be ≥ 0, got " << merge);
}

Vector2dList SegmentIntersectionPoints(const std::vector<Segment>& segs,
                                       const DerivedPointOptions& o) {
  o.Check();
  const size_t n = segs.size();
  std::vector<Eigen::Vector3d> line(n);
  std::vector<Eigen::Vector2d> mid(n);
  std::vector<double> len(n);
  for (size_t i = 0; i < n; ++i) {
    CheckFinite(segs[i], "segment");
    const Eigen::Vector2d a = segs[i].head<2>(), b = segs[i].tail<2>();
    len[i] = (b - a).norm();
    STRATVIEW_CHECK(len[i] > 0, "segment " << i << " has zero length");
    line[i] = LineThrough(a.homogeneous(), b.homogeneous());
    mid[i] = 0.5 * (a + b);
  }
  Vector2dList out;
  ForNeighbourPairs(mid, o.neighbours, [&](size_t i, size_t j) {
    const Eigen::Vector3d x = Meet(line[i], line[j]);
    if (!(std::abs(x(2)) > 1e-12 * x.norm())) return;  // parallel
    const Eigen::Vector2d p = x.hnormalized();
    if ((p - mid[i]).norm() <= o.reach * len[i] && (p - mid[j]).norm() <= o.reach * len[j])
      out.push_back(p);
  });
  return out;
}

Vector2dList ConicCentres(const std::vector<Eigen::Matrix3d>& conics, Stratum level) {
  STRATVIEW_CHECK(level != Stratum::projective,
                  "a conic's centre is an affine construction: conics serve affine and similarity "
                  "indexes only");
  Vector2dList out;
  for (size_t i = 0; i < conics.size(); ++i) {
    CheckFinite(conics[i], "conic");
    const Eigen::Matrix3d C = 0.5 * (conics[i] + conics[i].transpose());
    const double s = C.norm();
    STRATVIEW_CHECK(s > 0, "conic " << i << " is zero");
    const Eigen::Matrix2d A = C.topLeftCorner<2, 2>();
    // Scale-free test of the quadratic part (a line pair keeps a centre: its crossing point).
    STRATVIEW_CHECK(
        std::abs(A.determinant()) > 1e-12 * A.squaredNorm(),
        "conic " << i << " has no finite centre (a parabola, parallel lines or a double line)");
    out.push_back(-A.inverse() * C.topRightCorner<2, 1>());
  }
  return out;
}

Vector2dList FeaturePoints(const Vector2dList& points, const std::vector<Segment>& segments,
                           const std::vector<Eigen::Matrix3d>& conics, Stratum level,
                           const DerivedPointOptions& o) {
  o.Check();
  Vector2dList out = points;
  if (!segments.empty()) AppendDistinct(out, SegmentIntersectionPoints(segments, o), o.merge_px);
  if (!conics.empty()) AppendDistinct(out, ConicCentres(conics, level), o.merge_px);
  return out;
}

void AppendDistinct(Vector2dList& kept, const Vector2dList& more, double radius) {
  STRATVIEW_CHECK(std::isfinite(radius) && radius >= 0,
                  "the merge radius must be ≥ 0, got " << radius);
  for (const auto& p : more) {
    bool near = false;
    for (const auto& q : kept)
      if (radius > 0 && (p - q).norm() <= radius) {
        near = true;
        break;
      }
    if (!near) kept.push_back(p);
  }
}

Vector3dList SpaceLineJunctions(const std::vector<Segment3>& segs, const JunctionOptions& o) {
  o.Check();
  const size_t n = segs.size();
  std::vector<Eigen::Vector3d> a(n), u(n), mid(n);
  std::vector<double> len(n);
  for (size_t i = 0; i < n; ++i) {
    CheckFinite(segs[i], "segment");
    a[i] = segs[i].head<3>();
    const Eigen::Vector3d d = segs[i].tail<3>() - a[i];
    len[i] = d.norm();
    STRATVIEW_CHECK(len[i] > 0, "3D segment " << i << " has zero length");
    u[i] = d / len[i];
    mid[i] = a[i] + 0.5 * d;
  }
  const double min_sin = std::sin(o.min_angle_deg * M_PI / 180.0);
  Vector3dList out;
  ForNeighbourPairs(mid, o.neighbours, [&](size_t i, size_t j) {
    const Eigen::Vector3d c = u[i].cross(u[j]);
    const double s = c.norm();
    if (s < min_sin) return;  // near-parallel
    // Closest points a_i + λ u_i and a_j + μ u_j of the two lines.
    const Eigen::Vector3d w = a[j] - a[i];
    const double lambda = w.cross(u[j]).dot(c) / (s * s), mu = w.cross(u[i]).dot(c) / (s * s);
    const Eigen::Vector3d pi = a[i] + lambda * u[i], pj = a[j] + mu * u[j];
    if ((pi - pj).norm() > o.meet * std::min(len[i], len[j])) return;
    const Eigen::Vector3d x = 0.5 * (pi + pj);
    if ((x - mid[i]).norm() <= o.reach * len[i] && (x - mid[j]).norm() <= o.reach * len[j])
      out.push_back(x);
  });
  return out;
}

Vector3dList SpaceFeaturePoints(const Vector3dList& points, const std::vector<Segment3>& segments,
                                const JunctionOptions& o) {
  o.Check();
  Vector3dList out = points;
  if (segments.size() < 2) return out;
  for (const auto& p : SpaceLineJunctions(segments, o)) {
    bool near = false;
    for (const auto& q : out)
      if (o.merge > 0 && (p - q).norm() <= o.merge) {
        near = true;
        break;
      }
    if (!near) out.push_back(p);
  }
  return out;
}

}  // namespace stratview
