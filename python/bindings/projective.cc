// Bindings for core/stratview/projective: two_view, plane_homography, reconstruction.
#include "common.h"
#include "stratview/projective/plane_homography.h"
#include "stratview/projective/reconstruction.h"
#include "stratview/projective/two_view.h"

namespace stratview::python {

void BindProjective(py::module_& m) {
  using namespace pybind11::literals;

  py::class_<ParameterCount>(m, "ParameterCount", "Parameter counts of a canonical decomposition.")
      .def_readonly("invariant", &ParameterCount::invariant)
      .def_readonly("transform", &ParameterCount::transform)
      .def_property_readonly("total", &ParameterCount::total);

  m.def("fundamental_from_projections",
        [](const Array& P1, const Array& P2) {
          return FundamentalFromProjections(ToCamera(P1, "P1"), ToCamera(P2, "P2"));
        },
        "P1"_a, "P2"_a,
        "F with x2ᵀ F x1 = 0; for finite P1 exactly F = [e2]ₓ P2 P1⁻¹ (seed 000 eq. 13, scale "
        "kept). ValueError for coincident centres.");
  m.def("second_epipole",
        [](const Array& P1, const Array& P2) {
          return SecondEpipole(ToCamera(P1, "P1"), ToCamera(P2, "P2"));
        },
        "P1"_a, "P2"_a, "Scale-consistent e2 = p2 − P2 P1⁻¹ p1 (seed 000 eq. 12).");
  m.def("check_fundamental",
        [](const Array& F, double tol) { CheckFundamental(ToMat3(F, "F"), tol); }, "F"_a,
        "rank_tol"_a = kFundamentalRankTolerance, "ValueError unless F has rank 2.");
  m.def("enforce_rank2", [](const Array& F) { return EnforceRank2(ToMat3(F, "F")); }, "F"_a,
        "Closest rank-2 matrix (Frobenius).");
  m.def("epipoles",
        [](const Array& F) {
          const EpipolePair e = Epipoles(ToMat3(F, "F"));
          return py::make_tuple(e.e1, e.e2);
        },
        "F"_a, "(e1, e2), unit vectors with F e1 = 0 and Fᵀ e2 = 0. ValueError unless rank F = 2.");
  m.def("epipolar_projection", [](const Array& F) { return EpipolarProjection(ToMat3(F, "F")); },
        "F"_a,
        "S = −[e2]ₓ F with the unit e2 of epipoles(F) (seed 000 eq. 11): F = [e2]ₓ S, Sᵀ e2 = 0.");
  m.def("epipolar_projection_from_projections",
        [](const Array& P1, const Array& P2) {
          return EpipolarProjectionFromProjections(ToCamera(P1, "P1"), ToCamera(P2, "P2"));
        },
        "P1"_a, "P2"_a,
        "S = −[e2]ₓ² H∞ / ‖e2‖² (seed 000 eq. 16) for the scale-consistent e2.");
  m.def("swapped_epipolar_projection",
        [](const Array& F) { return SwappedEpipolarProjection(ToMat3(F, "F")); }, "F"_a,
        "S′ = [e1]ₓ Sᵀ [e2]ₓ, the epipolar projection of the swapped pair (up to scale).");
  m.def("dual_fundamental", [](const Array& F) { return DualFundamental(ToMat3(F, "F")); },
        "F"_a, "G = [e2]ₓ F [e1]ₓ (seed 000 eq. 26), maps lines to points.");

  py::class_<CanonicalProjectivePair>(
      m, "CanonicalProjectivePair",
      "Table 2, projective level: P1 = first @ T, P2 = second @ T with first = [I | 0], "
      "second = [S | e_N].")
      .def_readonly("first", &CanonicalProjectivePair::first)
      .def_readonly("second", &CanonicalProjectivePair::second)
      .def_readonly("T", &CanonicalProjectivePair::T)
      .def_readonly("S", &CanonicalProjectivePair::S)
      .def_readonly("e_N", &CanonicalProjectivePair::e_N)
      .def_property_readonly_static(
          "parameters", [](py::object) { return CanonicalProjectivePair::Parameters(); })
      .def_property_readonly("level", [](const CanonicalProjectivePair&) { return "projective"; });
  m.def("canonical_projective",
        [](const Array& P1, const Array& P2) {
          return CanonicalProjective(ToCamera(P1, "P1"), ToCamera(P2, "P2"));
        },
        "P1"_a, "P2"_a, "Projective canonical decomposition of two finite cameras (Table 2).");

  m.def("factorize_fundamental",
        [](const Array& F, double alpha) {
          const FundamentalFactorization f = FactorizeFundamental(ToMat3(F, "F"), alpha);
          return py::make_tuple(f.M, f.t);
        },
        "F"_a, "alpha"_a = 1.0, "(M, t) with F = [t]ₓ M by the SVD (seed 001 Prop. 4.6).");
  m.def("cameras_from_fundamental",
        [](const Array& F, py::object a, double lambda) {
          const Eigen::Vector3d av =
              a.is_none() ? Eigen::Vector3d::Zero() : ToVec3(Array::ensure(a), "a");
          const CameraPair p = CamerasFromFundamental(ToMat3(F, "F"), av, lambda);
          return py::make_tuple(p.P1, p.P2);
        },
        "F"_a, "a"_a = py::none(), "scale"_a = 1.0,
        "(P1, P2) with P1 = [I | 0], P2 = [M + t aᵀ | scale·t] realizing F (seed 001 Prop. 4.6, "
        "Theorem 4.8: every realization has this form).");
  m.def("transform_between_camera_pairs",
        [](const Array& P1, const Array& P2, const Array& Q1, const Array& Q2) {
          const PairTransform t = TransformBetweenCameraPairs(
              ToCamera(P1, "P1"), ToCamera(P2, "P2"), ToCamera(Q1, "Q1"), ToCamera(Q2, "Q2"));
          return py::make_tuple(t.G, t.residual);
        },
        "P1"_a, "P2"_a, "Q1"_a, "Q2"_a,
        "(G, residual) with Q1 ∼ P1 G, Q2 ∼ P2 G; residual ≈ 0 iff the pairs are projectively "
        "equivalent (seed 001 Theorem 4.8).");

  m.def("compatibility_residual",
        [](const Array& H, const Array& F) {
          return CompatibilityResidual(ToMat3(H, "H"), ToMat3(F, "F"));
        },
        "H"_a, "F"_a, "‖HᵀF + FᵀH‖ / (‖H‖‖F‖) (seed 000 eq. 19).");
  m.def("is_compatible_homography",
        [](const Array& H, const Array& F, double tol) {
          return IsCompatibleHomography(ToMat3(H, "H"), ToMat3(F, "F"), tol);
        },
        "H"_a, "F"_a, "tol"_a = 1e-9, "Hᵀ F + Fᵀ H = 0 within tol (eq. 19 ⇔ eq. 20).");
  m.def("plane_vector",
        [](const Array& H, const Array& F, double tol) {
          return PlaneVector(ToMat3(H, "H"), ToMat3(F, "F"), tol);
        },
        "H"_a, "F"_a, "tol"_a = 1e-6,
        "r_Π with λH = S + e2 r_Πᵀ (seed 000 eq. 25), e2 the unit epipole of epipoles(F).");
  m.def("homography_from_plane_vector",
        [](const Array& F, const Array& r) {
          return HomographyFromPlaneVector(ToMat3(F, "F"), ToVec3(r, "r"));
        },
        "F"_a, "r"_a, "H_Π = S + e2 rᵀ (seed 000 eq. 25).");
  m.def("homography_from_fundamental_and_points",
        [](const Array& F, const Array& x1, const Array& x2) {
          return HomographyFromFundamentalAndPoints(ToMat3(F, "F"), ToPoints2D(x1, "x1"),
                                                    ToPoints2D(x2, "x2"));
        },
        "F"_a, "x1"_a, "x2"_a,
        "Homography of the plane through ≥ 3 points (x1, x2: (N, 2) or (N, 3)), compatible with "
        "F. ValueError for collinear/degenerate points.");

  m.def("triangulate",
        [](const py::object& Ps, const Array& xs, bool refine) {
          const Matrix34dList cams = ToCameras(Ps, "Ps");
          const Vector3dList pts = ToPoints2D(xs, "xs");
          return refine ? TriangulatePointRefined(cams, pts) : TriangulatePoint(cams, pts);
        },
        "Ps"_a, "xs"_a, "refine"_a = false,
        "Homogeneous 4-vector X with xs[i] ∼ Ps[i] X: linear DLT (seed 001 §4.3), optionally "
        "refined by Ceres on reprojection error. xs: (V, 2) or (V, 3), one row per view.");
  m.def("triangulate_points",
        [](const Array& P1, const Array& P2, const Array& x1, const Array& x2) {
          return ToRows(TriangulatePoints(ToCamera(P1, "P1"), ToCamera(P2, "P2"),
                                          ToPoints2D(x1, "x1"), ToPoints2D(x2, "x2")));
        },
        "P1"_a, "P2"_a, "x1"_a, "x2"_a, "(N, 4) homogeneous points from two views (DLT).");
  m.def("triangulate_canonical_pair",
        [](const Array& P2, const Array& x1, const Array& x2) {
          return TriangulateCanonicalPair(ToCamera(P2, "P2"), ToVec3(x1, "x1"), ToVec3(x2, "x2"));
        },
        "P2"_a, "x1"_a, "x2"_a,
        "seed 001 §4.3 for P1 = [I | 0], P2 = [M | t]: X = [x1; α] with M x1 = β x2 − α t.");
  m.def("reprojection_error",
        [](const py::object& Ps, const Array& xs, const Array& X) {
          return ReprojectionError(ToCameras(Ps, "Ps"), ToPoints2D(xs, "xs"), ToVec4(X, "X"));
        },
        "Ps"_a, "xs"_a, "X"_a, "RMS reprojection error (pixels) of X.");
}

}  // namespace stratview::python
