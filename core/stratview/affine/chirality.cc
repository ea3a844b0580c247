#include "stratview/affine/chirality.h"

#include <Eigen/LU>
#include <cmath>

#include "stratview/base/check.h"
#include "stratview/camera/camera.h"

namespace stratview {

Eigen::Vector4d CofactorCentre(const Matrix3x4d& P) {
  CheckCameraMatrix(P);
  Eigen::Vector4d c;
  for (int k = 0; k < 4; ++k) {
    Eigen::Matrix3d m;
    for (int col = 0, j = 0; col < 4; ++col)
      if (col != k) m.col(j++) = P.col(col);
    c(k) = (k % 2 == 0 ? 1.0 : -1.0) * m.determinant();
  }
  return c;
}

namespace {

void CheckInput(const Matrix34dList& Ps, const Vector4dList& X,
                const std::vector<Observation>& observations) {
  STRATVIEW_CHECK(!Ps.empty(), "no cameras");
  for (const auto& P : Ps) CheckCameraMatrix(P);
  for (const auto& x : X)
    STRATVIEW_CHECK(x.allFinite() && x.norm() > 0.0, "a point is zero or not finite");
  for (const auto& o : observations)
    STRATVIEW_CHECK(
        o.camera >= 0 && o.camera < static_cast<int>(Ps.size()) && o.point >= 0 &&
            o.point < static_cast<int>(X.size()),
        "observation (camera " << o.camera << ", point " << o.point << ") out of range");
}

int Sign(double v) { return v > 0.0 ? 1 : (v < 0.0 ? -1 : 0); }

// sign((P_i X_j)₃) per observation.
std::vector<int> DepthSigns(const Matrix34dList& Ps, const Vector4dList& X,
                            const std::vector<Observation>& observations) {
  std::vector<int> depth(observations.size());
  for (size_t k = 0; k < observations.size(); ++k)
    depth[k] = Sign(Ps[observations[k].camera].row(2).dot(X[observations[k].point]));
  return depth;
}

// The signs from the observations' depth signs (SolveChiralitySigns).
ChiralitySigns SignsFromDepths(size_t num_cameras, size_t num_points,
                               const std::vector<Observation>& observations,
                               const std::vector<int>& depth) {
  ChiralitySigns s;
  s.camera.assign(num_cameras, 0);
  s.point.assign(num_points, 0);
  // Breadth-first over the camera–point graph from each unsigned camera (exact for a consistent
  // reconstruction), then alternating majority votes (mismatches propagated by the search are
  // outvoted).
  std::vector<std::vector<size_t>> of_camera(num_cameras), of_point(num_points);
  for (size_t k = 0; k < observations.size(); ++k) {
    of_camera[observations[k].camera].push_back(k);
    of_point[observations[k].point].push_back(k);
  }
  for (size_t start = 0; start < num_cameras; ++start) {
    if (s.camera[start] != 0) continue;
    s.camera[start] = 1;
    std::vector<int> queue = {static_cast<int>(start)};  // cameras ≥ 0, points −1 − j
    for (size_t q = 0; q < queue.size(); ++q) {
      const int node = queue[q];
      if (node >= 0) {
        for (size_t k : of_camera[node]) {
          const int j = observations[k].point;
          if (s.point[j] == 0 && depth[k] != 0)
            s.point[j] = s.camera[node] * depth[k], queue.push_back(-1 - j);
        }
      } else {
        for (size_t k : of_point[-1 - node]) {
          const int i = observations[k].camera;
          if (s.camera[i] == 0 && depth[k] != 0)
            s.camera[i] = s.point[-1 - node] * depth[k], queue.push_back(i);
        }
      }
    }
  }
  std::vector<long> vote;
  for (int pass = 0; pass < 20; ++pass) {
    bool changed = false;
    vote.assign(num_points, 0);
    for (size_t k = 0; k < observations.size(); ++k)
      vote[observations[k].point] += s.camera[observations[k].camera] * depth[k];
    for (size_t j = 0; j < num_points; ++j) {
      const int t = vote[j] > 0 ? 1 : (vote[j] < 0 ? -1 : (s.point[j] != 0 ? s.point[j] : 1));
      changed |= t != s.point[j];
      s.point[j] = t;
    }
    vote.assign(num_cameras, 0);
    for (size_t k = 0; k < observations.size(); ++k)
      vote[observations[k].camera] += s.point[observations[k].point] * depth[k];
    for (size_t i = 0; i < num_cameras; ++i) {
      const int t = vote[i] > 0 ? 1 : (vote[i] < 0 ? -1 : s.camera[i]);
      changed |= t != s.camera[i];
      s.camera[i] = t;
    }
    if (!changed) break;
  }
  if (s.camera[0] < 0) {  // camera 0 fixes the global sign
    for (int& c : s.camera) c = -c;
    for (int& t : s.point) t = -t;
  }
  std::vector<char> seen(num_points, 0);
  for (const auto& o : observations) seen[o.point] = 1;
  for (size_t j = 0; j < num_points; ++j)
    if (!seen[j]) s.point[j] = 0;
  long good = 0;
  for (size_t k = 0; k < observations.size(); ++k)
    good += s.camera[observations[k].camera] * s.point[observations[k].point] * depth[k] > 0;
  s.consistent = observations.empty()
                     ? 1.0
                     : static_cast<double>(good) / static_cast<double>(observations.size());
  return s;
}

}  // namespace

ChiralitySigns SolveChiralitySigns(const Matrix34dList& Ps, const Vector4dList& X,
                                   const std::vector<Observation>& observations) {
  CheckInput(Ps, X, observations);
  return SignsFromDepths(Ps.size(), X.size(), observations, DepthSigns(Ps, X, observations));
}

QuasiAffineCheck CheckQuasiAffine(const Matrix34dList& Ps, const Vector4dList& X,
                                  const std::vector<Observation>& observations,
                                  const Eigen::Vector4d& plane) {
  STRATVIEW_CHECK(plane.allFinite() && plane.norm() > 0.0, "the plane must be finite and non-zero");
  CheckInput(Ps, X, observations);
  const std::vector<int> depth = DepthSigns(Ps, X, observations);
  const ChiralitySigns s = SignsFromDepths(Ps.size(), X.size(), observations, depth);
  // Points with an inconsistent observation are left out.
  std::vector<char> use(X.size(), 0);
  for (size_t j = 0; j < X.size(); ++j) use[j] = s.point[j] != 0;
  for (size_t k = 0; k < observations.size(); ++k)
    if (s.camera[observations[k].camera] * s.point[observations[k].point] * depth[k] <= 0)
      use[observations[k].point] = 0;
  // The signed sides once (only their signs matter): τ_j πᵀX_j and σ_i πᵀC_i.
  std::vector<double> point_side, centre_side;
  for (size_t j = 0; j < X.size(); ++j)
    if (use[j]) point_side.push_back(s.point[j] * plane.dot(X[j]));
  for (size_t i = 0; i < Ps.size(); ++i)
    centre_side.push_back(s.camera[i] * plane.dot(CofactorCentre(Ps[i])));
  QuasiAffineCheck best;
  bool first = true;
  for (const int sign : {1, -1})
    for (const int delta : {1, -1}) {
      QuasiAffineCheck c;
      c.orientation = delta;
      c.consistent = s.consistent;
      c.points = static_cast<int>(point_side.size());
      for (const double v : point_side) c.point_violations += sign * v <= 0.0;
      for (const double v : centre_side) c.camera_violations += sign * delta * v >= 0.0;
      if (first || c.point_violations + c.camera_violations <
                       best.point_violations + best.camera_violations) {
        best = c;
        first = false;
      }
    }
  return best;
}

}  // namespace stratview
