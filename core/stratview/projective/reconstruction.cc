#include "stratview/projective/reconstruction.h"

#include <ceres/ceres.h>
#include <ceres/manifold.h>

#include <Eigen/Dense>
#include <Eigen/SVD>
#include <cmath>

#include "stratview/base/ceres_solver.h"
#include "stratview/base/check.h"
#include "stratview/base/decompositions.h"
#include "stratview/base/homogeneous.h"
#include "stratview/base/quiet_ceres.h"
#include "stratview/camera/camera.h"

namespace stratview {

namespace {

void CheckViews(const Matrix34dList& Ps, const Vector3dList& xs) {
  STRATVIEW_CHECK(Ps.size() == xs.size(), "number of cameras ("
                                              << Ps.size() << ") and image points (" << xs.size()
                                              << ") differ");
  STRATVIEW_CHECK(Ps.size() >= 2, "triangulation needs at least two views, got " << Ps.size());
  for (const auto& P : Ps) CheckCameraMatrix(P, "camera");
  for (const auto& x : xs) {
    CheckFinite(x, "image point");
    STRATVIEW_CHECK(x.norm() > 0.0, "image point is the zero vector");
  }
}

// Sign convention: positive depth in the first view if the first camera is finite.
Eigen::Vector4d FixSign(const Matrix3x4d& P1, const Eigen::Vector3d& x1, Eigen::Vector4d X) {
  X.normalize();
  const double w = (P1 * X).dot(x1);
  if (IsFiniteCameraUnchecked(P1)) {
    // depth ∝ sign(det P) · (P X)_3 · X_4 (HZ); make it positive.
    const double depth_sign = P1.leftCols<3>().determinant() * (P1.row(2).dot(X)) * X(3);
    if (depth_sign < 0.0) X = -X;
  } else if (w < 0.0) {
    X = -X;
  }
  return X;
}

struct ReprojectionCost {
  ReprojectionCost(const Matrix3x4d& P, const Eigen::Vector2d& x) : P_(P), x_(x) {}
  template <typename T>
  bool operator()(const T* X, T* residual) const {
    T p[3];
    for (int r = 0; r < 3; ++r) {
      p[r] = T(P_(r, 0)) * X[0] + T(P_(r, 1)) * X[1] + T(P_(r, 2)) * X[2] + T(P_(r, 3)) * X[3];
    }
    residual[0] = p[0] / p[2] - T(x_(0));
    residual[1] = p[1] / p[2] - T(x_(1));
    return true;
  }
  static ceres::CostFunction* Create(const Matrix3x4d& P, const Eigen::Vector2d& x) {
    return new ceres::AutoDiffCostFunction<ReprojectionCost, 2, 4>(new ReprojectionCost(P, x));
  }
  Matrix3x4d P_;
  Eigen::Vector2d x_;
};

// The DLT point and σ3/σ1 of its (equilibrated) design matrix; nullopt when degenerate.
std::optional<Eigen::Vector4d> Triangulate(const Matrix34dList& Ps, const Vector3dList& xs,
                                           double* conditioning) {
  const int n = static_cast<int>(Ps.size());
  Eigen::Matrix<double, Eigen::Dynamic, 4> A(3 * n, 4);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d x = xs[i] / xs[i].norm();
    const Matrix3x4d P = Ps[i] / Ps[i].norm();
    A.middleRows<3>(3 * i) = Skew(x) * P;
  }
  // Equilibrate the space coordinates (columns): cameras of a projective frame in pixel units
  // are badly scaled, and X = D X′ keeps the null vector accurate. Rows keep their weights.
  Eigen::Vector4d d = Eigen::Vector4d::Ones();
  for (int j = 0; j < 4; ++j) {
    const double n = A.col(j).norm();
    if (n > 0.0) d(j) = std::exp2(-std::round(std::log2(n)));
  }
  A = A * d.asDiagonal();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const auto& s = svd.singularValues();
  *conditioning = s(0) > 0.0 ? s(2) / s(0) : 0.0;
  if (!(*conditioning > 1e-10)) return std::nullopt;
  return FixSign(Ps[0], xs[0], d.asDiagonal() * svd.matrixV().col(3));
}
}  // namespace

Eigen::Vector4d TriangulatePoint(const Matrix34dList& Ps, const Vector3dList& xs) {
  CheckViews(Ps, xs);
  return TriangulatePointUnchecked(Ps, xs);
}

Eigen::Vector4d TriangulatePointUnchecked(const Matrix34dList& Ps, const Vector3dList& xs) {
  double c = 0.0;
  const std::optional<Eigen::Vector4d> X = Triangulate(Ps, xs, &c);
  STRATVIEW_CHECK(X.has_value(),
                  "degenerate triangulation: the rays do not determine a point (coincident "
                  "centres or a point on the baseline); σ3/σ1 = "
                      << c);
  return *X;
}

std::optional<Eigen::Vector4d> TryTriangulatePoint(const Matrix34dList& Ps,
                                                   const Vector3dList& xs) {
  double c = 0.0;
  return Triangulate(Ps, xs, &c);
}

Eigen::Vector4d TriangulateCanonicalPair(const Matrix3x4d& P2, const Eigen::Vector3d& x1,
                                         const Eigen::Vector3d& x2) {
  CheckCameraMatrix(P2, "P2");
  CheckFinite(x1, "x1");
  CheckFinite(x2, "x2");
  const Eigen::Matrix3d M = P2.leftCols<3>();
  const Eigen::Vector3d t = P2.col(3);
  // Solve M x1 = β x2 − α t in least squares for (β, α).
  Eigen::Matrix<double, 3, 2> B;
  B.col(0) = x2;
  B.col(1) = -t;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(B, Eigen::ComputeFullU | Eigen::ComputeFullV);
  STRATVIEW_CHECK(svd.singularValues()(1) > 1e-12 * svd.singularValues()(0),
                  "degenerate: x2 coincides with the epipole t, the point is not determined");
  const Eigen::Vector2d ba = svd.solve(M * x1);
  Eigen::Vector4d X;
  X << x1, ba(1);
  Matrix3x4d P1 = Matrix3x4d::Zero();
  P1.leftCols<3>().setIdentity();
  return FixSign(P1, x1, X);
}

Vector4dList TriangulatePoints(const Matrix3x4d& P1, const Matrix3x4d& P2, const Vector3dList& x1,
                               const Vector3dList& x2) {
  STRATVIEW_CHECK(x1.size() == x2.size(), "x1 and x2 have different lengths");
  Vector4dList X;
  X.reserve(x1.size());
  for (size_t i = 0; i < x1.size(); ++i) X.push_back(TriangulatePoint({P1, P2}, {x1[i], x2[i]}));
  return X;
}

void TriangulationRefinementOptions::Check() const {
  STRATVIEW_CHECK(max_iterations > 0, "max_iterations must be positive");
  CheckPositive(function_tolerance, "function_tolerance");
}

Eigen::Vector4d TriangulatePointRefined(const Matrix34dList& Ps, const Vector3dList& xs,
                                        const TriangulationRefinementOptions& options) {
  options.Check();
  Eigen::Vector4d X = TriangulatePoint(Ps, xs);
  ceres::Problem problem;
  for (size_t i = 0; i < Ps.size(); ++i) {
    STRATVIEW_CHECK(std::abs(xs[i].z()) > 0.0, "image points at infinity cannot be refined");
    problem.AddResidualBlock(ReprojectionCost::Create(Ps[i], xs[i].hnormalized()), nullptr,
                             X.data());
  }
  problem.SetManifold(X.data(), new ceres::SphereManifold<4>());
  const ceres::Solver::Options solver_options =
      SmallDenseOptions(options.max_iterations, options.function_tolerance, 1e-14, 1e-16);
  ceres::Solver::Summary summary;
  {
    // A start on a camera's principal plane cannot be evaluated: Ceres says so as an ERROR and
    // leaves the DLT point, which is returned.
    const ScopedQuietCeresLog quiet;
    ceres::Solve(solver_options, &problem, &summary);
  }
  STRATVIEW_CHECK(X.allFinite(), "triangulation refinement diverged");
  return FixSign(Ps[0], xs[0], X);
}

double ReprojectionError(const Matrix34dList& Ps, const Vector3dList& xs,
                         const Eigen::Vector4d& X) {
  CheckViews(Ps, xs);
  CheckFinite(X, "X");
  double sum = 0.0;
  for (size_t i = 0; i < Ps.size(); ++i) {
    const Eigen::Vector3d p = Ps[i] * X;
    STRATVIEW_CHECK(p.z() != 0.0 && xs[i].z() != 0.0, "point projects to infinity");
    sum += (p.hnormalized() - xs[i].hnormalized()).squaredNorm();
  }
  return std::sqrt(sum / static_cast<double>(Ps.size()));
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> TriangulateSegment(const Matrix3x4d& P1,
                                                               const Eigen::Vector4d& s1,
                                                               const Matrix3x4d& P2,
                                                               const Eigen::Vector4d& s2) {
  CheckFinite(P1, "P1");
  CheckFinite(P2, "P2");
  CheckFinite(s1, "segment 1");
  CheckFinite(s2, "segment 2");
  STRATVIEW_CHECK(
      (s1.tail<2>() - s1.head<2>()).norm() > 0 && (s2.tail<2>() - s2.head<2>()).norm() > 0,
      "a segment has zero length");
  const Eigen::Vector3d l2 =
      Eigen::Vector3d(s2(0), s2(1), 1).cross(Eigen::Vector3d(s2(2), s2(3), 1)).normalized();
  const Eigen::Vector4d plane = P2.transpose() * l2;
  Eigen::JacobiSVD<Matrix3x4d> svd(P1, Eigen::ComputeFullV);
  const Eigen::Vector4d C1 = svd.matrixV().col(3);
  const Eigen::Matrix<double, 4, 3> pinv = P1.transpose() * (P1 * P1.transpose()).inverse();
  auto end = [&](const Eigen::Vector2d& x) {
    const Eigen::Vector4d X0 = pinv * x.homogeneous();
    // Ray X0 + λ C1; on the plane: plane·X0 + λ plane·C1 = 0. The plane holds the whole ray when
    // both vanish (relative to the magnitudes): the segment lies on an epipolar line.
    const double a = plane.dot(X0), b = plane.dot(C1);
    STRATVIEW_CHECK(
        std::abs(b) > 1e-9 * plane.norm() * C1.norm(),
        "the second view's line plane contains the first camera centre (an epipolar line)");
    const Eigen::Vector4d X = X0 - (a / b) * C1;
    STRATVIEW_CHECK(std::abs(X(3)) > 1e-12 * X.norm(), "the segment's end point is at infinity");
    return Eigen::Vector3d(X.hnormalized());
  };
  // Corresponding epipolar lines back-project to one plane: the 3D line is then undetermined.
  const Eigen::Vector3d X0 = end(s1.head<2>()), X1 = end(s1.tail<2>());
  const Eigen::Vector3d l1 =
      Eigen::Vector3d(s1(0), s1(1), 1).cross(Eigen::Vector3d(s1(2), s1(3), 1)).normalized();
  const Eigen::Vector4d plane1 = P1.transpose() * l1;
  const double cosine = std::abs(plane1.head<3>().normalized().dot(plane.head<3>().normalized()));
  STRATVIEW_CHECK(cosine < 1 - 1e-9,
                  "the two line planes coincide: the segment lies on epipolar lines");
  return {X0, X1};
}

}  // namespace stratview
