// Bindings for core/stratview/affine: infinity homography, r∞, normalised quantities, (Q, s),
// chirality and the quasi-affine test.
#include "common.h"
#include "stratview/affine/affine_calibration.h"
#include "stratview/affine/chirality.h"
#include "stratview/affine/infinity_homography.h"
#include "stratview/affine/propagation.h"

namespace stratview::python {

void BindAffine(py::module_& m) {
  using namespace pybind11::literals;
  auto two = [](auto fn) {
    return [fn](const Array& P1, const Array& P2) {
      return fn(ToCamera(P1, "P1"), ToCamera(P2, "P2"));
    };
  };
  m.def("infinity_homography", two(&InfinityHomography), "P1"_a, "P2"_a,
        "H∞ = P2 P1⁻¹ (seed 000 eq. 15): v2 ∼ H∞ v1 for vanishing points. Both cameras finite.");
  m.def("first_epipole", two(&FirstEpipole), "P1"_a, "P2"_a,
        "Scale-consistent e1 = p1 − P1 P2⁻¹ p2, with H∞ e1 = −e2 (eq. 30).");
  m.def("plane_at_infinity_vector", two(&PlaneAtInfinityVector), "P1"_a, "P2"_a,
        "r∞ = H∞ᵀ e2 / ‖e2‖² (seed 000 eq. 17), so that H∞ = S + e2 r∞ᵀ.");
  m.def("swapped_fundamental", two(&SwappedFundamental), "P1"_a, "P2"_a,
        "F′ = [e1]ₓ H∞⁻¹ = Fᵀ / det H∞ (eq. 30 corrected).");
  m.def(
      "infinity_homography_from_plane_vector",
      [](const Array& F, const Array& r) {
        return InfinityHomographyFromPlaneVector(ToMat3(F, "F"), ToVec3(r, "r_inf"));
      },
      "F"_a, "r_inf"_a, "H∞ = S + e2 r∞ᵀ with the unit e2 of epipoles(F).");

  py::class_<NormalizedAffineQuantities>(m, "NormalizedAffine",
                                         "seed 000 eq. 28–29: e_N, r∞N, L_N, ν_N and ‖e2‖.")
      .def_readonly("e_N", &NormalizedAffineQuantities::e_N)
      .def_readonly("r_inf_N", &NormalizedAffineQuantities::r_inf_N)
      .def_readonly("L_N", &NormalizedAffineQuantities::L_N)
      .def_readonly("nu_N", &NormalizedAffineQuantities::nu_N)
      .def_readonly("e_norm", &NormalizedAffineQuantities::e_norm);
  m.def("normalized_affine", two(&NormalizedAffine), "P1"_a, "P2"_a,
        "Normalised affine quantities of a pair (seed 000 eq. 28–29).");

  py::class_<CanonicalAffinePair>(
      m, "CanonicalAffinePair",
      "Table 2, affine level: P1 = first @ T, P2 = second @ T, first = [I | 0], "
      "second = [H_inf | e_N], T affine.")
      .def_readonly("first", &CanonicalAffinePair::first)
      .def_readonly("second", &CanonicalAffinePair::second)
      .def_readonly("T", &CanonicalAffinePair::T)
      .def_readonly("H_inf", &CanonicalAffinePair::H_inf)
      .def_readonly("e_N", &CanonicalAffinePair::e_N)
      .def_property_readonly_static("parameters",
                                    [](py::object) { return CanonicalAffinePair::Parameters(); })
      .def_property_readonly("level", [](const CanonicalAffinePair&) { return "affine"; });
  m.def("canonical_affine", two(&CanonicalAffine), "P1"_a, "P2"_a,
        "Affine canonical decomposition (Table 2).");

  py::class_<UnimodularPair>(
      m, "UnimodularPair",
      "(Q, s): P1 = kappa1 [I | 0] U, P2 = kappa2 [Q | s] U, det U[:3,:3] = 1.")
      .def_readonly("Q", &UnimodularPair::Q)
      .def_readonly("s", &UnimodularPair::s)
      .def_readonly("U", &UnimodularPair::U)
      .def_readonly("kappa1", &UnimodularPair::kappa1)
      .def_readonly("kappa2", &UnimodularPair::kappa2);
  m.def(
      "unimodular",
      [](const Array& P1, const Array& P2, const std::string& normalization) {
        STRATVIEW_CHECK(normalization == "unit_determinant" || normalization == "unit_translation",
                        "normalization must be 'unit_determinant' or 'unit_translation', got '"
                            << normalization << "'");
        return Unimodular(ToCamera(P1, "P1"), ToCamera(P2, "P2"),
                          normalization == "unit_determinant"
                              ? UnimodularNormalization::kUnitDeterminant
                              : UnimodularNormalization::kUnitTranslation);
      },
      "P1"_a, "P2"_a, "normalization"_a = "unit_determinant",
      "The unimodular (Q, s) representation (seed 000 §4.2): det Q = 1 or ‖s‖ = 1.");
  m.def(
      "affine_plane_vector",
      [](const Array& P1, const Array& P2, const Array& plane) {
        return AffinePlaneVector(ToCamera(P1, "P1"), ToCamera(P2, "P2"), ToVec4(plane, "plane"));
      },
      "P1"_a, "P2"_a, "plane"_a, "ν_Π with H_Π = H∞ + e2 ν_Πᵀ (seed 000 eq. 55); plane πᵀX = 0.");
  m.def(
      "plane_homography_from_projections",
      [](const Array& P1, const Array& P2, const Array& plane) {
        return PlaneHomographyFromProjections(ToCamera(P1, "P1"), ToCamera(P2, "P2"),
                                              ToVec4(plane, "plane"));
      },
      "P1"_a, "P2"_a, "plane"_a, "H_Π with x2 ∼ H_Π x1 for points of the plane πᵀX = 0.");

  // ---- affine calibration (§7.2, §7.3)
  m.def(
      "infinity_homography_from_vanishing_points",
      [](const Array& F, const Array& v1, const Array& v2) {
        return InfinityHomographyFromVanishingPoints(ToMat3(F, "F"), ToPoints2D(v1, "v1"),
                                                     ToPoints2D(v2, "v2"));
      },
      "F"_a, "v1"_a, "v2"_a,
      "H∞ from ≥ 3 pairs of vanishing points ((N, 2) or (N, 3)) and F, least squares (§7.2).");
  m.def(
      "infinity_homography_average",
      [](const Array& x1, const Array& x2) {
        return InfinityHomographyAverage(ToPoints2D(x1, "x1"), ToPoints2D(x2, "x2"));
      },
      "x1"_a, "x2"_a,
      "The 'average homography' approximation of H∞ (§7.2): the homography of all "
      "correspondences; exact for pure rotation, approximate with translation.");
  m.def(
      "infinity_homography_from_far_points",
      [](const Array& F, const Array& x1, const Array& x2) {
        return InfinityHomographyFromFarPoints(ToMat3(F, "F"), ToPoints2D(x1, "x1"),
                                               ToPoints2D(x2, "x2"));
      },
      "F"_a, "x1"_a, "x2"_a,
      "APPROXIMATION of H∞: the F-compatible homography through ≥ 3 distant points.");
  m.def(
      "pure_translation_residual",
      [](const Array& F) { return PureTranslationResidual(ToMat3(F, "F")); }, "F"_a,
      "Compatibility residual of H∞ = I with F (≈ 0 for a pure translation, same intrinsics).");
  m.def(
      "infinity_homography_moduli",
      [](const Array& H) { return InfinityHomographyModuli(ToMat3(H, "H")); }, "H"_a,
      "Moduli of the eigenvalues of H/∛det H, decreasing; all 1 for equal intrinsics (§7.3).");
  m.def(
      "infinity_homography_moduli_spread",
      [](const Array& H) { return InfinityHomographyModuliSpread(ToMat3(H, "H")); }, "H"_a,
      "Largest over smallest eigenvalue modulus of H: 1 for equal intrinsics, inf if singular.");
  m.def(
      "moduli_suggest_equal_intrinsics",
      [](const Array& H, double tol) { return ModuliSuggestEqualIntrinsics(ToMat3(H, "H"), tol); },
      "H"_a, "tol"_a = 1e-6,
      "All eigenvalue moduli within tol of 1 (necessary for equal intrinsics).");

  m.def(
      "compose_affine",
      [](const Array& H12, const Array& e21, const Array& H23, const Array& e32) {
        const AffineComposition c = ComposeAffine(ToMat3(H12, "H12"), ToVec3(e21, "e21"),
                                                  ToMat3(H23, "H23"), ToVec3(e32, "e32"));
        return py::make_tuple(c.H13, c.e31);
      },
      "H12"_a, "e21"_a, "H23"_a, "e32"_a,
      "(H∞13, e31) = (H∞23 H∞12, H∞23 e21 + e32) (seed 000 eq. 33–34), scale-consistent inputs.");
  m.def(
      "compose_unimodular",
      [](const Array& Q12, const Array& s21, const Array& Q23, const Array& s32) {
        const AffineComposition c = ComposeAffine(ToMat3(Q12, "Q12"), ToVec3(s21, "s21"),
                                                  ToMat3(Q23, "Q23"), ToVec3(s32, "s32"));
        return py::make_tuple(c.H13, c.e31);
      },
      "Q12"_a, "s21"_a, "Q23"_a, "s32"_a,
      "(Q13, s31) = (Q23 Q12, Q23 s21 + s32) (eq. 33–34, unit-determinant (Q, s)).");
  m.def(
      "affine_epipole_ratios",
      [](const Array& H23, const Array& a, const Array& b, const Array& c) {
        return AffineEpipoleRatios(ToMat3(H23, "H23"), ToVec3(a, "e_N21"), ToVec3(b, "e_N31"),
                                   ToVec3(c, "e_N32"));
      },
      "H23"_a, "e_N21"_a, "e_N31"_a, "e_N32"_a,
      "(β1, β2) with β1 e_N31 = H∞23 e_N21 + β2 e_N32 (eq. 48), least squares.");
  m.def(
      "cofactor", [](const Array& M) { return Cofactor(ToMat3(M, "M")); }, "M"_a,
      "cof(M) = det(M) M⁻ᵀ, with cof(M)[x]ₓy = [Mx]ₓMy (eq. 57).");
  m.def(
      "plane_at_infinity_from_homography",
      [](const Array& P1, const Array& P2, const Array& H, double tol) {
        const PlaneAtInfinity p = PlaneAtInfinityFromHomography(
            ToCamera(P1, "P1"), ToCamera(P2, "P2"), ToMat3(H, "H_inf_12"), tol);
        return py::make_tuple(p.plane, p.residual);
      },
      "P1"_a, "P2"_a, "H_inf_12"_a, "tol"_a = kMeasuredTolerance,
      "(π∞, residual): the plane at infinity of the cameras' frame from H∞ of one pair (§6.3).");
  m.def(
      "homography_from_plane",
      [](const Array& Pi, const Array& Pj, const Array& plane) {
        return HomographyFromPlane(ToCamera(Pi, "Pi"), ToCamera(Pj, "Pj"), ToVec4(plane, "plane"));
      },
      "Pi"_a, "Pj"_a, "plane"_a, "The homography x_j ∼ H x_i induced by the plane πᵀX = 0.");
  m.def(
      "propagate_infinity_homography",
      [](const Array& F12, const Array& F23, const Array& F13, const Array& H12) {
        const PropagatedInfinityHomographies p = PropagateInfinityHomography(
            ToMat3(F12, "F12"), ToMat3(F23, "F23"), ToMat3(F13, "F13"), ToMat3(H12, "H_inf_12"));
        return py::make_tuple(p.H23, p.H13);
      },
      "F12"_a, "F23"_a, "F13"_a, "H_inf_12"_a,
      "(H∞23, H∞13) from the three F's and H∞12 (seed 000 §6.3), normalised to H[2,2] = 1.");

  py::class_<CanonicalAffineNView>(
      m, "CanonicalAffineNView",
      "Table 4 affine: Ps[i] = cameras[i] @ T, cameras[i] = [H∞1i | β_i e_N i1].")
      .def_readonly("cameras", &CanonicalAffineNView::cameras)
      .def_readonly("T", &CanonicalAffineNView::T)
      .def_readonly("H_inf", &CanonicalAffineNView::H_inf)
      .def_readonly("e_N", &CanonicalAffineNView::e_N)
      .def_readonly("beta", &CanonicalAffineNView::beta)
      .def_readonly("parameters", &CanonicalAffineNView::parameters)
      .def_property_readonly("level", [](const CanonicalAffineNView&) { return "affine"; });
  m.def(
      "canonical_affine_n_view",
      [](const py::object& Ps) { return CanonicalAffineNViewFromProjections(ToCameras(Ps, "Ps")); },
      "Ps"_a, "Affine canonical decomposition of N cameras (Table 4, 11N − 12 + 12).");

  py::class_<CanonicalUnimodularNView>(
      m, "CanonicalUnimodularNView",
      "Table 4 unimodular: Ps[i] = cameras[i] @ T, cameras[i] = κ_i [Q_1i | s_i1].")
      .def_readonly("cameras", &CanonicalUnimodularNView::cameras)
      .def_readonly("T", &CanonicalUnimodularNView::T)
      .def_readonly("Q", &CanonicalUnimodularNView::Q)
      .def_readonly("s", &CanonicalUnimodularNView::s)
      .def_readonly("kappa", &CanonicalUnimodularNView::kappa)
      .def_readonly("parameters", &CanonicalUnimodularNView::parameters)
      .def_property_readonly("level", [](const CanonicalUnimodularNView&) { return "unimodular"; });
  m.def(
      "canonical_unimodular_n_view",
      [](const py::object& Ps) {
        return CanonicalUnimodularNViewFromProjections(ToCameras(Ps, "Ps"));
      },
      "Ps"_a, "Unimodular (Q, s) canonical decomposition of N cameras (Table 4, 11(N − 1) + 11).");

  py::class_<CanonicalRelativeAffinePair>(
      m, "CanonicalRelativeAffinePair",
      "§7.1: P1 = first @ T, P2 = second @ T, second = [H_Π | e_N].")
      .def_readonly("first", &CanonicalRelativeAffinePair::first)
      .def_readonly("second", &CanonicalRelativeAffinePair::second)
      .def_readonly("T", &CanonicalRelativeAffinePair::T)
      .def_readonly("T_plane", &CanonicalRelativeAffinePair::T_plane)
      .def_readonly("H_plane", &CanonicalRelativeAffinePair::H_plane)
      .def_readonly("e_N", &CanonicalRelativeAffinePair::e_N);
  m.def(
      "canonical_relative_affine",
      [](const Array& P1, const Array& P2, const Array& plane) {
        return CanonicalRelativeAffine(ToCamera(P1, "P1"), ToCamera(P2, "P2"),
                                       ToVec4(plane, "plane"));
      },
      "P1"_a, "P2"_a, "plane"_a,
      "Canonical decomposition relative to the plane π (seed 000 §7.1).");
  m.def(
      "cofactor_centre", [](const Array& P) { return CofactorCentre(ToCamera(P, "P")); }, "P"_a,
      "C_k = (−1)^k det(P without column k): P C = 0, C₃ = −det M (Hartley's chirality).");
  py::class_<ChiralitySigns>(m, "ChiralitySigns",
                             "Signs σ_i, τ_j with σ_i τ_j (P_i X_j)₃ > 0 for the observations.")
      .def_readonly("camera", &ChiralitySigns::camera)
      .def_readonly("point", &ChiralitySigns::point, "0 for a point without observations")
      .def_readonly("consistent", &ChiralitySigns::consistent,
                    "share of the observations in front after the signs");
  m.def(
      "chirality_signs",
      [](const py::object& cameras, const Array& points, const Array& camera_idx,
         const Array& point_idx, const Array& xy) {
        return SolveChiralitySigns(ToCameras(cameras, "cameras"), ToPoints3D(points, "points"),
                                   ToObservations(camera_idx, point_idx, xy));
      },
      "cameras"_a, "points"_a, "camera_idx"_a, "point_idx"_a, "xy"_a,
      "Chirality-consistent signs of a projective reconstruction (breadth-first, then majority).");
  py::class_<QuasiAffineCheck>(m, "QuasiAffineCheck",
                               "Hartley's quasi-affine test of a plane at infinity.")
      .def_readonly("points", &QuasiAffineCheck::points,
                    "points counted (observed, no inconsistent observation)")
      .def_readonly("point_violations", &QuasiAffineCheck::point_violations)
      .def_readonly("camera_violations", &QuasiAffineCheck::camera_violations)
      .def_readonly("orientation", &QuasiAffineCheck::orientation)
      .def_readonly("consistent", &QuasiAffineCheck::consistent)
      .def_property_readonly("quasi_affine", &QuasiAffineCheck::quasi_affine)
      .def_property_readonly("point_violation_share", &QuasiAffineCheck::point_violation_share);
  m.def(
      "check_quasi_affine",
      [](const py::object& cameras, const Array& points, const Array& camera_idx,
         const Array& point_idx, const Array& xy, const Array& plane) {
        return CheckQuasiAffine(ToCameras(cameras, "cameras"), ToPoints3D(points, "points"),
                                ToObservations(camera_idx, point_idx, xy), ToVec4(plane, "plane"));
      },
      "cameras"_a, "points"_a, "camera_idx"_a, "point_idx"_a, "xy"_a, "plane"_a,
      "Whether `plane` can be the plane at infinity of a frame with every observed point in front "
      "of its cameras (Hartley's chirality inequalities); the points and centres beyond it.");
}

}  // namespace stratview::python
