// The metric hypotheses of SelfCalibrate (model_ladder.h): cameras from a plane at infinity and a
// calibration, checked, their scale and reflection fixed.
#include <cmath>

#include "stratview/base/decompositions.h"
#include "stratview/camera/camera.h"
#include "stratview/metric/model_ladder.h"
#include "stratview/metric/upgrade.h"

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

}  // namespace stratview::ladder_internal
