// Bindings for core/stratview/recognition (seed 001 §8). The Python class InvariantIndex (in
// stratview/__init__.py) wraps _InvariantIndex with the contract's keyword API.
#include "common.h"
#include "stratview/recognition/features.h"
#include "stratview/recognition/index.h"

namespace stratview::python {

namespace {

Vector2dList ToXY(const py::object& o, const char* name) {
  const Array a = Array::ensure(o);
  STRATVIEW_CHECK(
      a && a.ndim() == 2 && a.shape(1) == 2,
      name << " must have shape (N, 2), got " << (a ? ShapeString(a) : std::string("a non-array")));
  Vector2dList out;
  for (py::ssize_t i = 0; i < a.shape(0); ++i) out.emplace_back(a.at(i, 0), a.at(i, 1));
  return out;
}

Vector3dList ToXYZ(const py::object& o, const char* name) {
  const Array a = Array::ensure(o);
  STRATVIEW_CHECK(
      a && a.ndim() == 2 && a.shape(1) == 3,
      name << " must have shape (N, 3), got " << (a ? ShapeString(a) : std::string("a non-array")));
  Vector3dList out;
  for (py::ssize_t i = 0; i < a.shape(0); ++i) out.emplace_back(a.at(i, 0), a.at(i, 1), a.at(i, 2));
  return out;
}

// (N, 3) finite or (N, 4) homogeneous points.
Vector4dList ToPoints4(const py::object& o, const char* name) {
  const Array a = Array::ensure(o);
  STRATVIEW_CHECK(a && a.ndim() == 2 && (a.shape(1) == 3 || a.shape(1) == 4),
                  name << " must have shape (N, 3) or (N, 4), got "
                       << (a ? ShapeString(a) : std::string("a non-array")));
  Vector4dList out;
  for (py::ssize_t i = 0; i < a.shape(0); ++i)
    out.emplace_back(a.at(i, 0), a.at(i, 1), a.at(i, 2), a.shape(1) == 4 ? a.at(i, 3) : 1.0);
  return out;
}

}  // namespace

void BindRecognition(py::module_& m) {
  // Keyword defaults come from the options structs (the defaults live in C++).
  const IndexOptions kIndex;
  const DerivedPointOptions kDerived;
  const JunctionOptions kJunction;
  using namespace pybind11::literals;
  py::class_<RecognitionMatch>(m, "RecognitionMatch",
                               "One recognised model: name, score (log LR), transform, accepted.")
      .def_readonly("name", &RecognitionMatch::name)
      .def_readonly("score", &RecognitionMatch::score)
      .def_property_readonly(
          "transform",
          [](const RecognitionMatch& r) -> py::object {
            if (r.kind == IndexKind::space) return py::cast(r.camera);
            return py::cast(r.transform);
          },
          "plane: the 3×3 homography model → query; space: the 3×4 camera P0·T projecting "
          "the model into the query's first view")
      .def_readonly("transform3d", &RecognitionMatch::transform3d,
                    "space: the 4×4 map model → query frame")
      .def_property_readonly("kind",
                             [](const RecognitionMatch& r) { return IndexKindName(r.kind); })
      .def_readonly("accepted", &RecognitionMatch::accepted)
      .def_readonly("inliers", &RecognitionMatch::inliers)
      .def_readonly("model_points", &RecognitionMatch::model_points)
      .def_readonly("votes", &RecognitionMatch::votes)
      .def("__repr__",
           [](const RecognitionMatch& r) {
             return "<RecognitionMatch " + r.name + " score " + std::to_string(r.score) +
                    (r.accepted ? " accepted>" : ">");
           })
      // Picklable, so that matches come back from other processes (stratview.distributed).
      .def(py::pickle(
          [](const RecognitionMatch& r) {
            return py::make_tuple(r.name, IndexKindName(r.kind), r.score, r.transform,
                                  r.transform3d, r.camera, r.accepted, r.inliers, r.model_points,
                                  r.votes);
          },
          [](const py::tuple& t) {
            STRATVIEW_CHECK(t.size() == 10,
                            "a pickled RecognitionMatch holds 10 values, got " << t.size());
            RecognitionMatch r;
            r.name = t[0].cast<std::string>();
            r.kind = IndexKindFromName(t[1].cast<std::string>());
            r.score = t[2].cast<double>();
            r.transform = t[3].cast<Eigen::Matrix3d>();
            r.transform3d = t[4].cast<Eigen::Matrix4d>();
            r.camera = t[5].cast<Matrix3x4d>();
            r.accepted = t[6].cast<bool>();
            r.inliers = t[7].cast<int>();
            r.model_points = t[8].cast<int>();
            r.votes = t[9].cast<int>();
            return r;
          }))
      .def(
          "_with_acceptance",
          [](RecognitionMatch r, bool accepted) {
            r.accepted = accepted;
            return r;
          },
          "accepted"_a, "A copy with `accepted` set (the acceptance of a merged sharded answer).");
  py::class_<QueryOptions>(
      m, "QueryOptions",
      "Options of InvariantIndex.query (defaults are the C++ ones; see recognition/index.h).")
      .def(py::init<>())
      .def_readwrite("top_k", &QueryOptions::top_k)
      .def_readwrite("tolerance_sigmas", &QueryOptions::tolerance_sigmas)
      .def_readwrite("inlier_px", &QueryOptions::inlier_px)
      .def_readwrite("detection_probability", &QueryOptions::detection_probability)
      .def_readwrite("accept_log_lr", &QueryOptions::accept_log_lr)
      .def_readwrite("max_hypotheses_per_model", &QueryOptions::max_hypotheses_per_model)
      .def_readwrite("max_votes_per_code", &QueryOptions::max_votes_per_code)
      .def_readwrite("max_hits_per_code", &QueryOptions::max_hits_per_code)
      .def_readwrite("homography_pose", &QueryOptions::homography_pose)
      .def_readwrite("max_models", &QueryOptions::max_models)
      .def_readwrite("min_points", &QueryOptions::min_points)
      .def_readwrite("query_neighbours", &QueryOptions::query_neighbours)
      .def_readwrite("affine_deviation", &QueryOptions::affine_deviation)
      .def_property(
          "stage", [](const QueryOptions& o) { return std::string(QueryStageName(o.stage)); },
          [](QueryOptions& o, const std::string& s) { o.stage = QueryStageFromName(s); },
          "'full' (default), 'census' or 'votes': the stages of a sharded query")
      .def_readwrite("code_vote_limits", &QueryOptions::code_vote_limits)
      .def_readwrite("min_vote_weight", &QueryOptions::min_vote_weight)
      .def("check", &QueryOptions::Check, "ValueError for an option out of its range");
  py::class_<QueryResult>(m, "QueryResult")
      .def_readonly("matches", &QueryResult::matches)
      .def_readonly("query_codes", &QueryResult::query_codes)
      .def_readonly("candidates", &QueryResult::candidates)
      .def_readonly("uninformative_codes", &QueryResult::uninformative_codes)
      .def_readonly("hypotheses", &QueryResult::hypotheses)
      .def_readonly("code_hits", &QueryResult::code_hits)
      .def_readonly("code_distances", &QueryResult::code_distances)
      .def_readonly("model_votes", &QueryResult::model_votes)
      .def_readonly("status", &QueryResult::status);
  py::class_<InvariantIndex>(m, "_InvariantIndex")
      .def(py::init([](const std::string& kind, const std::string& level, int neighbours,
                       double sigma, const std::string& structure, int group, bool local_affine) {
             IndexOptions o;
             o.kind = IndexKindFromName(kind);
             o.level = StratumFromName(level);
             o.neighbours = neighbours;
             o.sigma = sigma;
             o.structure = IndexStructureFromName(structure);
             o.group = group;
             o.local_affine = local_affine;
             return InvariantIndex(o);
           }),
           "kind"_a = IndexKindName(kIndex.kind), "level"_a = StratumName(kIndex.level),
           "neighbours"_a = kIndex.neighbours, "sigma"_a = kIndex.sigma,
           "structure"_a = IndexStructureName(kIndex.structure), "group"_a = kIndex.group,
           "local_affine"_a = kIndex.local_affine)
      .def(
          "add_model",
          [](InvariantIndex& i, const std::string& name, const py::object& pts) {
            if (i.options().kind == IndexKind::plane)
              i.AddModel(name, ToXY(pts, "points"));
            else
              i.AddModel(name, ToXYZ(pts, "points"));
          },
          "name"_a, "points"_a)
      .def("build", &InvariantIndex::Build, py::call_guard<py::gil_scoped_release>())
      .def("save", &InvariantIndex::Save, "path"_a)
      .def_static("load", &InvariantIndex::Load, "path"_a)
      .def(
          "query",
          [](const InvariantIndex& i, const py::object& pts, const QueryOptions& o) {
            const Vector2dList q = ToXY(pts, "points");
            py::gil_scoped_release release;
            return i.Query(q, o);
          },
          "points"_a, "options"_a)
      .def(
          "query_space",
          [](const InvariantIndex& i, const py::object& pts, const py::object& cameras,
             const py::object& observations, const QueryOptions& o) {
            SpaceQuery q;
            q.points = ToPoints4(pts, "points");
            q.cameras = ToCameras(cameras, "cameras");
            STRATVIEW_CHECK(py::isinstance<py::sequence>(observations) ||
                                py::isinstance<py::array>(observations),
                            "observations must be a sequence of (N, 2) arrays, one per camera");
            for (const py::handle ob : observations)
              q.observations.push_back(
                  ToXY(py::reinterpret_borrow<py::object>(ob), "observations"));
            py::gil_scoped_release release;
            return i.Query(q, o);
          },
          "points"_a, "cameras"_a, "observations"_a, "options"_a,
          "Space index: points (N, 3|4) in the frame of the level, cameras (3×4 each) and per "
          "camera "
          "(N, 2) observations, NaN where a camera does not see a point.")
      .def(
          "candidates",
          [](const InvariantIndex& i, const Eigen::VectorXd& code, const Eigen::VectorXd& tolerance,
             size_t closest, size_t max_hits) {
            py::gil_scoped_release release;
            return i.Candidates(code, tolerance, closest, max_hits);
          },
          "code"_a, "tolerance"_a, "closest"_a = 0, "max_hits"_a = 0,
          "Indices of the stored codes inside code ± tolerance (the raw look-up); with closest > 0 "
          "only "
          "that many, closest first in the tolerance-scaled distance; none when the box holds more "
          "than "
          "max_hits (> 0) codes.")
      .def(
          "candidates_in_box",
          [](const InvariantIndex& i, const Eigen::VectorXd& code, const Eigen::VectorXd& lo,
             const Eigen::VectorXd& hi, size_t closest, size_t max_hits) {
            py::gil_scoped_release release;
            return i.Candidates(CodeBox{code, lo, hi, {}}, closest, max_hits);
          },
          "code"_a, "lo"_a, "hi"_a, "closest"_a = 0, "max_hits"_a = 0,
          "Indices of the stored codes inside the box [lo, hi] about code (a query group's box: "
          "group_code_box); closest first in the distance scaled by the larger half-width per "
          "dimension.")
      .def("stored_code", &InvariantIndex::StoredCode, "i"_a,
           "The i-th stored code (look-up order).")
      .def_property_readonly(
          "kind", [](const InvariantIndex& i) { return IndexKindName(i.options().kind); })
      .def_property_readonly("neighbours",
                             [](const InvariantIndex& i) { return i.options().neighbours; })
      .def_property_readonly("group", [](const InvariantIndex& i) { return i.options().group; })
      .def_property_readonly("local_affine",
                             [](const InvariantIndex& i) { return i.options().local_affine; })
      .def_property_readonly("level",
                             [](const InvariantIndex& i) { return StratumName(i.options().level); })
      .def_property_readonly("sigma", [](const InvariantIndex& i) { return i.options().sigma; })
      .def_property_readonly(
          "structure",
          [](const InvariantIndex& i) { return IndexStructureName(i.options().structure); })
      .def_property_readonly("num_models", &InvariantIndex::num_models)
      .def_property_readonly("num_codes", &InvariantIndex::num_codes)
      .def_property_readonly("memory_bytes", &InvariantIndex::memory_bytes)
      .def_property_readonly("model_names", &InvariantIndex::model_names)
      .def_property_readonly("built", &InvariantIndex::built);
  m.def(
      "feature_points",
      [](const py::object& points, const py::object& segments, const py::object& conics,
         const std::string& level, int neighbours, double reach, double merge_px) {
        Vector2dList p;
        if (!points.is_none()) p = ToXY(points, "points");
        std::vector<Segment> segs;
        if (!segments.is_none()) {
          const Array a = Array::ensure(segments);
          STRATVIEW_CHECK(a && a.ndim() == 2 && a.shape(1) == 4,
                          "lines must be segments of shape (M, 4): x1, y1, x2, y2");
          for (py::ssize_t i = 0; i < a.shape(0); ++i)
            segs.emplace_back(a.at(i, 0), a.at(i, 1), a.at(i, 2), a.at(i, 3));
        }
        std::vector<Eigen::Matrix3d> cs;
        if (!conics.is_none()) {
          STRATVIEW_CHECK(py::isinstance<py::sequence>(conics) || py::isinstance<py::array>(conics),
                          "conics must be a sequence of 3×3 matrices");
          for (const py::handle h : conics) cs.push_back(ToFixed<3, 3>(Array::ensure(h), "conic"));
        }
        DerivedPointOptions o;
        o.neighbours = neighbours;
        o.reach = reach;
        o.merge_px = merge_px;
        const Vector2dList out = FeaturePoints(p, segs, cs, StratumFromName(level), o);
        Eigen::MatrixXd X(static_cast<Eigen::Index>(out.size()), 2);
        for (size_t i = 0; i < out.size(); ++i)
          X.row(static_cast<Eigen::Index>(i)) = out[i].transpose();
        return X;
      },
      "points"_a = py::none(), "lines"_a = py::none(), "conics"_a = py::none(),
      "level"_a = "affine", "neighbours"_a = kDerived.neighbours, "reach"_a = kDerived.reach,
      "merge_px"_a = kDerived.merge_px,
      "Points for the invariant index from mixed planar features: the points, the intersections of "
      "each line "
      "segment (x1, y1, x2, y2) with its nearest segments (kept within `reach` segment lengths of "
      "both), and the "
      "conics' centres (affine/similarity levels only); a derived point within merge_px (> 0) of "
      "one kept "
      "before is dropped.");
  m.def(
      "space_feature_points",
      [](const py::object& points, const py::object& lines, int neighbours, double reach,
         double meet, double min_angle_deg, double merge) {
        Vector3dList p;
        if (!points.is_none()) p = ToXYZ(points, "points");
        std::vector<Segment3> segs;
        if (!lines.is_none()) {
          const Array a = Array::ensure(lines);
          STRATVIEW_CHECK(a && a.ndim() == 2 && a.shape(1) == 6,
                          "space lines must be segments of shape (M, 6): x0, y0, z0, x1, y1, z1");
          for (py::ssize_t i = 0; i < a.shape(0); ++i) {
            Segment3 s;
            for (int k = 0; k < 6; ++k) s(k) = a.at(i, k);
            segs.push_back(s);
          }
        }
        JunctionOptions o;
        o.neighbours = neighbours;
        o.reach = reach;
        o.meet = meet;
        o.min_angle_deg = min_angle_deg;
        o.merge = merge;
        const Vector3dList out = SpaceFeaturePoints(p, segs, o);
        Eigen::MatrixXd X(static_cast<Eigen::Index>(out.size()), 3);
        for (size_t i = 0; i < out.size(); ++i)
          X.row(static_cast<Eigen::Index>(i)) = out[i].transpose();
        return X;
      },
      "points"_a = py::none(), "lines"_a = py::none(), "neighbours"_a = kJunction.neighbours,
      "reach"_a = kJunction.reach, "meet"_a = kJunction.meet,
      "min_angle_deg"_a = kJunction.min_angle_deg, "merge"_a = kJunction.merge,
      "Points for a space index: the points and the junctions of 3D line segments (x0, y0, z0, x1, "
      "y1, z1) — "
      "each segment's line with its nearest segments' lines where they meet (common perpendicular "
      "≤ meet × the "
      "shorter length, angle ≥ min_angle_deg, within reach lengths of both midpoints); a junction "
      "within merge "
      "of a point kept before is dropped.");
  m.def(
      "group_code",
      [](const py::object& five, const std::string& level) {
        std::vector<int> order;
        const Eigen::VectorXd c =
            InvariantIndex::GroupCode(ToXY(five, "points"), StratumFromName(level), &order);
        return py::make_tuple(c, order);
      },
      "points"_a, "level"_a = "projective",
      "The labelling-free code of five or six points (projective: sorted log pencil j's; affine: "
      "sorted area shares; similarity: sorted distance shares) and the canonical ordering of the "
      "points.");
  m.def(
      "group_code_box",
      [](const py::object& five, const std::string& level, double sigma, double sigmas) {
        const CodeBox b = InvariantIndex::GroupCodeBox(ToXY(five, "points"), StratumFromName(level),
                                                       sigma, sigmas);
        return py::make_tuple(b.code, b.lo, b.hi);
      },
      "points"_a, "level"_a = "projective", "sigma"_a = 1.0, "sigmas"_a = 3.0,
      "(code, lo, hi): group_code with the tolerance box a query casts for it at noise sigma — "
      "each "
      "unsorted value's interval ± sigmas σ (first-order propagation), sorted end by end.");
}

}  // namespace stratview::python
