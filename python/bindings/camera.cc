// Bindings for core/stratview/camera (seed 000 §2.2, eq. 2–7; seed 001 §2).
#include "stratview/camera/camera.h"

#include "common.h"

namespace stratview::python {

void BindCamera(py::module_& m) {
  using namespace pybind11::literals;
  py::class_<CameraDecomposition>(m, "CameraDecomposition",
                                  "P = scale · A [R | T] (seed 000 eq. 6); center = −Rᵀ T.")
      .def_readonly("A", &CameraDecomposition::A, "intrinsics, upper triangular, A[2,2] = 1")
      .def_readonly("R", &CameraDecomposition::R, "world → camera rotation R_w")
      .def_readonly("T", &CameraDecomposition::T, "world → camera translation T_w")
      .def_readonly("scale", &CameraDecomposition::scale, "λ_w (sign of det P)")
      .def_readonly("center", &CameraDecomposition::center, "optical centre (3-vector)")
      .def("__repr__", [](const CameraDecomposition& d) {
        return "CameraDecomposition(f=(" + std::to_string(d.A(0, 0)) + ", " +
               std::to_string(d.A(1, 1)) + "), scale=" + std::to_string(d.scale) + ")";
      });

  m.def(
      "decompose_camera", [](const Array& P) { return DecomposeCamera(ToCamera(P, "P")); }, "P"_a,
      "Unique decomposition P = scale · A [R | T] (seed 000 eq. 6) with A upper triangular, "
      "positive diagonal, A[2,2] = 1 and R a rotation. Raises ValueError for a centre at "
      "infinity, rank < 3 or NaN/Inf.");
  m.def(
      "compose_camera",
      [](const Array& A, const Array& R, const Array& T, double scale) {
        return ComposeCamera(ToMat3(A, "A"), ToMat3(R, "R"), ToVec3(T, "T"), scale);
      },
      "A"_a, "R"_a, "T"_a, "scale"_a = 1.0, "scale · A [R | T].");
  m.def(
      "optical_center", [](const Array& P) { return OpticalCenter(ToCamera(P, "P")); }, "P"_a,
      "C = [−P⁻¹p; 1] (seed 000 eq. 4); ValueError if the centre is at infinity.");
  m.def(
      "optical_center_homogeneous",
      [](const Array& P) { return OpticalCenterHomogeneous(ToCamera(P, "P")); }, "P"_a,
      "Unit-norm kernel of P (defined for centres at infinity too).");
  m.def(
      "is_finite_camera",
      [](const Array& P, double tol) { return IsFiniteCamera(ToCamera(P, "P"), tol); }, "P"_a,
      "tol"_a = kFiniteCameraTolerance, "|det P| / ‖P‖³ > tol (finite optical centre).");
  m.def(
      "finite_camera_defect",
      [](const Array& P, const std::string& name) {
        return FiniteCameraDefect(ToCamera(P, "P"), name.c_str());
      },
      "P"_a, "name"_a = "P",
      "Why P is not a finite camera (NaN/Inf, zero, rank < 3, centre at infinity), or '' if it "
      "is one: what decompose_camera would raise for, without raising.");
  m.def(
      "kruppa_from_intrinsics", [](const Array& A) { return KruppaFromIntrinsics(ToMat3(A, "A")); },
      "A"_a, "Kruppa matrix K = A Aᵀ (seed 000 eq. 7).");
  m.def(
      "intrinsics_from_kruppa", [](const Array& K) { return IntrinsicsFromKruppa(ToMat3(K, "K")); },
      "K"_a,
      "The upper-triangular A (A[2,2] = 1) with K ∼ A Aᵀ; ValueError unless K is symmetric "
      "positive definite.");
  m.def(
      "image_of_absolute_conic",
      [](const Array& A) { return ImageOfAbsoluteConic(ToMat3(A, "A")); }, "A"_a,
      "B = A⁻ᵀ A⁻¹ = K⁻¹ (the seed's OCR prints A⁻¹A⁻ᵀ).");

  py::class_<CameraClassOptions>(m, "CameraClassOptions", "Tolerances of classify_camera.")
      .def(py::init<>())
      .def_readwrite("finite_tol", &CameraClassOptions::finite_tol)
      .def_readwrite("skew_tol", &CameraClassOptions::skew_tol)
      .def_readwrite("aspect_tol", &CameraClassOptions::aspect_tol)
      .def_readwrite("calibrated_tol", &CameraClassOptions::calibrated_tol);
  m.def(
      "classify_camera",
      [](const Array& P, const CameraClassOptions& o) {
        return CameraClassName(ClassifyCamera(ToCamera(P, "P"), o));
      },
      "P"_a, py::arg_v("options", CameraClassOptions(), "CameraClassOptions()"),
      "Most specific class of seed 001 §2: 'general_projective', 'finite', 'zero_skew', "
      "'pinhole' or 'calibrated'.");
}

}  // namespace stratview::python
