// Invariants of space configurations computed from two views without reconstruction
// (seed 001 §11.1, §12, §13). Convention: x2ᵀ F x1 = 0, image points/lines homogeneous 3-vectors.
//
//  · Lemma 11.10: the points of space imaged on the line l by P form the plane Pᵀl; a line seen in
//    two views is the meet of the planes P1ᵀl1 and P2ᵀl2 (returned as a plane-pair SpaceLine).
//  · Carlsson (eq. 23): |λi λj| = k · u′ᵢⱼᵀ F uᵢⱼ with uᵢⱼ = lᵢ × lⱼ in view 1 and u′ᵢⱼ in view 2.
//    The factor k is common to brackets whose lines are balanced (each line appearing equally
//    often in numerator and denominator): the four-line vector (eq. 22) and the eq. 24-type
//    six-point ratios, with u_{ij:kl} = (u_i × u_j) × (u_k × u_l) (eq. 25). (The eq. 17 ratio is
//    not line-balanced: it is not one of these — checked numerically, see the tests.)
//  · Gros–Quan (§12, Prop. 12.11): four points are coplanar iff the homography taking u1, u2, u3
//    and the epipole e1 to u′1, u′2, u′3, e2 also takes u4 to u′4; the same homography gives the
//    image (in view 2) of the point where a line meets the plane of three points; from these, the
//    invariants of three points + two lines (two five-point invariants), four points + one line
//    (a cross ratio) and six points (three cross ratios of six points on the line x5x6).
// Each two-view function has a space counterpart (same ordering) for checking against a
// reconstruction: *3D below.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "stratview/base/types.h"
#include "stratview/invariants/space.h"

namespace stratview {

SpaceLine LineFromTwoViews(const Matrix3x4d& P1, const Eigen::Vector3d& l1, const Matrix3x4d& P2,
                           const Eigen::Vector3d& l2);  // planes P1ᵀl1, P2ᵀl2

// eq. (23) right-hand side for lines i, j: (l2_i × l2_j)ᵀ F (l1_i × l1_j).
double TwoViewLineBracket(const Eigen::Matrix3d& F, const Eigen::Vector3d& l1_i,
                          const Eigen::Vector3d& l2_i, const Eigen::Vector3d& l1_j,
                          const Eigen::Vector3d& l2_j);

// eq. (22) via (23): unit homogeneous 3-vector, sign fixed like FourLineInvariants. Throws if all
// three components vanish (degenerate, see §11.3).
Eigen::Vector3d FourLineInvariantsTwoView(const Eigen::Matrix3d& F, const Vector3dList& lines1,
                                          const Vector3dList& lines2,
                                          double degenerate_tolerance = 1e-10);

// eq. (25) and its two relabellings: the same three values as SixPointInvariants.
Eigen::Vector3d SixPointInvariantsTwoView(const Eigen::Matrix3d& F, const Vector3dList& x1,
                                          const Vector3dList& x2,
                                          double degenerate_tolerance = 1e-10);

struct CoplanarityResult {
  bool coplanar = false;
  double transfer_error = 0;  // pixels in view 2: ‖H u4 − u′4‖ (inhomogeneous)
  Eigen::Matrix3d H = Eigen::Matrix3d::Identity();  // u1, u2, u3, e1 → u′1, u′2, u′3, e2
};
// Prop. 12.11. `tolerance_px` decides `coplanar`. Throws if a point coincides with an epipole or
// three of {u1, u2, u3, e} are collinear.
CoplanarityResult CoplanarityTest(const Eigen::Matrix3d& F, const Vector3dList& x1,
                                  const Vector3dList& x2, double tolerance_px = 1.0);

// The homography of the plane through three points (images u_i ↔ u′_i) fixed by the epipoles.
Eigen::Matrix3d PlaneHomographyFromThreePoints(const Eigen::Matrix3d& F, const Vector3dList& x1,
                                               const Vector3dList& x2);

// Image in view 2 of the point where the line (l1 ↔ l2) meets the plane of the three points.
Eigen::Vector3d LinePlaneIntersectionTwoView(const Eigen::Matrix3d& F, const Vector3dList& x1,
                                             const Vector3dList& x2, const Eigen::Vector3d& l1,
                                             const Eigen::Vector3d& l2);

// Three points + two lines: FivePointInvariants(u′1, u′2, u′3, A′∩HA, B′∩HB).
Eigen::Vector2d ThreePointsTwoLinesInvariants(const Eigen::Matrix3d& F, const Vector3dList& x1,
                                              const Vector3dList& x2, const Vector3dList& lines1,
                                              const Vector3dList& lines2);
// Four points + one line: the cross ratio of the points where the line meets the planes of the
// four triples (triple j omits point j), in that order.
double FourPointsOneLineInvariant(const Eigen::Matrix3d& F, const Vector3dList& x1,
                                  const Vector3dList& x2, const Eigen::Vector3d& l1,
                                  const Eigen::Vector3d& l2);
// Six points: on the line x5x6, Y_j = its meet with the plane of {x1..x4} \ {x_j}; returns
// CR(Y1, Y2, Y3, Y4), CR(Y1, Y2, Y3, x5), CR(Y1, Y2, Y3, x6).
Eigen::Vector3d SixPointsGrosQuanInvariants(const Eigen::Matrix3d& F, const Vector3dList& x1,
                                            const Vector3dList& x2);

// Space counterparts (points homogeneous 4-vectors, lines as two points).
Eigen::Vector2d ThreePointsTwoLinesInvariants3D(const Vector4dList& X,
                                                const std::vector<SpaceLine>& lines);
double FourPointsOneLineInvariant3D(const Vector4dList& X, const SpaceLine& line);
Eigen::Vector3d SixPointsGrosQuanInvariants3D(const Vector4dList& X);

}  // namespace stratview
