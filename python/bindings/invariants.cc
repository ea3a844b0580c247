// Bindings for core/stratview/invariants (seed 001 §3, §6, §7, §9–§13). Every invariant function
// takes optional `sigma` (standard deviation of each measured coordinate) or `cov` (full
// covariance of the flattened inputs, in the order of the arguments); with either it returns
// (value, covariance) — first-order propagation (uncertainty.h).
#include <pybind11/complex.h>

#include <complex>
#include <functional>

#include "common.h"
#include "stratview/base/homogeneous.h"
#include "stratview/invariants/plane.h"
#include "stratview/invariants/primitives.h"
#include "stratview/invariants/space.h"
#include "stratview/invariants/stratified.h"
#include "stratview/invariants/transfer.h"
#include "stratview/invariants/two_view_invariants.h"
#include "stratview/invariants/uncertainty.h"
#include "stratview/projective/two_view.h"

namespace stratview::python {

namespace {

using Vec = Eigen::VectorXd;

// The flattened input and, per entry, whether `sigma` applies to it (measured coordinates) or
// not (e.g. an F or a conic taken as exact unless `cov` says otherwise).
struct Flat {
  Vec x;
  std::vector<bool> measured;
  void Add(const Array& a, bool is_measured) {
    const Eigen::Index n0 = x.size();
    x.conservativeResize(n0 + a.size());
    for (py::ssize_t i = 0; i < a.size(); ++i) x(n0 + i) = a.data()[i];
    measured.insert(measured.end(), static_cast<size_t>(a.size()), is_measured);
  }
  Array Slice(const Vec& v, size_t& at, const std::vector<py::ssize_t>& shape) const {
    py::ssize_t n = 1;
    for (auto s : shape) n *= s;
    Array a(shape);
    for (py::ssize_t i = 0; i < n; ++i) a.mutable_data()[i] = v(static_cast<Eigen::Index>(at + i));
    at += static_cast<size_t>(n);
    return a;
  }
};

std::vector<py::ssize_t> Shape(const Array& a) {
  return std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim());
}

// Evaluates f on the flat input; with sigma or cov, returns (value, covariance) as well.
py::object WithUncertainty(const FlatFunction& f, const Flat& in, const py::object& sigma,
                           const py::object& cov, bool scalar) {
  auto value = [&](const Vec& v) -> py::object {
    if (scalar) return py::float_(v(0));
    return py::cast(Eigen::VectorXd(v));
  };
  if (sigma.is_none() && cov.is_none()) return value(f(in.x));
  STRATVIEW_CHECK(sigma.is_none() || cov.is_none(), "give sigma or cov, not both");
  Eigen::MatrixXd C;
  const Eigen::Index n = in.x.size();
  if (!sigma.is_none()) {
    const double s = sigma.cast<double>();
    C = Eigen::MatrixXd::Zero(n, n);
    const Eigen::MatrixXd I = IsotropicCovariance(static_cast<int>(n), s);
    for (Eigen::Index i = 0; i < n; ++i)
      if (in.measured[static_cast<size_t>(i)]) C(i, i) = I(i, i);
  } else {
    const Array a = Array::ensure(cov);
    STRATVIEW_CHECK(a && a.ndim() == 2 && a.shape(0) == n && a.shape(1) == n,
                    "cov must have shape (" << n << ", " << n << ") (the flattened inputs)");
    C = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        a.data(), n, n);
  }
  const Uncertain u = PropagateCovariance(f, in.x, C);
  if (scalar) return py::make_tuple(u.value(0), u.covariance(0, 0));
  return py::make_tuple(Eigen::VectorXd(u.value), u.covariance);
}

// f of the given arrays — each measured (sigma applies) or exact unless cov says otherwise —
// evaluated on their (perturbed) flattened entries, reshaped as given; with sigma or cov,
// returns (value, covariance) as well (cov over the arrays' entries in order).
template <typename F>
py::object Propagated(const std::vector<std::pair<Array, bool>>& inputs, F&& f,
                      const py::object& sigma, const py::object& cov, bool scalar) {
  Flat in;
  std::vector<std::vector<py::ssize_t>> shapes;
  for (const auto& [a, measured] : inputs) in.Add(a, measured), shapes.push_back(Shape(a));
  return WithUncertainty(
      [&](const Vec& v) {
        size_t at = 0;
        std::vector<Array> parts;
        for (const auto& sh : shapes) parts.push_back(in.Slice(v, at, sh));
        return Vec(f(parts));
      },
      in, sigma, cov, scalar);
}

Vector3dList Points2D(const Array& a, const char* name, py::ssize_t n) {
  STRATVIEW_CHECK(a.ndim() == 2 && a.shape(0) == n,
                  name << " must have " << n << " rows, got " << ShapeString(a));
  return ToPoints2D(a, name);
}

Vector3dList Lines2D(const Array& a, const char* name, py::ssize_t n) {
  STRATVIEW_CHECK(a.ndim() == 2 && a.shape(0) == n && (a.shape(1) == 3 || a.shape(1) == 4),
                  name << " must have shape (" << n << ", 3) (homogeneous lines) or (" << n
                       << ", 4) (segments x0 y0 x1 y1), got " << ShapeString(a));
  Vector3dList out;
  for (py::ssize_t i = 0; i < n; ++i) {
    if (a.shape(1) == 3) {
      out.emplace_back(a.at(i, 0), a.at(i, 1), a.at(i, 2));
    } else {
      out.push_back(Eigen::Vector3d(a.at(i, 0), a.at(i, 1), 1.0)
                        .cross(Eigen::Vector3d(a.at(i, 2), a.at(i, 3), 1.0)));
    }
  }
  return out;
}

// One line: (3,) homogeneous or (4,) segment x0 y0 x1 y1.
Eigen::Vector3d Line2D(const Array& a, const char* name) {
  STRATVIEW_CHECK(a.ndim() == 1 && (a.shape(0) == 3 || a.shape(0) == 4),
                  name << " must be a (3,) line or a (4,) segment, got " << ShapeString(a));
  if (a.shape(0) == 3) return Eigen::Vector3d(a.at(0), a.at(1), a.at(2));
  return Eigen::Vector3d(a.at(0), a.at(1), 1.0).cross(Eigen::Vector3d(a.at(2), a.at(3), 1.0));
}

// (4, 2, 3|4) array (each line as two points, or two planes) → SpaceLines.
std::vector<SpaceLine> SpaceLines(const Array& a, const char* name) {
  STRATVIEW_CHECK(
      a.ndim() == 3 && a.shape(0) == 4 && a.shape(1) == 2 && (a.shape(2) == 3 || a.shape(2) == 4),
      name
          << " must have shape (4, 2, 3) or (4, 2, 4) (each line as two points or two planes), got "
          << ShapeString(a));
  std::vector<SpaceLine> L;
  for (py::ssize_t i = 0; i < 4; ++i) {
    auto v = [&](py::ssize_t k) {
      return Eigen::Vector4d(a.at(i, k, 0), a.at(i, k, 1), a.at(i, k, 2),
                             a.shape(2) == 4 ? a.at(i, k, 3) : 1.0);
    };
    L.push_back({v(0), v(1)});
  }
  return L;
}

// F for a perturbed evaluation: unchanged entries give F itself; a perturbed F is projected back
// to rank 2 on its equilibrated form (pixel-unit F's span many orders of magnitude), so F's own
// uncertainty (given through cov) enters through the rank-2 projection.
Eigen::Matrix3d RankTwoIfPerturbed(const Eigen::Matrix3d& Fv, const Eigen::Matrix3d& F0) {
  if (Fv == F0) return F0;
  const auto e = EquilibrateFixed<3, 3>(Fv);
  return e.row_scale.cwiseInverse().asDiagonal() * EnforceRank2(e.m) *
         e.col_scale.cwiseInverse().asDiagonal();
}

LineRepresentation Representation(const std::string& s) {
  if (s == "points") return LineRepresentation::points;
  if (s == "planes") return LineRepresentation::planes;
  STRATVIEW_CHECK(false, "representation must be 'points' or 'planes', got '" << s << "'");
  return LineRepresentation::points;
}

py::dict TransferDict(const std::vector<TransferPoint>& t) {
  Eigen::MatrixXd pts(static_cast<Eigen::Index>(t.size()), 2),
      hom(static_cast<Eigen::Index>(t.size()), 3);
  Eigen::VectorXd cond(static_cast<Eigen::Index>(t.size()));
  std::vector<bool> deg;
  std::vector<std::string> reason;
  for (size_t i = 0; i < t.size(); ++i) {
    const Eigen::Index r = static_cast<Eigen::Index>(i);
    hom.row(r) = t[i].x.transpose();
    const bool finite = std::abs(t[i].x(2)) > 1e-12 * t[i].x.norm();
    pts.row(r) = finite ? Eigen::RowVector2d(t[i].x.hnormalized().transpose())
                        : Eigen::RowVector2d::Constant(std::numeric_limits<double>::quiet_NaN());
    cond(r) = t[i].conditioning;
    deg.push_back(t[i].degenerate || !finite);
    reason.push_back(!finite && t[i].reason.empty() ? "transferred point at infinity"
                                                    : t[i].reason);
  }
  py::dict d;
  d["points"] = pts;  // NaN only where the point is at infinity (flagged degenerate)
  d["homogeneous"] = hom;
  d["degenerate"] = deg;
  d["conditioning"] = cond;
  d["reason"] = reason;
  return d;
}

Structure MakeStructure(const Array& points, const std::string& known, const py::object& pi) {
  const Vector4dList X = ToPoints3D(points, "points");
  if (!pi.is_none()) {
    STRATVIEW_CHECK(StratumFromName(known) == Stratum::projective,
                    "plane_at_infinity is for a projective structure (known='projective')");
    return AffineStructure(X, ToVec4(Array::ensure(pi), "plane_at_infinity"));
  }
  return Structure{StratumFromName(known), X};
}

}  // namespace

void BindInvariants(py::module_& m) {
  using namespace pybind11::literals;
  const auto unc = "sigma"_a = py::none();
  const auto cov = "cov"_a = py::none();

  // ---- primitives and transformations (§3, Table 1)
  m.def("line_through", &LineThrough, "p"_a, "q"_a, "The line p × q through two points (§3.3).");
  m.def("meet", &Meet, "l"_a, "m"_a, "The point l × m where two lines meet (§3.3).");
  m.def(
      "transform_line",
      [](const Array& T, const Array& l) {
        return TransformLine2D(ToMat3(T, "T"), ToVec3(l, "l"));
      },
      "T"_a, "l"_a, "l′ = T⁻ᵀ l for the point map x′ = T x (§3.2).");
  m.def(
      "transform_conic",
      [](const Array& T, const Array& C) { return TransformConic(ToMat3(T, "T"), ToMat3(C, "C")); },
      "T"_a, "C"_a, "C′ = T⁻ᵀ C T⁻¹ (§3.4).");
  m.def(
      "dual_conic", [](const Array& C) { return DualConic(ToMat3(C, "C")); }, "C"_a,
      "adj(C) ∼ C⁻¹, the line conic.");
  m.def(
      "fit_conic", [](const Array& x) { return FitConic(ToPoints2D(x, "points")); }, "points"_a,
      "The conic through 5 points, or the least-squares conic of more (xᵀCx = 0).");
  m.def(
      "classify_transform",
      [](const Array& T, double tol, bool allow_reflection) {
        return StratumName(ClassifyTransform(ToMat3(T, "T"), tol, allow_reflection));
      },
      "T"_a, "tol"_a = 1e-9, "allow_reflection"_a = false,
      "'euclidean', 'similarity', 'affine' or 'projective': the least-specific group of Table 1 "
      "containing T.");
  m.def(
      "estimate_transform",
      [](const Array& x1, const Array& x2, const std::string& level) {
        return EstimateTransform2D(ToPoints2D(x1, "x1"), ToPoints2D(x2, "x2"),
                                   StratumFromName(level));
      },
      "x1"_a, "x2"_a, "level"_a = "projective",
      "The transformation of that level mapping x1 to x2 (least squares).");

  // ---- plane invariants (§7)
  m.def(
      "cross_ratio",
      [](const Array& p, const py::object& sigma, const py::object& c) {
        if (p.ndim() == 1) {
          STRATVIEW_CHECK(
              p.shape(0) == 4,
              "points must be 4 positions on a line, (4, 2) or (4, 3), got " << ShapeString(p));
        } else {
          Points2D(p, "points", 4);
        }
        return Propagated(
            {{p, true}},
            [](const std::vector<Array>& a) {
              const Array& x = a[0];
              if (x.ndim() == 1)
                return Vec::Constant(1, CrossRatio1D(x.at(0), x.at(1), x.at(2), x.at(3)));
              return Vec::Constant(1, CrossRatio(ToPoints2D(x, "points")));
            },
            sigma, c, true);
      },
      "points"_a, unc, cov,
      "Cross ratio (X3−X1)(X4−X2)/((X3−X2)(X4−X1)) of four collinear points (eq. 13): 4 positions, "
      "(4, 2) or (4, 3) points (noisy points are taken on their fitted line).");
  m.def(
      "cross_ratio_of_lines",
      [](const Array& l, const py::object& sigma, const py::object& c) {
        Lines2D(l, "lines", 4);
        return Propagated(
            {{l, true}},
            [](const std::vector<Array>& a) {
              return Vec::Constant(1, CrossRatioOfLines(Lines2D(a[0], "lines", 4)));
            },
            sigma, c, true);
      },
      "lines"_a, unc, cov,
      "Cross ratio of four concurrent lines ((4, 3) or segments (4, 4)), the dual of eq. (13).");
  m.def(
      "cross_ratio_j",
      [](const Array& p, const py::object& sigma, const py::object& c) {
        return Propagated(
            {{p, true}},
            [](const std::vector<Array>& x) {
              const Array& a = x[0];
              const double cr = a.ndim() == 1 ? CrossRatio1D(a.at(0), a.at(1), a.at(2), a.at(3))
                                              : CrossRatio(Points2D(a, "points", 4));
              return Vec::Constant(1, JInvariant(cr));
            },
            sigma, c, true);
      },
      "points"_a, unc, cov,
      "j(λ) = (λ²−λ+1)³/(λ²(λ−1)²) of the cross ratio: the same for every labelling of the four "
      "points.");
  m.def("j_invariant", &JInvariant, "cross_ratio"_a);
  auto five = [](bool lines) {
    return [lines](const Array& a, bool symmetric, const py::object& sigma, const py::object& c) {
      lines ? Lines2D(a, "lines", 5) : Points2D(a, "points", 5);
      return Propagated(
          {{a, true}},
          [&](const std::vector<Array>& x) {
            const Vector3dList e = lines ? Lines2D(x[0], "lines", 5) : Points2D(x[0], "points", 5);
            if (symmetric)
              return Vec(lines ? SymmetricFiveLineInvariants(e).j
                               : SymmetricFivePointInvariants(e).j);
            return Vec(lines ? FiveLineInvariants(e) : FivePointInvariants(e));
          },
          sigma, c, false);
    };
  };
  m.def("five_point_invariants", five(false), "points"_a, "symmetric"_a = false, unc, cov,
        "I1 = |431||521|/(|421||531|), I2 = |421||532|/(|432||521|) (eq. 14) of five points, no "
        "three "
        "collinear; symmetric=True: the five sorted pencil j-invariants (labelling-free).");
  m.def("five_line_invariants", five(true), "lines"_a, "symmetric"_a = false, unc, cov,
        "The dual of eq. (14) for five lines, no three concurrent ((5, 3) or segments (5, 4)).");
  m.def(
      "five_point_canonical_order",
      [](const Array& p) {
        const auto s = SymmetricFivePointInvariants(Points2D(p, "points", 5));
        return std::vector<int>(s.order.begin(), s.order.end());
      },
      "points"_a,
      "The labelling that sorts the pencil j-invariants (a canonical ordering of the five "
      "points).");
  auto conic_two = [](bool lines) {
    return [lines](const Array& C, const Array& a, const Array& b, const py::object& sigma,
                   const py::object& c) {
      ToMat3(C, "C");
      STRATVIEW_CHECK(
          a.ndim() == 1 && b.ndim() == 1 && (a.shape(0) == 2 || a.shape(0) == 3) &&
              a.shape(0) == b.shape(0),
          "the two " << (lines ? "lines" : "points") << " must be (2,) or (3,) vectors");
      return Propagated(
          {{C, false}, {a, true}, {b, true}},
          [lines](const std::vector<Array>& x) {
            const Eigen::Matrix3d Cr = ToMat3(x[0], "C");
            const Eigen::Matrix3d Cm =
                0.5 * (Cr + Cr.transpose());  // perturbations keep C symmetric
            auto vec = [](const Array& y) {
              return y.shape(0) == 2 ? Eigen::Vector3d(y.at(0), y.at(1), 1.0)
                                     : Eigen::Vector3d(y.at(0), y.at(1), y.at(2));
            };
            const Eigen::Vector3d p = vec(x[1]), q = vec(x[2]);
            return Vec::Constant(
                1, lines ? ConicLineInvariant(Cm, p, q) : ConicPointInvariant(Cm, p, q));
          },
          sigma, c, true);
    };
  };
  m.def("conic_point_invariant", conic_two(false), "C"_a, "x1"_a, "x2"_a, unc, cov,
        "(x1ᵀCx2)² / ((x1ᵀCx1)(x2ᵀCx2)) (eq. 15). sigma applies to the points; cov is over "
        "[C.ravel(), x1, x2].");
  m.def("conic_line_invariant", conic_two(true), "C"_a, "l1"_a, "l2"_a, unc, cov,
        "(l1ᵀC*l2)² / ((l1ᵀC*l1)(l2ᵀC*l2)) with C* = adj(C) (eq. 16).");
  m.def(
      "two_conic_invariants",
      [](const Array& C1, const Array& C2, bool symmetric, const py::object& sigma,
         const py::object& c) {
        ToMat3(C1, "C1");
        ToMat3(C2, "C2");
        return Propagated(
            {{C1, true}, {C2, true}},
            [&](const std::vector<Array>& x) {
              const Eigen::Matrix3d A = ToMat3(x[0], "C1"), B = ToMat3(x[1], "C2");
              Eigen::Vector2d I =
                  TwoConicInvariants(0.5 * (A + A.transpose()), 0.5 * (B + B.transpose()));
              if (symmetric && I(0) > I(1)) std::swap(I(0), I(1));
              return Vec(I);
            },
            sigma, c, false);
      },
      "C1"_a, "C2"_a, "symmetric"_a = false, unc, cov,
      "tr(C1⁻¹C2)(|C1|/|C2|)^{1/3} and tr(C2⁻¹C1)(|C2|/|C1|)^{1/3} (§7.4); symmetric=True sorts "
      "them. "
      "sigma applies to the conic entries.");

  // ---- space invariants (§9–§11)
  m.def(
      "six_point_invariants",
      [](const Array& X, const std::string& form, const py::object& sigma, const py::object& c) {
        ToPoints3D(X, "X");
        STRATVIEW_CHECK(X.shape(0) == 6, "X must have 6 rows, got " << ShapeString(X));
        STRATVIEW_CHECK(
            form == "eq24" || form == "eq17" || form == "canonical" || form == "symmetric",
            "form must be 'eq24', 'eq17', 'canonical' or 'symmetric', got '" << form << "'");
        return Propagated(
            {{X, true}},
            [&](const std::vector<Array>& x) {
              const Vector4dList P = ToPoints3D(x[0], "X");
              if (form == "eq17") return Vec(Vec::Constant(1, SixPointInvariantEq17(P)));
              if (form == "canonical") return Vec(SixPointCanonicalFrameInvariants(P));
              if (form == "symmetric") return Vec(SymmetricSixPointInvariants(P));
              return Vec(SixPointInvariants(P));
            },
            sigma, c, false);
      },
      "X"_a, "form"_a = "eq24", unc, cov,
      "Six points in space (6×3 or 6×4), general position. form='eq24': I(1;2,3|4;5,6), "
      "I(2;1,3|5;4,6), "
      "I(3;1,2|6;4,5) with I(a;b,c|d;e,f) = [abde][acdf]/([abdf][acde]) (eq. 24; the values eq. 25 "
      "gives from two views); 'eq17': [1234][1256]/([1235][1246]); 'canonical': §10.1 coordinates "
      "of x6 in the frame of x1..x5; 'symmetric': the 15 sorted pencil j-invariants "
      "(labelling-free).");
  py::class_<FourLineResult>(m, "FourLineResult", "Eq. (22) and the §11.3 configuration.")
      .def_readonly("invariant", &FourLineResult::invariant)
      .def_property_readonly(
          "configuration",
          [](const FourLineResult& r) { return FourLineConfigurationName(r.configuration); })
      .def_readonly("degenerate", &FourLineResult::degenerate)
      .def_readonly("description", &FourLineResult::description)
      .def_readonly("meet", &FourLineResult::meet)
      .def("__repr__",
           [](const FourLineResult& r) { return "<FourLineResult " + r.description + ">"; });
  m.def(
      "four_line_invariants",
      [](const Array& L, const std::string& representation, const py::object& sigma,
         const py::object& c) -> py::object {
        const LineRepresentation rep = Representation(representation);
        const FourLineResult r = FourLineInvariants(SpaceLines(L, "L"), rep);
        if (sigma.is_none() && c.is_none()) return py::cast(r);
        STRATVIEW_CHECK(!r.degenerate, "degenerate four-line configuration: " << r.description);
        return Propagated(
            {{L, true}},
            [&](const std::vector<Array>& x) {
              const FourLineResult q = FourLineInvariants(SpaceLines(x[0], "L"), rep);
              STRATVIEW_CHECK(!q.degenerate,
                              "degenerate four-line configuration: " << q.description);
              // Fix the sign relative to the unperturbed value (the homogeneous vector is defined
              // up to sign).
              return Vec(q.invariant.dot(r.invariant) < 0 ? Eigen::Vector3d(-q.invariant)
                                                          : q.invariant);
            },
            sigma, c, false);
      },
      "L"_a, "representation"_a = "points", unc, cov,
      "Four lines in space, (4, 2, 3|4): each as two points (or two planes, "
      "representation='planes'). "
      "Returns a FourLineResult: the unit homogeneous vector (|λ1λ2||λ3λ4|, |λ1λ3||λ2λ4|, "
      "|λ1λ4||λ2λ3|) "
      "(eq. 22) and the named §11.3 configuration; with sigma/cov: (invariant, covariance).");
  m.def(
      "four_line_transversals",
      [](const Array& L, const std::string& representation) {
        const Transversals t =
            FourLineTransversals(SpaceLines(L, "L"), Representation(representation));
        py::dict d;
        d["cross_ratios"] =
            std::vector<std::complex<double>>(t.cross_ratio.begin(), t.cross_ratio.end());
        d["real"] = t.real;
        std::vector<Eigen::Matrix<std::complex<double>, 4, 1>> a(t.line_point_a.begin(),
                                                                 t.line_point_a.end()),
            b(t.line_point_b.begin(), t.line_point_b.end());
        d["points_a"] = a;
        d["points_b"] = b;
        return d;
      },
      "L"_a, "representation"_a = "points",
      "§11.4: the two transversals meeting all four lines (real or complex) and the cross ratio of "
      "the four intersections on each.");
  m.def(
      "butterfly_invariant",
      [](const Array& x, const py::object& sigma, const py::object& c) {
        Points2D(x, "x", 6);
        return Propagated(
            {{x, true}},
            [](const std::vector<Array>& a) {
              return Vec::Constant(1, ButterflyInvariant(Points2D(a[0], "x", 6)));
            },
            sigma, c, true);
      },
      "x"_a, unc, cov,
      "§9.1 from one image: x1, x2 on the hinge, x3, x4 on one wing, x5, x6 on the other (6×2 or "
      "6×3).");
  m.def(
      "butterfly_invariant_3d",
      [](const Array& X) { return ButterflyInvariant3D(ToPoints3D(X, "X")); }, "X"_a,
      "§9.1 in space (6×3 or 6×4; the two wings must be planar).");
  m.def(
      "canonical_frame", [](const Array& X) { return CanonicalFrame(ToPoints3D(X, "X")); }, "X"_a,
      "§10.1: the 4×4 H with H x1..x4 = e1..e4 and H x5 ∼ (1, 1, 1, 1).");

  // ---- two views (§11.1, §12, §13)
  m.def(
      "line_from_two_views",
      [](const Array& P1, const Array& l1, const Array& P2, const Array& l2) {
        const SpaceLine L = LineFromTwoViews(ToCamera(P1, "P1"), ToVec3(l1, "l1"),
                                             ToCamera(P2, "P2"), ToVec3(l2, "l2"));
        Eigen::Matrix<double, 2, 4> out;
        out << L.a.transpose(), L.b.transpose();
        return out;
      },
      "P1"_a, "l1"_a, "P2"_a, "l2"_a,
      "Lemma 11.10: the planes P1ᵀl1 and P2ᵀl2 (a (2, 4) array) meeting in the line.");
  m.def(
      "four_line_invariants_two_view",
      [](const Array& F, const Array& l1, const Array& l2, const py::object& sigma,
         const py::object& c) {
        ToMat3(F, "F");
        Lines2D(l1, "lines1", 4);
        Lines2D(l2, "lines2", 4);
        const Eigen::Vector3d ref = FourLineInvariantsTwoView(
            ToMat3(F, "F"), Lines2D(l1, "lines1", 4), Lines2D(l2, "lines2", 4));
        return Propagated(
            {{F, false}, {l1, true}, {l2, true}},
            [&](const std::vector<Array>& x) {
              const Eigen::Matrix3d Fm = RankTwoIfPerturbed(ToMat3(x[0], "F"), ToMat3(F, "F"));
              const Eigen::Vector3d q = FourLineInvariantsTwoView(Fm, Lines2D(x[1], "lines1", 4),
                                                                  Lines2D(x[2], "lines2", 4));
              return Vec(q.dot(ref) < 0 ? Eigen::Vector3d(-q) : q);
            },
            sigma, c, false);
      },
      "F"_a, "lines1"_a, "lines2"_a, unc, cov,
      "Eq. (22) from two views by Carlsson's eq. (23), no reconstruction: lines (4, 3) or segments "
      "(4, 4) per view (x2ᵀ F x1 = 0). sigma applies to the line/segment entries; cov is over "
      "[F.ravel(), lines1.ravel(), lines2.ravel()].");
  m.def(
      "six_point_invariants_two_view",
      [](const Array& F, const Array& x1, const Array& x2, const py::object& sigma,
         const py::object& c) {
        ToMat3(F, "F");
        Points2D(x1, "x1", 6);
        Points2D(x2, "x2", 6);
        return Propagated(
            {{F, false}, {x1, true}, {x2, true}},
            [&](const std::vector<Array>& x) {
              const Eigen::Matrix3d Fm = RankTwoIfPerturbed(ToMat3(x[0], "F"), ToMat3(F, "F"));
              return Vec(
                  SixPointInvariantsTwoView(Fm, Points2D(x[1], "x1", 6), Points2D(x[2], "x2", 6)));
            },
            sigma, c, false);
      },
      "F"_a, "x1"_a, "x2"_a, unc, cov,
      "Eq. (25) and two relabellings: the six_point_invariants (form 'eq24') of the space points, "
      "from their images in two views and F.");
  m.def(
      "coplanarity_test",
      [](const Array& F, const Array& x1, const Array& x2, double tol) {
        const CoplanarityResult r =
            CoplanarityTest(ToMat3(F, "F"), Points2D(x1, "x1", 4), Points2D(x2, "x2", 4), tol);
        py::dict d;
        d["coplanar"] = r.coplanar;
        d["transfer_error"] = r.transfer_error;
        d["H"] = r.H;
        return d;
      },
      "F"_a, "x1"_a, "x2"_a, "tolerance_px"_a = 1.0,
      "Prop. 12.11: are the four space points coplanar? (the homography u1,u2,u3,e1 → "
      "u′1,u′2,u′3,e2 "
      "must take u4 to u′4; transfer_error in pixels).");
  m.def(
      "line_plane_intersection_two_view",
      [](const Array& F, const Array& x1, const Array& x2, const Array& l1, const Array& l2) {
        return LinePlaneIntersectionTwoView(ToMat3(F, "F"), Points2D(x1, "x1", 3),
                                            Points2D(x2, "x2", 3), Line2D(l1, "l1"),
                                            Line2D(l2, "l2"));
      },
      "F"_a, "x1"_a, "x2"_a, "l1"_a, "l2"_a,
      "§12: the image in view 2 (homogeneous) of the point where a line meets the plane of three "
      "points.");
  // Gros–Quan functions: F (exact unless cov says otherwise), then the measured entries.
  auto gq = [](const char* what, int np, int nl, bool single_line, bool scalar) {
    return [=](const Array& F, const Array& x1, const Array& x2, const py::object& l1,
               const py::object& l2, const py::object& sigma, const py::object& c) {
      const Eigen::Matrix3d F0 = ToMat3(F, "F");
      Points2D(x1, "x1", np);
      Points2D(x2, "x2", np);
      std::vector<std::pair<Array, bool>> inputs{{F, false}, {x1, true}, {x2, true}};
      if (nl > 0) {
        STRATVIEW_CHECK(!l1.is_none() && !l2.is_none(), what << " needs lines in both views");
        const Array a1 = Array::ensure(l1), a2 = Array::ensure(l2);
        STRATVIEW_CHECK(a1 && a2, "lines must be numeric arrays");
        inputs.push_back({a1, true});
        inputs.push_back({a2, true});
      }
      return Propagated(
          inputs,
          [&](const std::vector<Array>& x) {
            const Eigen::Matrix3d Fm = RankTwoIfPerturbed(ToMat3(x[0], "F"), F0);
            const Vector3dList p1 = Points2D(x[1], "x1", np), p2 = Points2D(x[2], "x2", np);
            if (nl == 0) return Vec(SixPointsGrosQuanInvariants(Fm, p1, p2));
            if (single_line)
              return Vec(Vec::Constant(1, FourPointsOneLineInvariant(Fm, p1, p2, Line2D(x[3], "l1"),
                                                                     Line2D(x[4], "l2"))));
            return Vec(ThreePointsTwoLinesInvariants(Fm, p1, p2, Lines2D(x[3], "lines1", 2),
                                                     Lines2D(x[4], "lines2", 2)));
          },
          sigma, c, scalar);
    };
  };
  m.def("three_points_two_lines_invariants", gq("three points + two lines", 3, 2, false, false),
        "F"_a, "x1"_a, "x2"_a, "lines1"_a, "lines2"_a, unc, cov,
        "Gros–Quan (§12): the two invariants of three points and two lines (lines (2, 3) or "
        "segments (2, 4)).");
  m.def("four_points_one_line_invariant", gq("four points + one line", 4, 1, true, true), "F"_a,
        "x1"_a, "x2"_a, "l1"_a, "l2"_a, unc, cov,
        "Gros–Quan (§12): the cross ratio of four points and one line ((3,) or a (4,) segment).");
  m.def(
      "six_points_gros_quan_invariants",
      [g = gq("six points", 6, 0, false, false)](const Array& F, const Array& x1, const Array& x2,
                                                 const py::object& sigma, const py::object& c) {
        return g(F, x1, x2, py::none(), py::none(), sigma, c);
      },
      "F"_a, "x1"_a, "x2"_a, unc, cov,
      "Gros–Quan (§12): three cross ratios of six points on the line x5x6.");
  m.def(
      "three_points_two_lines_invariants_3d",
      [](const Array& X, const Array& L) {
        const Vector4dList P = ToPoints3D(X, "X");
        STRATVIEW_CHECK(L.ndim() == 3 && L.shape(0) == 2 && L.shape(1) == 2 &&
                            (L.shape(2) == 3 || L.shape(2) == 4),
                        "L must have shape (2, 2, 3) or (2, 2, 4) (two lines, each as two points)");
        std::vector<SpaceLine> lines;
        for (py::ssize_t i = 0; i < 2; ++i) {
          auto v = [&](py::ssize_t k) {
            return Eigen::Vector4d(L.at(i, k, 0), L.at(i, k, 1), L.at(i, k, 2),
                                   L.shape(2) == 4 ? L.at(i, k, 3) : 1.0);
          };
          lines.push_back({v(0), v(1)});
        }
        return ThreePointsTwoLinesInvariants3D(P, lines);
      },
      "X"_a, "L"_a, "The space counterpart of three_points_two_lines_invariants.");
  m.def(
      "four_points_one_line_invariant_3d",
      [](const Array& X, const Array& L) {
        const Vector4dList e = ToPoints3D(L, "line");
        STRATVIEW_CHECK(e.size() == 2, "line must be two points, (2, 3) or (2, 4)");
        return FourPointsOneLineInvariant3D(ToPoints3D(X, "X"), {e[0], e[1]});
      },
      "X"_a, "line"_a, "The space counterpart of four_points_one_line_invariant.");
  m.def(
      "six_points_gros_quan_invariants_3d",
      [](const Array& X) { return SixPointsGrosQuanInvariants3D(ToPoints3D(X, "X")); }, "X"_a,
      "The space counterpart of six_points_gros_quan_invariants.");

  // ---- stratified (Table 1)
  m.def(
      "_point_invariants",
      [](const Array& X, const std::string& level, const std::string& known, const py::object& pi,
         const py::object& sigma, const py::object& c) {
        const Stratum st = StratumFromName(level);
        const StratifiedInvariants r = PointInvariants(MakeStructure(X, known, pi), st);
        py::dict d;
        d["level"] = StratumName(r.level);
        d["values"] = r.values;
        d["names"] = r.names;
        if (!sigma.is_none() || !c.is_none()) {
          const py::tuple u = Propagated(
              {{X, true}},
              [&](const std::vector<Array>& x) {
                return Vec(PointInvariants(MakeStructure(x[0], known, pi), st).values);
              },
              sigma, c, false);
          d["covariance"] = u[1];
        }
        return d;
      },
      "points"_a, "level"_a, "known"_a, "plane_at_infinity"_a = py::none(), unc, cov);
  m.def(
      "volume_ratio",
      [](const Array& X, std::array<int, 4> a, std::array<int, 4> b, const std::string& known,
         const py::object& pi) { return VolumeRatio(MakeStructure(X, known, pi), a, b); },
      "points"_a, "a"_a, "b"_a, "known"_a = "projective", "plane_at_infinity"_a = py::none(),
      "V(a)/V(b) for two tetrahedra (indices): an affine invariant.");
  m.def(
      "parallel_length_ratio",
      [](const Array& X, int a0, int a1, int b0, int b1, const std::string& known,
         const py::object& pi) {
        return ParallelLengthRatio(MakeStructure(X, known, pi), a0, a1, b0, b1);
      },
      "points"_a, "a0"_a, "a1"_a, "b0"_a, "b1"_a, "known"_a = "projective",
      "plane_at_infinity"_a = py::none(),
      "Signed |a0a1|/|b0b1| for parallel segments: an affine invariant (parallelism checked).");
  m.def(
      "midpoint",
      [](const Array& X, int a, int b, const std::string& known, const py::object& pi) {
        return Midpoint(MakeStructure(X, known, pi), a, b);
      },
      "points"_a, "a"_a, "b"_a, "known"_a = "projective", "plane_at_infinity"_a = py::none(),
      "The midpoint (homogeneous, in the structure's affine frame): affine.");
  m.def(
      "angle",
      [](const Array& X, int v, int a, int b, const std::string& known) {
        return Angle(MakeStructure(X, known, py::none()), v, a, b);
      },
      "points"_a, "vertex"_a, "a"_a, "b"_a, "known"_a = "projective",
      "The angle a–vertex–b in radians: similarity.");
  m.def(
      "length_ratio",
      [](const Array& X, int a0, int a1, int b0, int b1, const std::string& known) {
        return LengthRatio(MakeStructure(X, known, py::none()), a0, a1, b0, b1);
      },
      "points"_a, "a0"_a, "a1"_a, "b0"_a, "b1"_a, "known"_a = "projective",
      "|a0a1|/|b0b1|: similarity.");

  // ---- transfer (§6)
  m.def(
      "epipolar_transfer",
      [](const Array& F13, const Array& F23, const Array& x1, const Array& x2, double min_sine) {
        const Vector3dList a = ToPoints2D(x1, "x1"), b = ToPoints2D(x2, "x2");
        STRATVIEW_CHECK(a.size() == b.size(), "x1 and x2 must have the same length");
        std::vector<TransferPoint> t;
        for (size_t i = 0; i < a.size(); ++i)
          t.push_back(
              EpipolarTransfer(ToMat3(F13, "F13"), ToMat3(F23, "F23"), a[i], b[i], min_sine));
        return TransferDict(t);
      },
      "F13"_a, "F23"_a, "x1"_a, "x2"_a, "min_sine"_a = 0.01,
      "x3 = (F13 x1) × (F23 x2) (x3ᵀ F13 x1 = 0). Returns points (N, 2), degenerate (near the "
      "trifocal plane), conditioning (|sin| between the epipolar lines), reason.");
  m.def(
      "trifocal_tensor",
      [](const Array& P1, const Array& P2, const Array& P3) {
        const TrifocalTensor T =
            TrifocalTensorFromCameras(ToCamera(P1, "P1"), ToCamera(P2, "P2"), ToCamera(P3, "P3"));
        py::array_t<double> out({3, 3, 3});
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k) out.mutable_at(i, j, k) = T[i](j, k);
        return out;
      },
      "P1"_a, "P2"_a, "P3"_a, "T[i, j, k] = (−1)^{i+1} det[P1 without row i; P2 row j; P3 row k].");
  auto to_tensor = [](const Array& a) {
    STRATVIEW_CHECK(a.ndim() == 3 && a.shape(0) == 3 && a.shape(1) == 3 && a.shape(2) == 3,
                    "T must have shape (3, 3, 3), got " << ShapeString(a));
    TrifocalTensor T;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k) T[i](j, k) = a.at(i, j, k);
    return T;
  };
  m.def(
      "estimate_trifocal_tensor",
      [](const Array& x1, const Array& x2, const Array& x3) {
        const TrifocalTensor T = EstimateTrifocalTensor(ToPoints2D(x1, "x1"), ToPoints2D(x2, "x2"),
                                                        ToPoints2D(x3, "x3"));
        py::array_t<double> out({3, 3, 3});
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k) out.mutable_at(i, j, k) = T[i](j, k);
        return out;
      },
      "x1"_a, "x2"_a, "x3"_a, "Linear (normalised) estimate from ≥ 7 point triplets.");
  m.def(
      "trifocal_transfer",
      [to_tensor](const Array& T, const Array& x1, const Array& x2, double min_conditioning) {
        const TrifocalTensor t = to_tensor(T);
        const Vector3dList a = ToPoints2D(x1, "x1"), b = ToPoints2D(x2, "x2");
        STRATVIEW_CHECK(a.size() == b.size(), "x1 and x2 must have the same length");
        std::vector<TransferPoint> out;
        for (size_t i = 0; i < a.size(); ++i)
          out.push_back(TrifocalTransfer(t, a[i], b[i], min_conditioning));
        return TransferDict(out);
      },
      "T"_a, "x1"_a, "x2"_a, "min_conditioning"_a = 1e-6,
      "x3 ∼ (Σ x1^i T_i)ᵀ l2 over the lines l2 through x2; degenerate only for x1 on the baseline "
      "of views 1–2.");
  m.def(
      "trifocal_tensor_residual",
      [to_tensor](const Array& T, const Array& x1, const Array& x2, const Array& x3) {
        return TrifocalResidual(to_tensor(T), ToVec3(x1, "x1"), ToVec3(x2, "x2"), ToVec3(x3, "x3"));
      },
      "T"_a, "x1"_a, "x2"_a, "x3"_a, "‖[x2]ₓ(Σ x1^i T_i)[x3]ₓ‖ for unit x's and ‖T‖ = 1.");
  m.def(
      "_transfer_by_reconstruction",
      [](const Array& P1, const Array& P2, const Array& r1, const Array& r2, const Array& r3,
         const Array& q1, const Array& q2, double min_conditioning) {
        const ReconstructionTransfer r = TransferByReconstruction(
            ToCamera(P1, "P1"), ToCamera(P2, "P2"), ToPoints2D(r1, "ref1"), ToPoints2D(r2, "ref2"),
            ToPoints2D(r3, "ref3"), ToPoints2D(q1, "x1"), ToPoints2D(q2, "x2"), min_conditioning);
        py::dict d = TransferDict(r.points);
        d["P3"] = r.P3;
        return d;
      },
      "P1"_a, "P2"_a, "ref1"_a, "ref2"_a, "ref3"_a, "x1"_a, "x2"_a, "min_conditioning"_a = 1e-3);
}

}  // namespace stratview::python
