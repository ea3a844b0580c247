#include "stratview/metric/composition.h"

#include <Eigen/LU>
#include <Eigen/SVD>

#include "stratview/base/check.h"
#include "stratview/base/decompositions.h"
#include "stratview/camera/camera.h"
#include "stratview/metric/euclidean.h"

namespace stratview {

EuclideanComposition ComposeEuclidean(const Eigen::Matrix3d& R12, const Eigen::Vector3d& t12,
                                      const Eigen::Matrix3d& R23, const Eigen::Vector3d& t23,
                                      double alpha2) {
  CheckRotation(R12, 1e-9, "R12");
  CheckRotation(R23, 1e-9, "R23");
  CheckFinite(t12, "t12");
  CheckFinite(t23, "t23");
  STRATVIEW_CHECK(std::isfinite(alpha2), "alpha2 must be finite");
  return {R23 * R12, R23 * t12 + alpha2 * t23};
}

Eigen::Vector2d TranslationRatios(const Eigen::Matrix3d& R23, const Eigen::Vector3d& t12,
                                  const Eigen::Vector3d& t23, const Eigen::Vector3d& t13) {
  CheckRotation(R23, 1e-9, "R23");
  Eigen::Matrix<double, 3, 2> A;
  A.col(0) = t13;
  A.col(1) = -t23;
  CheckFinite(A, "translations");
  CheckFinite(t12, "t12");
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  STRATVIEW_CHECK(svd.singularValues()(1) > 1e-9 * svd.singularValues()(0),
                  "t13 ∥ t23: collinear camera centres, the translation ratios are not determined");
  return svd.solve(R23 * t12);
}

CanonicalEuclideanNView CanonicalEuclideanNViewFromProjections(const Matrix34dList& Ps) {
  STRATVIEW_CHECK(Ps.size() >= 2, "at least two cameras are needed, got " << Ps.size());
  CanonicalEuclideanNView c;
  c.T = CanonicalEuclidean(Ps[0], Ps[1]).T;
  const Eigen::Matrix4d Tinv = c.T.inverse();
  const double T12 = RelativeMotionFromProjections(Ps[0], Ps[1]).T.norm();
  for (size_t i = 0; i < Ps.size(); ++i) {
    c.cameras.push_back(Ps[i] * Tinv);
    c.A.push_back(DecomposeCamera(Ps[i]).A);
    if (i == 0) {
      c.R.push_back(Eigen::Matrix3d::Identity());
      c.t.push_back(Eigen::Vector3d::Zero());
      c.alpha.push_back(0.0);
    } else {
      const RelativeMotion m = RelativeMotionFromProjections(Ps[0], Ps[i]);
      c.R.push_back(m.R);
      c.t.push_back(m.T.normalized());
      c.alpha.push_back(m.T.norm() / T12);
    }
  }
  const int n = static_cast<int>(Ps.size());
  c.parameters = {11 * n - 7, 7};
  return c;
}

CanonicalDisplacementNView CanonicalDisplacementNViewFromProjections(const Matrix34dList& Ps) {
  STRATVIEW_CHECK(Ps.size() >= 2, "at least two cameras are needed, got " << Ps.size());
  CanonicalDisplacementNView c;
  const CameraDecomposition d1 = DecomposeCamera(Ps[0]);
  c.T = Eigen::Matrix4d::Identity();
  c.T.topLeftCorner<3, 3>() = d1.R;
  c.T.topRightCorner<3, 1>() = d1.T;
  c.T *= d1.scale;
  const Eigen::Matrix4d Tinv = c.T.inverse();
  for (const auto& P : Ps) {
    const CameraDecomposition d = DecomposeCamera(P);
    c.cameras.push_back(P * Tinv);
    c.A.push_back(d.A);
    c.R.push_back(d.R * d1.R.transpose());
    c.translation.push_back(d.T - c.R.back() * d1.T);
    c.scale.push_back(d.scale / d1.scale);
  }
  const int n = static_cast<int>(Ps.size());
  c.parameters = {11 * n - 6, 6};
  return c;
}

}  // namespace stratview
