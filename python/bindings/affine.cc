// Bindings for core/stratview/affine: infinity homography, r∞, normalised quantities, (Q, s).
#include "common.h"
#include "stratview/affine/infinity_homography.h"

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
  m.def("infinity_homography_from_plane_vector",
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

  py::class_<UnimodularPair>(m, "UnimodularPair",
                             "(Q, s): P1 = kappa1 [I | 0] U, P2 = kappa2 [Q | s] U, det U[:3,:3] = 1.")
      .def_readonly("Q", &UnimodularPair::Q)
      .def_readonly("s", &UnimodularPair::s)
      .def_readonly("U", &UnimodularPair::U)
      .def_readonly("kappa1", &UnimodularPair::kappa1)
      .def_readonly("kappa2", &UnimodularPair::kappa2);
  m.def("unimodular",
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
  m.def("affine_plane_vector",
        [](const Array& P1, const Array& P2, const Array& plane) {
          return AffinePlaneVector(ToCamera(P1, "P1"), ToCamera(P2, "P2"), ToVec4(plane, "plane"));
        },
        "P1"_a, "P2"_a, "plane"_a, "ν_Π with H_Π = H∞ + e2 ν_Πᵀ (seed 000 eq. 55); plane πᵀX = 0.");
  m.def("plane_homography_from_projections",
        [](const Array& P1, const Array& P2, const Array& plane) {
          return PlaneHomographyFromProjections(ToCamera(P1, "P1"), ToCamera(P2, "P2"),
                                                ToVec4(plane, "plane"));
        },
        "P1"_a, "P2"_a, "plane"_a, "H_Π with x2 ∼ H_Π x1 for points of the plane πᵀX = 0.");
}

}  // namespace stratview::python
