// stratview._core: one Bind* function per core area (python/bindings/<area>.cc).
#include "common.h"

PYBIND11_MODULE(_core, m) {
  m.doc() =
      "stratview: stratified (projective → affine → metric) multi-view geometry.\n\n"
      "Conventions: cameras are 3×4 arrays P = [P | p] with x ∼ P X; x2ᵀ F x1 = 0; e1, e2 are the\n"
      "epipoles in images 1 and 2 (F e1 = 0, Fᵀ e2 = 0); the canonical first camera is [I | 0].\n"
      "Equation numbers refer to Luong & Viéville 1996 (seed 000) and Hartley 1994 (seed 001).\n"
      "Bad input raises ValueError naming the problem.";
  m.attr("__version__") = "0.1.0";
  stratview::python::BindBase(m);
  stratview::python::BindCamera(m);
  stratview::python::BindProjective(m);
  stratview::python::BindAffine(m);
  stratview::python::BindMetric(m);
  stratview::python::BindSelfCalibration(m);
  stratview::python::BindIo(m);
  stratview::python::BindInvariants(m);
  stratview::python::BindRecognition(m);
}
