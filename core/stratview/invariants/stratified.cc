#include "stratview/invariants/stratified.h"

#include <Eigen/Dense>
#include <cmath>

#include "stratview/base/check.h"
#include "stratview/base/decompositions.h"
#include "stratview/base/homogeneous.h"
#include "stratview/invariants/space.h"

namespace stratview {

namespace {

void Require(const Structure& s, Stratum level, const char* what) {
  STRATVIEW_CHECK(static_cast<int>(level) <= static_cast<int>(s.stratum),
                  what << " is a " << StratumName(level)
                       << " invariant, but the structure is only known up to a "
                       << StratumName(s.stratum) << " transformation");
}

void CheckIndex(const Structure& s, int i) {
  STRATVIEW_CHECK(i >= 0 && i < static_cast<int>(s.points.size()),
                  "point index " << i << " out of range (" << s.points.size() << " points)");
}

// Finite Euclidean coordinates (affine and finer strata). Throws for a point at infinity.
Eigen::Vector3d Finite(const Structure& s, int i) {
  CheckIndex(s, i);
  const Eigen::Vector4d& X = s.points[static_cast<size_t>(i)];
  STRATVIEW_CHECK(std::abs(X(3)) > 1e-12 * X.norm(), "point " << i << " is at infinity");
  return X.hnormalized();
}

}  // namespace

Structure AffineStructure(const Vector4dList& points, const Eigen::Vector4d& pi) {
  CheckFinite(pi, "plane_at_infinity");
  STRATVIEW_CHECK(pi.norm() > 0, "plane_at_infinity is zero");
  // H⁻ᵀ π ∼ e4 ⇔ πᵀ H⁻¹ ∼ e4ᵀ ⇔ the last row of H is πᵀ (up to scale); complete to a basis.
  Eigen::Matrix4d H;
  const Eigen::Vector4d p = pi.normalized();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(p.transpose(), Eigen::ComputeFullV);
  H.topRows<3>() = svd.matrixV().rightCols<3>().transpose();
  H.row(3) = p.transpose();
  Structure s{Stratum::affine, {}};
  for (const auto& X : points) {
    CheckFinite(X, "point");
    s.points.push_back(H * X);
  }
  return s;
}

StratifiedInvariants PointInvariants(const Structure& s, Stratum level) {
  Require(s, level, "the requested invariant set");
  const int n = static_cast<int>(s.points.size());
  StratifiedInvariants out;
  out.level = level;
  std::vector<double> v;
  switch (level) {
    case Stratum::projective: {
      STRATVIEW_CHECK(n >= 6, "projective invariants of points need at least 6 points, got " << n);
      const Eigen::Matrix4d H =
          CanonicalFrame(Vector4dList(s.points.begin(), s.points.begin() + 5));
      for (int i = 5; i < n; ++i) {
        const Eigen::Vector4d y = H * s.points[static_cast<size_t>(i)];
        STRATVIEW_CHECK(std::abs(y(3)) > 1e-12 * y.norm(),
                        "point " << i << " lies on the plane x1x2x3");
        for (int k = 0; k < 3; ++k) {
          v.push_back(y(k) / y(3));
          out.names.push_back("x" + std::to_string(i + 1) + "." + "abc"[k] + "/d");
        }
      }
      break;
    }
    case Stratum::affine: {
      STRATVIEW_CHECK(n >= 5, "affine invariants of points need at least 5 points, got " << n);
      Eigen::Matrix3d B;
      const Eigen::Vector3d o = Finite(s, 0);
      for (int k = 0; k < 3; ++k) B.col(k) = Finite(s, k + 1) - o;
      STRATVIEW_CHECK(InverseConditionNumber(B) > 1e-10,
                      "points 1..4 are coplanar: no affine frame");
      const Eigen::Matrix3d Bi = B.inverse();
      for (int i = 4; i < n; ++i) {
        const Eigen::Vector3d c = Bi * (Finite(s, i) - o);
        for (int k = 0; k < 3; ++k) {
          v.push_back(c(k));
          out.names.push_back("x" + std::to_string(i + 1) + ".affine" + std::to_string(k + 1));
        }
      }
      break;
    }
    case Stratum::similarity:
    case Stratum::euclidean: {
      STRATVIEW_CHECK(n >= 3, "similarity invariants of points need at least 3 points, got " << n);
      const Eigen::Vector3d o = Finite(s, 0), p1 = Finite(s, 1), p2 = Finite(s, 2);
      const double d = (p1 - o).norm();
      STRATVIEW_CHECK(d > 0, "points 1 and 2 coincide");
      const Eigen::Vector3d ex = (p1 - o) / d;
      Eigen::Vector3d ey = (p2 - o) - ex.dot(p2 - o) * ex;
      STRATVIEW_CHECK(ey.norm() > 1e-12 * d, "points 1, 2, 3 are collinear: no frame");
      ey.normalize();
      const Eigen::Vector3d ez = ex.cross(ey);
      const double scale = level == Stratum::similarity ? 1.0 / d : 1.0;
      for (int i = 1; i < n; ++i) {
        const Eigen::Vector3d q = scale * (Finite(s, i) - o);
        const double c[3] = {q.dot(ex), q.dot(ey), q.dot(ez)};
        for (int k = 0; k < 3; ++k) {
          if (i == 1 && (k > 0 || level == Stratum::similarity)) continue;  // x2 = (1 or d, 0, 0)
          if (i == 2 && k == 2) continue;                                   // x3 in the xy-plane
          v.push_back(c[k]);
          out.names.push_back("x" + std::to_string(i + 1) + "." + "xyz"[k]);
        }
      }
      break;
    }
  }
  out.values = Eigen::Map<Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
  return out;
}

double VolumeRatio(const Structure& s, const std::array<int, 4>& a, const std::array<int, 4>& b) {
  Require(s, Stratum::affine, "a ratio of volumes");
  auto vol = [&](const std::array<int, 4>& t) {
    Eigen::Matrix3d M;
    const Eigen::Vector3d o = Finite(s, t[0]);
    for (int k = 0; k < 3; ++k) M.col(k) = Finite(s, t[k + 1]) - o;
    return M.determinant();
  };
  const double vb = vol(b);
  STRATVIEW_CHECK(std::abs(vb) > 0, "the second tetrahedron is flat");
  return vol(a) / vb;
}

double ParallelLengthRatio(const Structure& s, int a0, int a1, int b0, int b1, double tol) {
  Require(s, Stratum::affine, "a ratio of lengths on parallel lines");
  const Eigen::Vector3d u = Finite(s, a1) - Finite(s, a0), w = Finite(s, b1) - Finite(s, b0);
  STRATVIEW_CHECK(u.norm() > 0 && w.norm() > 0, "a segment has zero length");
  STRATVIEW_CHECK(
      u.normalized().cross(w.normalized()).norm() <= tol,
      "the segments are not parallel (an affine ratio of lengths needs parallel lines)");
  return u.dot(w) / w.squaredNorm();  // signed: + for the same direction
}

Eigen::Vector4d Midpoint(const Structure& s, int a, int b) {
  Require(s, Stratum::affine, "a midpoint");
  return (0.5 * (Finite(s, a) + Finite(s, b))).homogeneous();
}

double Angle(const Structure& s, int vertex, int a, int b) {
  Require(s, Stratum::similarity, "an angle");
  const Eigen::Vector3d u = Finite(s, a) - Finite(s, vertex), w = Finite(s, b) - Finite(s, vertex);
  STRATVIEW_CHECK(u.norm() > 0 && w.norm() > 0, "a side of the angle has zero length");
  return std::atan2(u.cross(w).norm(), u.dot(w));
}

double LengthRatio(const Structure& s, int a0, int a1, int b0, int b1) {
  Require(s, Stratum::similarity, "a ratio of lengths");
  const double lb = (Finite(s, b1) - Finite(s, b0)).norm();
  STRATVIEW_CHECK(lb > 0, "the second segment has zero length");
  return (Finite(s, a1) - Finite(s, a0)).norm() / lb;
}

double Length(const Structure& s, int a, int b) {
  Require(s, Stratum::euclidean, "a length");
  return (Finite(s, b) - Finite(s, a)).norm();
}

}  // namespace stratview
