#include "stratview/projective/plane_homography.h"

#include <Eigen/QR>
#include <Eigen/SVD>
#include <cmath>
#include <optional>

#include "stratview/base/check.h"
#include "stratview/base/decompositions.h"
#include "stratview/base/homogeneous.h"
#include "stratview/projective/two_view.h"

namespace stratview {

double CompatibilityResidual(const Eigen::Matrix3d& H, const Eigen::Matrix3d& F) {
  CheckFinite(H, "H");
  CheckFinite(F, "F");
  const double n = H.norm() * F.norm();
  STRATVIEW_CHECK(n > 0.0, "H and F must be non-zero");
  return (H.transpose() * F + F.transpose() * H).norm() / n;
}

bool IsCompatibleHomography(const Eigen::Matrix3d& H, const Eigen::Matrix3d& F, double tol) {
  CheckFundamental(F);
  CheckPositive(tol, "tol");
  return CompatibilityResidual(H, F) <= tol;
}

Eigen::Vector3d PlaneVector(const Eigen::Matrix3d& H, const Eigen::Matrix3d& F, double tol) {
  CheckFundamental(F);
  CheckPositive(tol, "tol");
  const double res = CompatibilityResidual(H, F);
  STRATVIEW_CHECK(res <= tol, "H is not compatible with F (‖HᵀF + FᵀH‖/(‖H‖‖F‖) = " << res << " > "
                                                                                    << tol << ")");
  const Eigen::Vector3d e2 = Epipoles(F).e2;
  const Eigen::Matrix3d eH = Skew(e2) * H;
  // [e2]ₓ H = λ F for a compatible H; least-squares λ.
  const double lambda = (eH.array() * F.array()).sum() / F.squaredNorm();
  STRATVIEW_CHECK(
      std::abs(lambda) * F.norm() > 1e-12 * H.norm(),
      "H maps everything onto the line through e2 ([e2]ₓH = 0): not a plane homography");
  const Eigen::Matrix3d Hs = H / lambda;  // now [e2]ₓ Hs = F
  return Hs.transpose() * e2;
}

Eigen::Matrix3d HomographyFromPlaneVector(const Eigen::Matrix3d& F, const Eigen::Vector3d& r) {
  CheckFinite(r, "r");
  const Eigen::Vector3d e2 = Epipoles(F).e2;
  return -Skew(e2) * F + e2 * r.transpose();
}

Eigen::Matrix3d HomographyFromFundamentalAndPoints(const Eigen::Matrix3d& F, const Vector3dList& x1,
                                                   const Vector3dList& x2) {
  STRATVIEW_CHECK(x1.size() == x2.size(), "x1 and x2 must have the same number of points ("
                                              << x1.size() << " vs " << x2.size() << ")");
  STRATVIEW_CHECK(x1.size() >= 3,
                  "at least three point correspondences are needed, got " << x1.size());
  const Eigen::Vector3d e2 = Epipoles(F).e2;
  const Eigen::Matrix3d S = -Skew(e2) * F;
  const int n = static_cast<int>(x1.size());
  Eigen::MatrixXd A(3 * n, 3);
  Eigen::VectorXd b(3 * n);
  for (int i = 0; i < n; ++i) {
    CheckFinite(x1[i], "x1");
    CheckFinite(x2[i], "x2");
    const Eigen::Vector3d a1 = x1[i] / x1[i].norm();
    const Eigen::Vector3d a2 = x2[i] / x2[i].norm();
    const Eigen::Matrix3d X2 = Skew(a2);
    // X2 (S a1 + e2 a1ᵀ r) = 0  ⇒  (X2 e2) a1ᵀ r = −X2 S a1
    A.middleRows<3>(3 * i) = (X2 * e2) * a1.transpose();
    b.segment<3>(3 * i) = -X2 * S * a1;
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const auto& s = svd.singularValues();
  STRATVIEW_CHECK(s(0) > 0.0 && s(2) > 1e-9 * s(0),
                  "degenerate configuration: the points do not determine a plane (collinear "
                  "points, or points on an epipolar line through the epipole); σ3/σ1 = "
                      << (s(0) > 0.0 ? s(2) / s(0) : 0.0));
  const Eigen::Vector3d r = svd.solve(b);
  return S + e2 * r.transpose();
}

CameraPair RelativeAffineCameras(const Eigen::Matrix3d& F, const Eigen::Matrix3d& H_plane) {
  const Eigen::Vector3d r = PlaneVector(H_plane, F);  // checks compatibility, fixes the scale
  const Eigen::Vector3d e2 = Epipoles(F).e2;
  CameraPair p;
  p.P1.setZero();
  p.P1.leftCols<3>().setIdentity();
  p.P2 << HomographyFromPlaneVector(F, r), e2;
  return p;
}

namespace {

// Hartley's normalisation; nullopt (and *why) when all points coincide.
std::optional<Eigen::Matrix3d> Normaliser2D(const Vector3dList& x, const char** why) {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& p : x) c += p.hnormalized();
  c /= static_cast<double>(x.size());
  double d = 0.0;
  for (const auto& p : x) d += (p.hnormalized() - c).norm();
  if (!(d > 0.0)) {
    *why = "all points coincide";
    return std::nullopt;
  }
  const double s = std::sqrt(2.0) * static_cast<double>(x.size()) / d;
  Eigen::Matrix3d T;
  T << s, 0, -s * c.x(), 0, s, -s * c.y(), 0, 0, 1;
  return T;
}

void CheckHomographyInput(const Vector3dList& x1, const Vector3dList& x2) {
  STRATVIEW_CHECK(x1.size() == x2.size(), "x1 and x2 have different lengths");
  STRATVIEW_CHECK(x1.size() >= 4,
                  "a homography needs at least 4 correspondences, got " << x1.size());
  for (size_t k = 0; k < x1.size(); ++k) {
    CheckFinite(x1[k], "x1");
    CheckFinite(x2[k], "x2");
    STRATVIEW_CHECK(x1[k](2) != 0.0 && x2[k](2) != 0.0, "points at infinity are not supported");
  }
}

const char* const kNotUnique =
    "degenerate configuration: the homography is not unique (collinear points?)";

// The DLT on checked input; nullopt (and *why) for a degenerate configuration.
std::optional<Eigen::Matrix3d> Homography(const Vector3dList& x1, const Vector3dList& x2,
                                          const char** why) {
  const std::optional<Eigen::Matrix3d> T1 = Normaliser2D(x1, why), T2 = Normaliser2D(x2, why);
  if (!T1 || !T2) return std::nullopt;
  const int n = static_cast<int>(x1.size());
  Eigen::MatrixXd M(2 * n, 9);
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d p = *T1 * x1[k] / x1[k](2), q = *T2 * x2[k] / x2[k](2);
    M.row(2 * k) << 0, 0, 0, -q.z() * p.transpose(), q.y() * p.transpose();
    M.row(2 * k + 1) << q.z() * p.transpose(), 0, 0, 0, -q.x() * p.transpose();
  }
  Eigen::Matrix<double, 9, 1> h;
  if (n == 4) {
    // Minimal: the null vector of the 8 × 9 M is the last column of Q in Mᵀ = QR (column-pivoted
    // Householder; |R77| / |R00| measures how far M is from rank 7, as σ8/σ1 does) — exact, and
    // a fraction of the cost of an SVD (RANSAC solves thousands per query).
    const Eigen::Matrix<double, 9, 8> Mt = M.transpose();
    const Eigen::ColPivHouseholderQR<Eigen::Matrix<double, 9, 8>> qr(Mt);
    const auto& R = qr.matrixR();
    if (!(std::abs(R(7, 7)) > 1e-10 * std::abs(R(0, 0)))) {
      *why = kNotUnique;
      return std::nullopt;
    }
    h = qr.householderQ() * Eigen::Matrix<double, 9, 1>::Unit(8);
  } else {
    // M and its 9 × 9 triangular factor R (M = QR, Householder) have the same singular values
    // and right singular vectors; a fixed-size SVD of R allocates nothing.
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(M);
    const Eigen::Matrix<double, 9, 9> R = qr.matrixQR().topRows<9>().triangularView<Eigen::Upper>();
    Eigen::JacobiSVD<Eigen::Matrix<double, 9, 9>> svd(R, Eigen::ComputeFullV);
    const Eigen::Matrix<double, 9, 1> sv = svd.singularValues();
    if (!(sv(7) > 1e-10 * sv(0))) {
      *why = kNotUnique;
      return std::nullopt;
    }
    h = svd.matrixV().col(8);
  }
  Eigen::Matrix3d Hn;
  Hn << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), h(8);
  const Eigen::Matrix3d H = T2->inverse() * Hn * *T1;
  return Eigen::Matrix3d(H / H.norm());
}

}  // namespace

std::optional<Eigen::Matrix3d> TryEstimateHomography(const Vector3dList& x1,
                                                     const Vector3dList& x2) {
  CheckHomographyInput(x1, x2);
  const char* why = "";
  return Homography(x1, x2, &why);
}

Eigen::Matrix3d EstimateHomography(const Vector3dList& x1, const Vector3dList& x2) {
  CheckHomographyInput(x1, x2);
  const char* why = "";
  const std::optional<Eigen::Matrix3d> H = Homography(x1, x2, &why);
  STRATVIEW_CHECK(H.has_value(), why);
  return *H;
}

double HomographyTransferRms(const Eigen::Matrix3d& H, const Vector3dList& x1,
                             const Vector3dList& x2) {
  CheckFinite(H, "H");
  STRATVIEW_CHECK(x1.size() == x2.size() && !x1.empty(),
                  "x1 and x2 must be non-empty and of equal length");
  double s = 0.0;
  for (size_t k = 0; k < x1.size(); ++k)
    s += ((H * x1[k]).hnormalized() - x2[k].hnormalized()).squaredNorm();
  return std::sqrt(s / static_cast<double>(x1.size()));
}

}  // namespace stratview
