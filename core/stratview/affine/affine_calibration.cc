#include "stratview/affine/affine_calibration.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

#include "stratview/base/check.h"
#include "stratview/base/decompositions.h"
#include "stratview/projective/plane_homography.h"
#include "stratview/projective/two_view.h"

namespace stratview {

Eigen::Matrix3d InfinityHomographyFromVanishingPoints(const Eigen::Matrix3d& F,
                                                      const Vector3dList& v1,
                                                      const Vector3dList& v2) {
  STRATVIEW_CHECK(v1.size() >= 3,
                  "at least three pairs of vanishing points are needed, got " << v1.size());
  return HomographyFromFundamentalAndPoints(F, v1, v2);
}

double PureTranslationResidual(const Eigen::Matrix3d& F) {
  CheckFundamental(F);
  return CompatibilityResidual(Eigen::Matrix3d::Identity(), F);
}

Eigen::Matrix3d InfinityHomographyFromFarPoints(const Eigen::Matrix3d& F, const Vector3dList& x1,
                                                const Vector3dList& x2) {
  return HomographyFromFundamentalAndPoints(F, x1, x2);
}

Eigen::Matrix3d InfinityHomographyAverage(const Vector3dList& x1, const Vector3dList& x2) {
  return EstimateHomography(x1, x2);
}

Eigen::Vector3d InfinityHomographyModuli(const Eigen::Matrix3d& H) {
  CheckFinite(H, "H");
  const double d = H.determinant();
  STRATVIEW_CHECK(std::abs(d) > 1e-300 && std::abs(d) > 1e-14 * std::pow(H.norm(), 3),
                  "H is singular: not an infinity homography");
  const Eigen::Matrix3d Hn = H / std::cbrt(d);
  Eigen::EigenSolver<Eigen::Matrix3d> es(Hn);
  STRATVIEW_CHECK(es.info() == Eigen::Success, "eigen decomposition of H failed");
  Eigen::Vector3d m = es.eigenvalues().cwiseAbs();
  std::sort(m.data(), m.data() + 3, std::greater<double>());
  return m;
}

double InfinityHomographyModuliSpread(const Eigen::Matrix3d& H) {
  CheckFinite(H, "H");
  const Eigen::EigenSolver<Eigen::Matrix3d> es(H, false);
  if (es.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
  const Eigen::Vector3d m = es.eigenvalues().cwiseAbs();
  return m.minCoeff() > 0.0 ? m.maxCoeff() / m.minCoeff() : std::numeric_limits<double>::infinity();
}

bool ModuliSuggestEqualIntrinsics(const Eigen::Matrix3d& H, double tol) {
  CheckPositive(tol, "tol");
  return (InfinityHomographyModuli(H).array() - 1.0).abs().maxCoeff() <= tol;
}

}  // namespace stratview
