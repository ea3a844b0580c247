// Conversions between numpy arrays and stratview's fixed-size Eigen types with clear errors:
// a wrong shape raises ValueError naming the argument (std::invalid_argument), never a crash.
#pragma once

#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Eigen/Core>
#include <cmath>
#include <string>

#include "stratview/base/check.h"
#include "stratview/base/types.h"
#include "stratview/projective/bundle_adjustment.h"

namespace stratview::python {

namespace py = pybind11;
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

inline std::string ShapeString(const Array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) {
    s += std::to_string(a.shape(i));
    if (i + 1 < a.ndim() || a.ndim() == 1) s += a.ndim() == 1 ? "," : ", ";
  }
  return s + ")";
}

// A (R, C) array (or, for C == 1, an (R,) array) as a fixed-size Eigen matrix.
template <int R, int C>
Eigen::Matrix<double, R, C> ToFixed(const Array& a, const char* name) {
  const bool ok = (a.ndim() == 2 && a.shape(0) == R && a.shape(1) == C) ||
                  (C == 1 && a.ndim() == 1 && a.shape(0) == R);
  STRATVIEW_CHECK(ok, name << " must have shape (" << R << (C == 1 ? "," : ", ")
                           << (C == 1 ? "" : std::to_string(C)) << "), got " << ShapeString(a));
  Eigen::Matrix<double, R, C> m;
  const double* d = a.data();
  for (int i = 0; i < R; ++i)
    for (int j = 0; j < C; ++j) m(i, j) = d[i * C + j];
  return m;
}

inline Matrix3x4d ToCamera(const Array& a, const char* name) { return ToFixed<3, 4>(a, name); }
inline Eigen::Matrix3d ToMat3(const Array& a, const char* name) { return ToFixed<3, 3>(a, name); }
inline Eigen::Vector3d ToVec3(const Array& a, const char* name) { return ToFixed<3, 1>(a, name); }
inline Eigen::Vector4d ToVec4(const Array& a, const char* name) { return ToFixed<4, 1>(a, name); }

// (N, 2) pixel coordinates or (N, 3) homogeneous points → homogeneous 3-vectors.
inline Vector3dList ToPoints2D(const Array& a, const char* name) {
  STRATVIEW_CHECK(a.ndim() == 2 && (a.shape(1) == 2 || a.shape(1) == 3),
                  name << " must have shape (N, 2) or (N, 3), got " << ShapeString(a));
  const py::ssize_t n = a.shape(0), c = a.shape(1);
  Vector3dList out(static_cast<size_t>(n));
  const double* d = a.data();
  for (py::ssize_t i = 0; i < n; ++i) {
    out[i] = Eigen::Vector3d(d[i * c], d[i * c + 1], c == 3 ? d[i * c + 2] : 1.0);
  }
  return out;
}

// A sequence of 3×4 arrays, or a (V, 3, 4) array.
inline Matrix34dList ToCameras(const py::object& seq, const char* name) {
  Matrix34dList out;
  if (py::isinstance<py::array>(seq)) {
    Array a = Array::ensure(seq);
    STRATVIEW_CHECK(a && a.ndim() == 3 && a.shape(1) == 3 && a.shape(2) == 4,
                    name << " must be a sequence of (3, 4) arrays or a (V, 3, 4) array");
    for (py::ssize_t v = 0; v < a.shape(0); ++v) {
      Matrix3x4d P;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 4; ++j) P(i, j) = a.at(v, i, j);
      out.push_back(P);
    }
    return out;
  }
  STRATVIEW_CHECK(py::isinstance<py::sequence>(seq),
                  name << " must be a sequence of (3, 4) arrays");
  for (const py::handle h : seq) out.push_back(ToCamera(Array::ensure(h), name));
  return out;
}

// (N, 3) Euclidean or (N, 4) homogeneous points; `allowed_cols` is 3, 4, or 0 for either.
inline Vector4dList ToPoints3D(const Array& X, const char* name, int allowed_cols = 0) {
  const bool ok = X.ndim() == 2 && (allowed_cols == 0 ? (X.shape(1) == 3 || X.shape(1) == 4)
                                                      : X.shape(1) == allowed_cols);
  STRATVIEW_CHECK(
      ok, name << " must have shape (N, "
               << (allowed_cols == 0 ? std::string("3) or (N, 4") : std::to_string(allowed_cols))
               << "), got " << ShapeString(X));
  Vector4dList out;
  for (py::ssize_t i = 0; i < X.shape(0); ++i)
    out.emplace_back(X.at(i, 0), X.at(i, 1), X.at(i, 2), X.shape(1) == 4 ? X.at(i, 3) : 1.0);
  return out;
}

// Observations from parallel arrays camera_idx (M,), point_idx (M,), xy (M, 2).
inline std::vector<Observation> ToObservations(const Array& camera_idx, const Array& point_idx,
                                               const Array& xy) {
  STRATVIEW_CHECK(xy.ndim() == 2 && xy.shape(1) == 2,
                  "xy must have shape (M, 2), got " << ShapeString(xy));
  STRATVIEW_CHECK(camera_idx.ndim() == 1 && point_idx.ndim() == 1 &&
                      camera_idx.shape(0) == xy.shape(0) && point_idx.shape(0) == xy.shape(0),
                  "camera_idx, point_idx and xy must have the same length");
  std::vector<Observation> obs;
  for (py::ssize_t i = 0; i < xy.shape(0); ++i) {
    const double c = camera_idx.at(i), p = point_idx.at(i);
    STRATVIEW_CHECK(
        std::isfinite(c) && std::isfinite(p) && c == std::floor(c) && p == std::floor(p),
        "camera_idx and point_idx must hold integers");
    obs.push_back(
        {static_cast<int>(c), static_cast<int>(p), Eigen::Vector2d(xy.at(i, 0), xy.at(i, 1))});
  }
  return obs;
}

// A list of fixed-size vectors as an (N, dim) array.
template <int Dim>
Eigen::MatrixXd ToRows(const std::vector<Eigen::Matrix<double, Dim, 1>>& X) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(X.size()), Dim);
  for (size_t i = 0; i < X.size(); ++i) m.row(static_cast<Eigen::Index>(i)) = X[i].transpose();
  return m;
}

void BindBase(py::module_& m);
void BindCamera(py::module_& m);
void BindProjective(py::module_& m);
void BindAffine(py::module_& m);
void BindMetric(py::module_& m);
void BindSelfCalibration(py::module_& m);
void BindIo(py::module_& m);
void BindInvariants(py::module_& m);
void BindRecognition(py::module_& m);

}  // namespace stratview::python
