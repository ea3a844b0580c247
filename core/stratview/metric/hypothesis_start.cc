// The metric hypotheses of SelfCalibrate (model_ladder.h): cameras from a plane at infinity and a
// calibration, checked, their scale and reflection fixed.
#include <Eigen/SVD>
#include <cmath>
#include <map>
#include <stdexcept>

#include "stratview/base/decompositions.h"
#include "stratview/camera/camera.h"
#include "stratview/metric/euclidean.h"
#include "stratview/metric/model_ladder.h"
#include "stratview/metric/upgrade.h"
#include "stratview/projective/two_view.h"

namespace stratview::ladder_internal {

HypothesisStart BuildHypothesis(const Matrix34dList& Ps, const CanonicalNView& can,
                                const Eigen::Vector3d& v, const Eigen::Matrix3d& A,
                                const std::string& label) {
  HypothesisStart h;
  h.H = UpgradeHomography(can, v, A);
  for (const auto& P : Ps) h.cameras.push_back(P * h.H);
  h.label = label;
  return h;
}

namespace {

// Fixes the similarity's scale: the first two optical centres one unit apart (X′ = X/d, so
// ℋ′ = ℋ diag(1, 1, 1, 1/d)). Also keeps bundle adjustment well scaled.
void NormalizeScale(HypothesisStart& h) {
  auto centre = [](const Matrix3x4d& P) {  // of a finite camera (Usable checks)
    const Eigen::Vector4d c = CameraKernel(P);
    return Eigen::Vector3d(c.head<3>() / c(3));
  };
  const double d = (centre(h.cameras[1]) - centre(h.cameras[0])).norm();
  if (!(d > 0.0) || !std::isfinite(d)) return;
  Eigen::Matrix4d S = Eigen::Matrix4d::Identity();
  S(3, 3) = 1.0 / d;
  h.H = h.H * S;
  for (auto& C : h.cameras) C = C * S;
}

// Every camera finite and well conditioned; then the scale is normalised. False otherwise.
// The similarity of a metric upgrade includes a reflection ambiguity (ℋ and ℋ diag(1, 1, −1, 1)
// give the same K); cheirality fixes it: the points must lie in front of the cameras that see
// them. depth ∝ sign(det M) (P X)₃ X₄ (Hartley); a reflection flips every depth.
void FixReflection(HypothesisStart& h, const Vector4dList& X, const std::vector<Observation>& obs) {
  if (X.empty()) return;
  const Eigen::Matrix4d Hi = h.H.inverse();
  auto depth_sign = [&](int c, int p) {
    const Eigen::Vector4d Xm = Hi * X[p];
    const double d = h.cameras[c].leftCols<3>().determinant() * (h.cameras[c] * Xm)(2) * Xm(3);
    return d > 0.0 ? 1 : (d < 0.0 ? -1 : 0);
  };
  long balance = 0;
  if (!obs.empty()) {
    for (const auto& o : obs) balance += depth_sign(o.camera, o.point);
  } else {
    for (size_t c = 0; c < h.cameras.size(); ++c)
      for (size_t p = 0; p < X.size(); ++p)
        balance += depth_sign(static_cast<int>(c), static_cast<int>(p));
  }
  if (balance >= 0) return;
  const Eigen::Matrix4d M = Eigen::Vector4d(1.0, 1.0, -1.0, 1.0).asDiagonal();
  h.H = h.H * M;
  for (auto& C : h.cameras) C = C * M;
}

}  // namespace

bool UsableHypothesis(HypothesisStart& h, const Vector4dList& X,
                      const std::vector<Observation>& obs) {
  for (const auto& C : h.cameras)
    if (!C.allFinite() || !IsFiniteCameraUnchecked(C)) return false;
  NormalizeScale(h);
  FixReflection(h, X, obs);
  return true;
}

std::optional<HypothesisStart> EssentialHypothesis(const Matrix34dList& Ps,
                                                   const std::vector<Observation>& obs,
                                                   const Eigen::Matrix3d& A0) {
  int num_points = 0;
  for (const Observation& o : obs) num_points = std::max(num_points, o.point + 1);
  std::vector<std::vector<const Observation*>> seen(num_points);
  for (const Observation& o : obs) seen[o.point].push_back(&o);
  std::map<std::pair<int, int>, int> shared;
  for (const auto& v : seen)
    for (size_t i = 0; i < v.size(); ++i)
      for (size_t j = i + 1; j < v.size(); ++j)
        if (v[i]->camera != v[j]->camera)
          ++shared[{std::min(v[i]->camera, v[j]->camera), std::max(v[i]->camera, v[j]->camera)}];
  std::pair<int, int> pair{-1, -1};
  int most = 0;
  for (const auto& [ab, count] : shared)
    if (count > most) most = count, pair = ab;
  if (most < 8) return std::nullopt;
  const auto [a, b] = pair;
  const Eigen::Matrix3d Ai = A0.inverse();
  Vector3dList x1, x2;
  for (const auto& v : seen) {
    const Observation *oa = nullptr, *ob = nullptr;
    for (const Observation* o : v) {
      if (o->camera == a) oa = o;
      if (o->camera == b) ob = o;
    }
    if (oa && ob) x1.push_back(Ai * oa->x.homogeneous()), x2.push_back(Ai * ob->x.homogeneous());
  }
  EssentialDecomposition d;
  try {
    // A0 is a guess: A0ᵀ F A0 is essential only up to its error, so it is projected onto the
    // essential matrices (two equal singular values) first.
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(
        EssentialFromFundamental(FundamentalFromProjections(Ps[a], Ps[b]), A0, A0),
        Eigen::ComputeFullU | Eigen::ComputeFullV);
    d = DecomposeEssential(
        svd.matrixU() * Eigen::Vector3d(1.0, 1.0, 0.0).asDiagonal() * svd.matrixV().transpose(), x1,
        x2);
  } catch (const std::invalid_argument&) {
    return std::nullopt;  // a degenerate pair: coincident centres, no track in front
  }
  if (2 * d.num_in_front < d.num_points) return std::nullopt;
  Matrix3x4d Ma, Mb;
  Ma << A0, Eigen::Vector3d::Zero();
  Mb << A0 * d.R, A0 * d.t;
  HypothesisStart h;
  h.H = HomographyToCameras({Ps[a], Ps[b]}, {Ma, Mb});
  if (!h.H.allFinite()) return std::nullopt;
  for (const auto& P : Ps) h.cameras.push_back(P * h.H);
  h.label = "essential matrix of views " + std::to_string(a) + ", " + std::to_string(b) +
            " at f = " + Num(A0(0, 0));
  return h;
}

}  // namespace stratview::ladder_internal
