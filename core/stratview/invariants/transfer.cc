#include "stratview/invariants/transfer.h"

#include <Eigen/Dense>
#include <Eigen/SVD>
#include <cmath>

#include "stratview/base/check.h"
#include "stratview/base/decompositions.h"
#include "stratview/base/homogeneous.h"
#include "stratview/camera/camera.h"
#include "stratview/projective/multi_view.h"
#include "stratview/projective/reconstruction.h"
#include "stratview/projective/two_view.h"

namespace stratview {

TransferPoint EpipolarTransfer(const Eigen::Matrix3d& F13, const Eigen::Matrix3d& F23,
                               const Eigen::Vector3d& x1, const Eigen::Vector3d& x2,
                               double min_sine) {
  CheckFundamental(F13);
  CheckFundamental(F23);
  CheckFinite(x1, "x1");
  CheckFinite(x2, "x2");
  const Eigen::Vector3d l1 = F13 * x1, l2 = F23 * x2;
  TransferPoint t;
  t.x = l1.cross(l2);
  const double n1 = l1.head<2>().norm(), n2 = l2.head<2>().norm();
  STRATVIEW_CHECK(n1 > 0 && n2 > 0, "an epipolar line is undefined (the point is an epipole)");
  t.conditioning = std::abs(l1(0) * l2(1) - l1(1) * l2(0)) / (n1 * n2);
  if (t.conditioning < min_sine || std::abs(t.x(2)) <= 1e-12 * t.x.norm()) {
    t.degenerate = true;
    t.reason = "the epipolar lines are (nearly) parallel: the point is near the trifocal plane";
  }
  return t;
}

TrifocalTensor TrifocalTensorFromCameras(const Matrix3x4d& P1, const Matrix3x4d& P2,
                                         const Matrix3x4d& P3) {
  CheckCameraMatrix(P1, "P1");
  CheckCameraMatrix(P2, "P2");
  CheckCameraMatrix(P3, "P3");
  TrifocalTensor T;
  for (int i = 0; i < 3; ++i) {
    Eigen::Matrix<double, 2, 4> a;
    int n = 0;
    for (int r = 0; r < 3; ++r)
      if (r != i) a.row(n++) = P1.row(r);
    const double sign = i % 2 == 0 ? 1.0 : -1.0;  // (−1)^{i+1} with 1-based i
    for (int q = 0; q < 3; ++q)
      for (int r = 0; r < 3; ++r) {
        Eigen::Matrix4d S;
        S << a, P2.row(q), P3.row(r);
        T[i](q, r) = sign * S.determinant();
      }
  }
  return T;
}

namespace {

Eigen::Matrix3d Contract(const TrifocalTensor& T, const Eigen::Vector3d& x1) {
  return x1(0) * T[0] + x1(1) * T[1] + x1(2) * T[2];
}

double TensorNorm(const TrifocalTensor& T) {
  return std::sqrt(T[0].squaredNorm() + T[1].squaredNorm() + T[2].squaredNorm());
}

}  // namespace

TrifocalTensor EstimateTrifocalTensor(const Vector3dList& x1, const Vector3dList& x2,
                                      const Vector3dList& x3) {
  const size_t n = x1.size();
  STRATVIEW_CHECK(x2.size() == n && x3.size() == n, "x1, x2, x3 must have the same length");
  STRATVIEW_CHECK(n >= 7, "the linear trifocal estimate needs at least 7 triplets, got " << n);
  for (size_t k = 0; k < n; ++k) {
    CheckFinite(x1[k], "x1");
    CheckFinite(x2[k], "x2");
    CheckFinite(x3[k], "x3");
    STRATVIEW_CHECK(std::abs(x1[k](2)) > 0 && std::abs(x2[k](2)) > 0 && std::abs(x3[k](2)) > 0,
                    "points must be finite (w ≠ 0)");
  }
  const Eigen::Matrix3d N1 = HartleyNormalization(x1), N2 = HartleyNormalization(x2),
                        N3 = HartleyNormalization(x3);
  Eigen::MatrixXd A(9 * n, 27);
  for (size_t k = 0; k < n; ++k) {
    const Eigen::Vector3d a = N1 * x1[k] / x1[k](2), b = N2 * x2[k] / x2[k](2),
                          c = N3 * x3[k] / x3[k](2);
    const Eigen::Matrix3d Sb = Skew(b), Sc = Skew(c);
    // ([b]ₓ M [c]ₓ)_{pq} = Σ_{ijk} a^i Sb(p, j) T_i^{jk} Sc(k, q).
    for (int p = 0; p < 3; ++p)
      for (int q = 0; q < 3; ++q) {
        const Eigen::Index row = static_cast<Eigen::Index>(9 * k + 3 * p + q);
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j)
            for (int kk = 0; kk < 3; ++kk) A(row, 9 * i + 3 * j + kk) = a(i) * Sb(p, j) * Sc(kk, q);
      }
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const Eigen::VectorXd s = svd.singularValues();
  STRATVIEW_CHECK(s(25) > 1e-9 * s(0),
                  "degenerate triplets: the trifocal tensor is not determined");
  const Eigen::VectorXd t = svd.matrixV().col(26);
  TrifocalTensor Tn;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) Tn[i](j, k) = t(9 * i + 3 * j + k);
  // Denormalise: x̂ = N x ⇒ T_i^{jk} = N1^r_i (N2⁻¹)^j_s (N3⁻¹)^k_t T̂_r^{st}.
  const Eigen::Matrix3d N2i = N2.inverse(), N3i = N3.inverse();
  TrifocalTensor T;
  for (int i = 0; i < 3; ++i) {
    Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
    for (int r = 0; r < 3; ++r) M += N1(r, i) * Tn[r];
    T[i] = N2i * M * N3i.transpose();
  }
  const double nrm = TensorNorm(T);
  for (auto& Ti : T) Ti /= nrm;
  return T;
}

TransferPoint TrifocalTransfer(const TrifocalTensor& T, const Eigen::Vector3d& x1,
                               const Eigen::Vector3d& x2, double min_conditioning) {
  for (const auto& Ti : T) CheckFinite(Ti, "T");
  CheckFinite(x1, "x1");
  CheckFinite(x2, "x2");
  const double tn = TensorNorm(T);
  STRATVIEW_CHECK(tn > 0, "T is zero");
  STRATVIEW_CHECK(x1.norm() > 0 && x2.norm() > 0, "x1 and x2 must be non-zero");
  const Eigen::Matrix3d M = Contract(T, x1.normalized()) / tn;
  const Eigen::Matrix3d G = M.transpose() * Skew(x2.normalized());
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(G, Eigen::ComputeFullU);
  TransferPoint t;
  t.x = svd.matrixU().col(0);
  t.conditioning = svd.singularValues()(0);
  if (t.conditioning < min_conditioning) {
    t.degenerate = true;
    t.reason = "x1 is on the baseline of views 1–2 (the critical set of trilinear transfer)";
  } else if (svd.singularValues()(1) > 0.5 * t.conditioning) {
    t.degenerate = true;
    t.reason = "x2 is far from the epipolar line of x1: no consistent transfer";
  }
  return t;
}

double TrifocalResidual(const TrifocalTensor& T, const Eigen::Vector3d& x1,
                        const Eigen::Vector3d& x2, const Eigen::Vector3d& x3) {
  const Eigen::Matrix3d M = Contract(T, x1.normalized()) / TensorNorm(T);
  return (Skew(x2.normalized()) * M * Skew(x3.normalized())).norm();
}

ReconstructionTransfer TransferByReconstruction(const Matrix3x4d& P1, const Matrix3x4d& P2,
                                                const Vector3dList& ref1, const Vector3dList& ref2,
                                                const Vector3dList& ref3,
                                                const Vector3dList& query1,
                                                const Vector3dList& query2,
                                                double min_conditioning) {
  CheckCameraMatrix(P1, "P1");
  CheckCameraMatrix(P2, "P2");
  STRATVIEW_CHECK(ref1.size() == ref2.size() && ref1.size() == ref3.size(),
                  "reference lists differ in length");
  STRATVIEW_CHECK(
      ref1.size() >= 6,
      "resection of the third camera needs at least 6 reference points, got " << ref1.size());
  STRATVIEW_CHECK(query1.size() == query2.size(), "query lists differ in length");
  Vector4dList X;
  for (size_t k = 0; k < ref1.size(); ++k)
    X.push_back(TriangulatePoint({P1, P2}, {ref1[k], ref2[k]}));
  ReconstructionTransfer out;
  out.P3 = ResectCamera(X, ref3);
  const Eigen::Vector4d C1 = OpticalCenterHomogeneous(P1), C2 = OpticalCenterHomogeneous(P2);
  for (size_t k = 0; k < query1.size(); ++k) {
    TransferPoint t;
    const std::optional<Eigen::Vector4d> X = TryTriangulatePoint({P1, P2}, {query1[k], query2[k]});
    if (!X) {
      t.degenerate = true;
      t.reason = "the point is on the baseline of views 1–2: its position is not determined";
      out.points.push_back(t);
      continue;
    }
    const Eigen::Vector4d& Xq = *X;
    t.x = out.P3 * Xq;
    // Conditioning: σ3/σ1 of the unit 4-vectors X, C1, C2 — 0 exactly when X lies on the line
    // C1C2 (the baseline), a projectively meaningful distance from the critical set.
    const Eigen::Matrix<double, 4, 3> S =
        (Eigen::Matrix<double, 4, 3>() << Xq.normalized(), C1.normalized(), C2.normalized())
            .finished();
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(S);
    t.conditioning = svd.singularValues()(2) / svd.singularValues()(0);
    if (t.conditioning < min_conditioning) {
      t.degenerate = true;
      t.reason = "the point is on (near) the baseline of views 1–2: its position is not determined";
    }
    out.points.push_back(t);
  }
  return out;
}

}  // namespace stratview
