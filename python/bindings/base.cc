// Bindings for core/stratview/base: homogeneous helpers and the seeded random generator.
#include "common.h"
#include "stratview/base/homogeneous.h"
#include "stratview/base/random.h"

namespace stratview::python {

void BindBase(py::module_& m) {
  using namespace pybind11::literals;
  m.def(
      "skew", [](const Array& v) { return Skew(ToVec3(v, "v")); }, "v"_a,
      "[v]ₓ, the matrix with [v]ₓ x = v × x.");
  m.def(
      "relative_error_up_to_scale",
      [](const Array& a, const Array& b) {
        STRATVIEW_CHECK(a.ndim() == b.ndim() && a.size() == b.size() && a.size() > 0,
                        "a and b must have the same non-empty shape");
        Eigen::Map<const Eigen::VectorXd> va(a.data(), a.size()), vb(b.data(), b.size());
        return RelativeErrorUpToScale(va, vb);
      },
      "a"_a, "b"_a, "min over s of ‖a − s b‖ / ‖a‖ (0 when a ∼ b, sign included).");
  m.def(
      "transform_camera",
      [](const Array& P, const Array& H) {
        return TransformCamera(ToCamera(P, "P"), ToFixed<4, 4>(H, "H"));
      },
      "P"_a, "H"_a, "P H⁻¹: the camera after the space homography X ↦ H X (images unchanged).");
  m.def(
      "transform_point",
      [](const Array& X, const Array& H) {
        return TransformPoint(ToVec4(X, "X"), ToFixed<4, 4>(H, "H"));
      },
      "X"_a, "H"_a, "H X for a homogeneous 4-vector X.");

  py::class_<Random>(m, "Random",
                     "Seeded random geometry (std::mt19937_64): cameras λ A [R | T] looking at the "
                     "origin from 4–8 units, intrinsics, rotations, space homographies.")
      .def(py::init<std::uint64_t>(), "seed"_a)
      .def("camera", &Random::Camera, "A random finite camera (3×4) with random intrinsics.")
      .def(
          "camera_with_intrinsics",
          [](Random& r, const Array& A) { return r.CameraWithIntrinsics(ToMat3(A, "A")); }, "A"_a)
      .def("intrinsics", &Random::Intrinsics, "Random upper-triangular A with A[2,2] = 1.")
      .def("rotation", &Random::Rotation, "A uniformly distributed rotation.")
      .def("space_homography", &Random::SpaceHomography, "A well-conditioned random 4×4 H.")
      .def("space_affinity", &Random::SpaceAffinity, "A random affine 4×4 [M V; 0 μ].")
      .def("point_near_origin", &Random::PointNearOrigin, "A point of [-1, 1]³, homogeneous.");
}

}  // namespace stratview::python
