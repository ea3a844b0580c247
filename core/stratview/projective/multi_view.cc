#include "stratview/projective/multi_view.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <string>

#include "stratview/base/check.h"
#include "stratview/base/decompositions.h"
#include "stratview/base/homogeneous.h"
#include "stratview/camera/camera.h"
#include "stratview/projective/normalization.h"
#include "stratview/projective/reconstruction.h"

namespace stratview {

namespace {

Eigen::Matrix3d Hinf(const Matrix3x4d& Pi, const Matrix3x4d& Pj) {
  return Pj.leftCols<3>() * Pi.leftCols<3>().inverse();
}

// r∞ of the pair (i, j): H∞ij = S_ij + e_ji r∞ijᵀ (eq. 17).
Eigen::Vector3d RInf(const Matrix3x4d& Pi, const Matrix3x4d& Pj) {
  const Eigen::Vector3d e = SecondEpipole(Pi, Pj);
  return Hinf(Pi, Pj).transpose() * e / e.squaredNorm();
}

// The 10 independent entries of the symmetric part of Pᵀ F Q + Qᵀ Fᵀ P, as a linear function
// of P (12 entries, column-major): returns the 10×12 matrix M with sym(P) = M vec(P).
Eigen::Matrix<double, 10, 12> AntisymmetryRows(const Eigen::Matrix3d& F, const Matrix3x4d& Q) {
  Eigen::Matrix<double, 10, 12> M;
  const Eigen::Matrix<double, 3, 4> G = F * Q;  // Pᵀ G + Gᵀ P
  for (int k = 0; k < 12; ++k) {
    Matrix3x4d E = Matrix3x4d::Zero();
    E(k % 3, k / 3) = 1.0;
    const Eigen::Matrix4d S = E.transpose() * G + G.transpose() * E;
    int r = 0;
    for (int i = 0; i < 4; ++i)
      for (int j = i; j < 4; ++j) M(r++, k) = S(i, j);
  }
  return M;
}

double LineConsistency(const Eigen::Vector3d& a, const Eigen::Matrix3d& F,
                       const Eigen::Vector3d& b) {
  // Incidence of the point a with the line F b: |aᵀl| / (‖a‖‖l‖).
  const Eigen::Vector3d l = F * b;
  return std::abs(a.dot(l)) / (a.norm() * l.norm());
}

// Per-image diagonal scalings K_i (powers of two) equilibrating a set of fundamental matrices
// F_ij (x_jᵀ F_ij x_i = 0): in the coordinates x′_i = K_i x_i they become
// F′_ij = K_j⁻¹ F_ij K_i⁻¹ with rows and columns of comparable size. Pixel-unit F's have entries
// spanning ~6 orders of magnitude; solving for cameras in balanced coordinates keeps the linear
// systems well conditioned. Cameras map back as P_i = K_i⁻¹ P′_i.
struct Edge {
  int i, j;
  Eigen::Matrix3d F;
};
std::vector<Eigen::Vector3d> BalanceImages(std::vector<Edge>& edges, int num_images) {
  std::vector<Eigen::Vector3d> k(num_images, Eigen::Vector3d::Ones());
  for (auto& e : edges) e.F /= e.F.norm();
  for (int iter = 0; iter < 10; ++iter) {
    for (int img = 0; img < num_images; ++img) {
      for (int c = 0; c < 3; ++c) {
        double log_sum = 0.0;
        int count = 0;
        for (const auto& e : edges) {
          if (e.j == img && e.F.row(c).norm() > 0) log_sum += std::log2(e.F.row(c).norm()), ++count;
          if (e.i == img && e.F.col(c).norm() > 0) log_sum += std::log2(e.F.col(c).norm()), ++count;
        }
        if (count == 0) continue;
        const double s = std::exp2(std::round(log_sum / count));  // divide coordinate c by s
        k[img](c) *= s;
        for (auto& e : edges) {
          if (e.j == img) e.F.row(c) /= s;
          if (e.i == img) e.F.col(c) /= s;
        }
      }
    }
    for (auto& e : edges) e.F /= e.F.norm();
  }
  return k;
}

// Solve for P with Pᵀ F_i P_i antisymmetric for all i (null vector of the stacked rows).
Matrix3x4d SolveCamera(const Matrix34dList& known, const std::vector<Eigen::Matrix3d>& F) {
  Eigen::MatrixXd A(10 * static_cast<int>(known.size()), 12);
  for (size_t i = 0; i < known.size(); ++i) {
    A.middleRows<10>(10 * static_cast<int>(i)) =
        AntisymmetryRows(F[i] / F[i].norm(), known[i] / known[i].norm());
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const auto& s = svd.singularValues();
  STRATVIEW_CHECK(s(10) > 1e-8 * s(0),
                  "the new camera is not determined by these F's (second-smallest σ/σ1 = "
                      << s(10) / s(0) << "): collinear centres or inconsistent input");
  const Eigen::Matrix<double, 12, 1> p = svd.matrixV().col(11);
  return Eigen::Map<const Matrix3x4d>(p.data());
}

}  // namespace

ThreeViewProjective ThreeViewProjectiveFromProjections(const Matrix3x4d& P1, const Matrix3x4d& P2,
                                                       const Matrix3x4d& P3) {
  for (const Matrix3x4d* P : {&P1, &P2, &P3}) CheckFiniteCamera(*P, "camera");
  ThreeViewProjective t;
  t.S12 = EpipolarProjectionFromProjections(P1, P2);
  t.S13 = EpipolarProjectionFromProjections(P1, P3);
  t.S23 = EpipolarProjectionFromProjections(P2, P3);
  t.e21 = SecondEpipole(P1, P2);
  t.e31 = SecondEpipole(P1, P3);
  t.e32 = SecondEpipole(P2, P3);
  t.e12 = SecondEpipole(P2, P1);
  t.e_N21 = t.e21.normalized();
  t.e_N31 = t.e31.normalized();
  t.e_N32 = t.e32.normalized();
  t.e_N12 = t.e12.normalized();
  t.q2 = RInf(P2, P3) - RInf(P2, P1);  // eq. (36)
  t.q1 = RInf(P1, P2) - RInf(P1, P3);
  t.beta1 = t.e31.norm() / t.e21.norm();
  t.beta2 = t.e32.norm() / t.e21.norm();
  t.gamma1 = t.e21.norm() / t.e12.norm();
  t.q_N1 = t.e21.norm() * t.q1;
  t.q_N2 = t.e21.norm() * t.q2;
  return t;
}

ProjectiveComposition ComposeProjective(const Eigen::Matrix3d& S12, const Eigen::Vector3d& e_N21,
                                        const Eigen::Matrix3d& S23, const Eigen::Vector3d& e_N32,
                                        double beta2, const Eigen::Vector3d& q_N2, double gamma1,
                                        const Eigen::Vector3d& e_N12) {
  for (const auto* m : {&S12, &S23}) CheckFinite(*m, "S");
  for (const auto* v : {&e_N21, &e_N32, &q_N2, &e_N12}) CheckFinite(*v, "vector");
  STRATVIEW_CHECK(std::isfinite(beta2) && std::isfinite(gamma1), "beta2 and gamma1 must be finite");
  ProjectiveComposition c;
  c.beta1_e_N31 = S23 * e_N21 + beta2 * e_N32 * q_N2.dot(e_N21);  // eq. (38)
  const double n = c.beta1_e_N31.norm();
  STRATVIEW_CHECK(n > 0.0, "degenerate composition: e31 vanishes (collinear centres?)");
  // eq. (39) without its last term β1 e_N31 q_N1ᵀ, which only restores S13ᵀ e_N31 = 0 (eq. 24):
  // removing the e_N31 component is the same thing without needing q_N1.
  const Eigen::Matrix3d M =
      S23 * S12 + beta2 * e_N32 * (q_N2.transpose() * S12 + gamma1 * e_N12.transpose());
  const Eigen::Vector3d u = c.beta1_e_N31 / n;
  c.S13 = M - u * (u.transpose() * M);
  return c;
}

Eigen::Vector3d TrifocalResidual(const Eigen::Matrix3d& F12, const Eigen::Matrix3d& F13,
                                 const Eigen::Matrix3d& F23) {
  const EpipolePair a = Epipoles(F12), b = Epipoles(F13), c = Epipoles(F23);
  // a.e1 = e12, a.e2 = e21; b.e1 = e13, b.e2 = e31; c.e1 = e23, c.e2 = e32.
  return Eigen::Vector3d(LineConsistency(c.e2, F13, a.e1),   // e32ᵀ F13 e12 = 0 (image 1)
                         LineConsistency(c.e1, F12, b.e1),   // e23ᵀ F12 e13 = 0 (image 2)
                         LineConsistency(b.e2, F23, a.e2));  // e31ᵀ F23 e21 = 0 (image 3)
}

ThreeViewReconstruction ThreeViewFromFundamentals(const Eigen::Matrix3d& F12,
                                                  const Eigen::Matrix3d& F13,
                                                  const Eigen::Matrix3d& F23) {
  ThreeViewReconstruction r;
  r.trifocal_residual = TrifocalResidual(F12, F13, F23);  // validates all three
  r.S12 = EpipolarProjection(F12);
  r.e_N21 = Epipoles(F12).e2;
  r.S13 = EpipolarProjection(F13);
  r.e_N31 = Epipoles(F13).e2;
  // 1. Cameras reproducing the three F's, solved in balanced image coordinates.
  FundamentalGraph graph;
  graph[{0, 1}] = F12;
  graph[{0, 2}] = F13;
  graph[{1, 2}] = F23;
  Matrix34dList P;
  try {
    P = CamerasFromFundamentalGraph(graph, 3);
  } catch (const std::invalid_argument& e) {
    ThrowInvalid(std::string("β1 and q_N1 are not determined by the three fundamental matrices: ") +
                 e.what());
  }
  // 2. The Theorem 4.8 transformation H = [I 0; aᵀ λ] (and a scale κ of P2) that brings P2 to
  //    the canonical [S12 | e_N21]; P1 = [I | 0] is unchanged by it.
  const Eigen::Vector3d& e = r.e_N21;
  const Eigen::Matrix3d M = P[1].leftCols<3>();
  const Eigen::Vector3d t = P[1].col(3);
  const double tau = e.dot(t);
  STRATVIEW_CHECK(std::abs(tau) > 1e-12 * t.norm(),
                  "recovered second camera is inconsistent with F12");
  const Eigen::Matrix3d Mp = M - e * (e.transpose() * M);
  const double kappa = (Mp.array() * r.S12.array()).sum() / r.S12.squaredNorm();
  Eigen::Matrix4d H = Eigen::Matrix4d::Identity();
  H.block<1, 3>(3, 0) = -(M.transpose() * e / tau).transpose();
  H(3, 3) = kappa / tau;  // Mp = κ S12, so P2 H / κ = [S12 | e_N21]
  r.P1 = P[0] * H;
  r.P2 = P[1] * H / kappa;
  Matrix3x4d P3 = P[2] * H;
  // 3. Read off P3 = κ3 [S13 − β1 e_N31 q_N1ᵀ | β1 e_N31] (Table 3).
  const Eigen::Vector3d& u = r.e_N31;
  const Eigen::Matrix3d L = P3.leftCols<3>();
  const double kappa3 =
      ((L - u * (u.transpose() * L)).array() * r.S13.array()).sum() / r.S13.squaredNorm();
  STRATVIEW_CHECK(std::abs(kappa3) > 0.0, "third camera is degenerate");
  P3 /= kappa3;
  r.beta1 = u.dot(P3.col(3));
  STRATVIEW_CHECK(std::abs(r.beta1) > 1e-12, "β1 ≈ 0: the third camera is degenerate");
  r.q_N1 = -(P3.leftCols<3>().transpose() * u) / r.beta1;
  r.P3 = P3;
  r.f23_residual = RelativeErrorUpToScale(FundamentalFromProjections(r.P2, r.P3), F23);
  return r;
}

Matrix3x4d CameraFromFundamentals(const Matrix34dList& known,
                                  const std::vector<Eigen::Matrix3d>& F) {
  STRATVIEW_CHECK(known.size() == F.size(), "one fundamental matrix per known camera is needed");
  STRATVIEW_CHECK(known.size() >= 2,
                  "a camera is determined by its F's with at least two "
                  "known cameras, got "
                      << known.size());
  const int n = static_cast<int>(known.size());
  std::vector<Edge> edges;
  for (int i = 0; i < n; ++i) {
    CheckCameraMatrix(known[i], "known camera");
    CheckFundamental(F[i]);
    edges.push_back({i, n, F[i]});  // image n is the new camera
  }
  const std::vector<Eigen::Vector3d> k = BalanceImages(edges, n + 1);
  Matrix34dList known_b;
  std::vector<Eigen::Matrix3d> F_b;
  for (int i = 0; i < n; ++i) {
    known_b.push_back(k[i].asDiagonal() * known[i]);
    F_b.push_back(edges[i].F);
  }
  const Matrix3x4d P = k[n].cwiseInverse().asDiagonal() * SolveCamera(known_b, F_b);
  CheckCameraMatrix(P, "recovered camera");
  return P / P.norm();
}

Matrix34dList CamerasFromFundamentalGraph(const FundamentalGraph& F, int num_views) {
  STRATVIEW_CHECK(num_views >= 2, "at least two views are needed");
  std::vector<Edge> edges;
  for (const auto& [key, f] : F) {
    STRATVIEW_CHECK(key.first >= 0 && key.first < key.second && key.second < num_views,
                    "fundamental matrix keys must be (i, j) with 0 ≤ i < j < N, got ("
                        << key.first << ", " << key.second << ")");
    CheckFundamental(f);
    edges.push_back({key.first, key.second, f});
  }
  STRATVIEW_CHECK(F.count({0, 1}) == 1, "F(0, 1) is needed to start the chain");
  const std::vector<Eigen::Vector3d> k = BalanceImages(edges, num_views);
  FundamentalGraph Fb;
  for (const auto& e : edges) Fb[{e.i, e.j}] = e.F;
  Matrix34dList P;  // balanced coordinates
  const CameraPair pair = CamerasFromFundamental(Fb.at({0, 1}));
  P.push_back(pair.P1);
  P.push_back(pair.P2 / pair.P2.norm());
  for (int k_view = 2; k_view < num_views; ++k_view) {
    Matrix34dList known;
    std::vector<Eigen::Matrix3d> Fs;
    for (int i = 0; i < k_view; ++i) {
      const auto f = Fb.find({i, k_view});
      if (f != Fb.end()) {
        known.push_back(P[i]);
        Fs.push_back(f->second);
      }
    }
    STRATVIEW_CHECK(known.size() >= 2, "view " << k_view << " has fundamental matrices with only "
                                               << known.size()
                                               << " earlier view(s); two are needed");
    const Matrix3x4d Pk = SolveCamera(known, Fs);
    P.push_back(Pk / Pk.norm());
  }
  // Back to image coordinates (P_i = K_i⁻¹ P′_i), then the space transform G = diag(K_0, 1) that
  // makes the first camera [I | 0] again.
  Eigen::Matrix4d G = Eigen::Matrix4d::Identity();
  G.topLeftCorner<3, 3>() = k[0].asDiagonal();
  for (int i = 0; i < num_views; ++i) {
    P[i] = k[i].cwiseInverse().asDiagonal() * P[i] * G;
    CheckCameraMatrix(P[i], "recovered camera");
  }
  return P;
}

namespace projective_internal {

SpaceWhitening WhitenPoints(const Vector4dList& unit_points, double floor) {
  Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
  for (const auto& X : unit_points) M += X * X.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(
      M / static_cast<double>(std::max<size_t>(unit_points.size(), 1)));
  SpaceWhitening w;
  w.eigenvalues = es.eigenvalues();
  const Eigen::Vector4d root = w.eigenvalues.cwiseMax(floor * w.eigenvalues.maxCoeff()).cwiseSqrt();
  w.W = es.eigenvectors() * root.cwiseInverse().asDiagonal() * es.eigenvectors().transpose();
  w.W_inverse = es.eigenvectors() * root.asDiagonal() * es.eigenvectors().transpose();
  return w;
}

}  // namespace projective_internal

namespace {
// The normalised DLT; nullopt with *why set for a degenerate configuration.
std::optional<Matrix3x4d> Resect(const Vector4dList& X, const Vector3dList& x, std::string* why) {
  STRATVIEW_CHECK(X.size() == x.size(), "X and x have different lengths");
  STRATVIEW_CHECK(X.size() >= 6, "resection needs at least 6 correspondences, got " << X.size());
  const int n = static_cast<int>(X.size());
  // Normalisation. Image: Hartley's (centroid at the origin, mean distance √2). Space: the
  // points are projective (a reconstruction's frame may put some of them near or across its
  // plane at infinity, where dehomogenising explodes), so each X is scaled to unit norm and the
  // cloud is whitened, X̃ = W X with W = (Σ X Xᵀ / n)^(−1/2) — a projective change of frame.
  Vector4dList Xu(n);
  std::vector<Eigen::Vector2d> xe(n);
  for (int i = 0; i < n; ++i) {
    CheckFinite(X[i], "X");
    CheckFinite(x[i], "x");
    STRATVIEW_CHECK(X[i].norm() > 0.0, "a space point is the zero vector");
    STRATVIEW_CHECK(std::abs(x[i](2)) > 0.0,
                    "image points at infinity are not supported by the resection DLT");
    Xu[i] = X[i].normalized();
    xe[i] = x[i].hnormalized();
  }
  const std::optional<Eigen::Matrix3d> T2o = TryHartleyNormalization(xe);
  if (!T2o) {
    *why = "all image points coincide";
    return std::nullopt;
  }
  const Eigen::Matrix3d& T2 = *T2o;
  const projective_internal::SpaceWhitening wh = projective_internal::WhitenPoints(Xu, 1e-14);
  const Eigen::Vector4d& ev = wh.eigenvalues;
  if (!(ev(0) > 1e-14 * ev(3))) {
    *why = "degenerate resection: the space points are coplanar";
    return std::nullopt;
  }
  const Eigen::Matrix4d& T3 = wh.W;
  Eigen::MatrixXd A(2 * n, 12);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector4d Xn = T3 * Xu[i];
    const Eigen::Vector2d xn = (T2 * xe[i].homogeneous()).head<2>();
    A.row(2 * i) << Xn.transpose(), Eigen::RowVector4d::Zero(), -xn.x() * Xn.transpose();
    A.row(2 * i + 1) << Eigen::RowVector4d::Zero(), Xn.transpose(), -xn.y() * Xn.transpose();
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const auto& s = svd.singularValues();
  if (!(s(10) > 1e-8 * s(0))) {
    std::ostringstream os;
    os << "degenerate resection (second-smallest σ/σ1 = " << s(10) / s(0) << "): coplanar points?";
    *why = os.str();
    return std::nullopt;
  }
  const Eigen::Matrix<double, 12, 1> p = svd.matrixV().col(11);
  Eigen::Matrix<double, 3, 4> Pn;
  Pn.row(0) = p.segment<4>(0).transpose();
  Pn.row(1) = p.segment<4>(4).transpose();
  Pn.row(2) = p.segment<4>(8).transpose();
  return T2.inverse() * Pn * T3;
}
}  // namespace

std::optional<Matrix3x4d> TryResectCamera(const Vector4dList& X, const Vector3dList& x) {
  std::string why;
  return Resect(X, x, &why);
}

Matrix3x4d ResectCamera(const Vector4dList& X, const Vector3dList& x) {
  std::string why;
  const std::optional<Matrix3x4d> P = Resect(X, x, &why);
  STRATVIEW_CHECK(P.has_value(), why);
  return *P;
}

Eigen::Vector3d PredictPoint(const Matrix3x4d& Pa, const Matrix3x4d& Pb, const Matrix3x4d& target,
                             const Eigen::Vector3d& xa, const Eigen::Vector3d& xb) {
  CheckCameraMatrix(target, "target");
  const Eigen::Vector3d ea = Pa * OpticalCenterHomogeneous(Pb);
  STRATVIEW_CHECK(ea.norm() > 1e-12 * Pa.norm(), "views a and b share their centre");
  const double sine = xa.normalized().cross(ea.normalized()).norm();
  STRATVIEW_CHECK(sine > 1e-9,
                  "critical set: the point lies on the baseline of the two views "
                  "(its image is the epipole), transfer is undefined");
  const Eigen::Vector4d X = TriangulatePoint({Pa, Pb}, {xa, xb});
  return target * X;
}

CanonicalNView CanonicalProjectiveNView(const Matrix34dList& Ps) {
  STRATVIEW_CHECK(Ps.size() >= 2, "at least two cameras are needed, got " << Ps.size());
  CanonicalNView c;
  c.T = CanonicalProjective(Ps[0], Ps[1]).T;
  const Eigen::Matrix4d Tinv = c.T.inverse();
  for (const auto& P : Ps) {
    CheckCameraMatrix(P, "camera");
    c.cameras.push_back(P * Tinv);
  }
  const int n = static_cast<int>(Ps.size());
  c.parameters = {11 * n - 15, 15};
  return c;
}

}  // namespace stratview
