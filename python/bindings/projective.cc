// Bindings for core/stratview/projective: two_view, plane_homography, reconstruction.
#include <cstdint>
#include <limits>

#include "common.h"
#include "stratview/projective/bundle_adjustment.h"
#include "stratview/projective/fundamental_estimation.h"
#include "stratview/projective/incremental.h"
#include "stratview/projective/multi_view.h"
#include "stratview/projective/plane_homography.h"
#include "stratview/projective/reconstruction.h"
#include "stratview/projective/tracks.h"
#include "stratview/projective/two_view.h"

namespace stratview::python {

void BindProjective(py::module_& m) {
  using namespace pybind11::literals;

  py::class_<ParameterCount>(m, "ParameterCount", "Parameter counts of a canonical decomposition.")
      .def_readonly("invariant", &ParameterCount::invariant)
      .def_readonly("transform", &ParameterCount::transform)
      .def_property_readonly("total", &ParameterCount::total);

  m.def(
      "fundamental_from_projections",
      [](const Array& P1, const Array& P2) {
        return FundamentalFromProjections(ToCamera(P1, "P1"), ToCamera(P2, "P2"));
      },
      "P1"_a, "P2"_a,
      "F with x2ᵀ F x1 = 0; for finite P1 exactly F = [e2]ₓ P2 P1⁻¹ (seed 000 eq. 13, scale "
      "kept). ValueError for coincident centres.");
  m.def(
      "second_epipole",
      [](const Array& P1, const Array& P2) {
        return SecondEpipole(ToCamera(P1, "P1"), ToCamera(P2, "P2"));
      },
      "P1"_a, "P2"_a, "Scale-consistent e2 = p2 − P2 P1⁻¹ p1 (seed 000 eq. 12).");
  m.def(
      "check_fundamental",
      [](const Array& F, double tol) { CheckFundamental(ToMat3(F, "F"), tol); }, "F"_a,
      "rank_tol"_a = kFundamentalRankTolerance, "ValueError unless F has rank 2.");
  m.def(
      "enforce_rank2", [](const Array& F) { return EnforceRank2(ToMat3(F, "F")); }, "F"_a,
      "Closest rank-2 matrix (Frobenius).");
  m.def(
      "epipoles",
      [](const Array& F) {
        const EpipolePair e = Epipoles(ToMat3(F, "F"));
        return py::make_tuple(e.e1, e.e2);
      },
      "F"_a, "(e1, e2), unit vectors with F e1 = 0 and Fᵀ e2 = 0. ValueError unless rank F = 2.");
  m.def(
      "epipolar_projection", [](const Array& F) { return EpipolarProjection(ToMat3(F, "F")); },
      "F"_a,
      "S = −[e2]ₓ F with the unit e2 of epipoles(F) (seed 000 eq. 11): F = [e2]ₓ S, Sᵀ e2 = 0.");
  m.def(
      "epipolar_projection_from_projections",
      [](const Array& P1, const Array& P2) {
        return EpipolarProjectionFromProjections(ToCamera(P1, "P1"), ToCamera(P2, "P2"));
      },
      "P1"_a, "P2"_a, "S = −[e2]ₓ² H∞ / ‖e2‖² (seed 000 eq. 16) for the scale-consistent e2.");
  m.def(
      "swapped_epipolar_projection",
      [](const Array& F) { return SwappedEpipolarProjection(ToMat3(F, "F")); }, "F"_a,
      "S′ = [e1]ₓ Sᵀ [e2]ₓ, the epipolar projection of the swapped pair (up to scale).");
  m.def(
      "dual_fundamental", [](const Array& F) { return DualFundamental(ToMat3(F, "F")); }, "F"_a,
      "G = [e2]ₓ F [e1]ₓ (seed 000 eq. 26), maps lines to points.");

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
  m.def(
      "canonical_projective",
      [](const Array& P1, const Array& P2) {
        return CanonicalProjective(ToCamera(P1, "P1"), ToCamera(P2, "P2"));
      },
      "P1"_a, "P2"_a, "Projective canonical decomposition of two finite cameras (Table 2).");

  m.def(
      "factorize_fundamental",
      [](const Array& F, double alpha) {
        const FundamentalFactorization f = FactorizeFundamental(ToMat3(F, "F"), alpha);
        return py::make_tuple(f.M, f.t);
      },
      "F"_a, "alpha"_a = 1.0, "(M, t) with F = [t]ₓ M by the SVD (seed 001 Prop. 4.6).");
  m.def(
      "cameras_from_fundamental",
      [](const Array& F, py::object a, double lambda) {
        const Eigen::Vector3d av =
            a.is_none() ? Eigen::Vector3d::Zero() : ToVec3(Array::ensure(a), "a");
        const CameraPair p = CamerasFromFundamental(ToMat3(F, "F"), av, lambda);
        return py::make_tuple(p.P1, p.P2);
      },
      "F"_a, "a"_a = py::none(), "scale"_a = 1.0,
      "(P1, P2) with P1 = [I | 0], P2 = [M + t aᵀ | scale·t] realizing F (seed 001 Prop. 4.6, "
      "Theorem 4.8: every realization has this form).");
  m.def(
      "transform_between_camera_pairs",
      [](const Array& P1, const Array& P2, const Array& Q1, const Array& Q2) {
        const PairTransform t = TransformBetweenCameraPairs(ToCamera(P1, "P1"), ToCamera(P2, "P2"),
                                                            ToCamera(Q1, "Q1"), ToCamera(Q2, "Q2"));
        return py::make_tuple(t.G, t.residual);
      },
      "P1"_a, "P2"_a, "Q1"_a, "Q2"_a,
      "(G, residual) with Q1 ∼ P1 G, Q2 ∼ P2 G; residual ≈ 0 iff the pairs are projectively "
      "equivalent (seed 001 Theorem 4.8).");

  m.def(
      "compatibility_residual",
      [](const Array& H, const Array& F) {
        return CompatibilityResidual(ToMat3(H, "H"), ToMat3(F, "F"));
      },
      "H"_a, "F"_a, "‖HᵀF + FᵀH‖ / (‖H‖‖F‖) (seed 000 eq. 19).");
  m.def(
      "is_compatible_homography",
      [](const Array& H, const Array& F, double tol) {
        return IsCompatibleHomography(ToMat3(H, "H"), ToMat3(F, "F"), tol);
      },
      "H"_a, "F"_a, "tol"_a = kMeasuredTolerance,
      "Hᵀ F + Fᵀ H = 0 within tol (eq. 19 ⇔ eq. 20); the default is sized for measured matrices.");
  m.def(
      "plane_vector",
      [](const Array& H, const Array& F, double tol) {
        return PlaneVector(ToMat3(H, "H"), ToMat3(F, "F"), tol);
      },
      "H"_a, "F"_a, "tol"_a = kMeasuredTolerance,
      "r_Π with λH = S + e2 r_Πᵀ (seed 000 eq. 25), e2 the unit epipole of epipoles(F).");
  m.def(
      "homography_from_plane_vector",
      [](const Array& F, const Array& r) {
        return HomographyFromPlaneVector(ToMat3(F, "F"), ToVec3(r, "r"));
      },
      "F"_a, "r"_a, "H_Π = S + e2 rᵀ (seed 000 eq. 25).");
  m.def(
      "homography_from_fundamental_and_points",
      [](const Array& F, const Array& x1, const Array& x2) {
        return HomographyFromFundamentalAndPoints(ToMat3(F, "F"), ToPoints2D(x1, "x1"),
                                                  ToPoints2D(x2, "x2"));
      },
      "F"_a, "x1"_a, "x2"_a,
      "Homography of the plane through ≥ 3 points (x1, x2: (N, 2) or (N, 3)), compatible with "
      "F. ValueError for collinear/degenerate points.");

  m.def(
      "triangulate",
      [](const py::object& Ps, const Array& xs, bool refine) {
        const Matrix34dList cams = ToCameras(Ps, "Ps");
        const Vector3dList pts = ToPoints2D(xs, "xs");
        return refine ? TriangulatePointRefined(cams, pts) : TriangulatePoint(cams, pts);
      },
      "Ps"_a, "xs"_a, "refine"_a = false,
      "Homogeneous 4-vector X with xs[i] ∼ Ps[i] X: linear DLT (seed 001 §4.3), optionally "
      "refined by Ceres on reprojection error. xs: (V, 2) or (V, 3), one row per view.");
  m.def(
      "triangulate_points",
      [](const Array& P1, const Array& P2, const Array& x1, const Array& x2) {
        return ToRows(TriangulatePoints(ToCamera(P1, "P1"), ToCamera(P2, "P2"),
                                        ToPoints2D(x1, "x1"), ToPoints2D(x2, "x2")));
      },
      "P1"_a, "P2"_a, "x1"_a, "x2"_a, "(N, 4) homogeneous points from two views (DLT).");
  m.def(
      "triangulate_canonical_pair",
      [](const Array& P2, const Array& x1, const Array& x2) {
        return TriangulateCanonicalPair(ToCamera(P2, "P2"), ToVec3(x1, "x1"), ToVec3(x2, "x2"));
      },
      "P2"_a, "x1"_a, "x2"_a,
      "seed 001 §4.3 for P1 = [I | 0], P2 = [M | t]: X = [x1; α] with M x1 = β x2 − α t.");
  m.def(
      "triangulate_segment",
      [](const Array& P1, const Array& s1, const Array& P2, const Array& s2) {
        const auto [X0, X1] = TriangulateSegment(ToCamera(P1, "P1"), ToVec4(s1, "s1"),
                                                 ToCamera(P2, "P2"), ToVec4(s2, "s2"));
        Eigen::Matrix<double, 6, 1> out;
        out << X0, X1;
        return out;
      },
      "P1"_a, "s1"_a, "P2"_a, "s2"_a,
      "The 3D segment (x0, y0, z0, x1, y1, z1) of image segments s1, s2 (x0, y0, x1, y1) of one "
      "line: the rays "
      "of s1's end points met with the plane P2ᵀ l2 of s2's line. ValueError on epipolar lines.");
  m.def(
      "relative_affine_cameras",
      [](const Array& F, const Array& H) {
        const CameraPair p = RelativeAffineCameras(ToMat3(F, "F"), ToMat3(H, "H_plane"));
        return py::make_tuple(p.P1, p.P2);
      },
      "F"_a, "H_plane"_a,
      "(P1, P2) = ([I | 0], [H | e2]) with [e2]ₓH = F: the frame in which the plane of H is at "
      "infinity (relative affine structure, seed 000 §7.1).");

  // ---- estimation
  m.def(
      "estimate_homography",
      [](const Array& x1, const Array& x2) {
        return EstimateHomography(ToPoints2D(x1, "x1"), ToPoints2D(x2, "x2"));
      },
      "x1"_a, "x2"_a, "x2 ∼ H x1 from ≥ 4 correspondences (normalised DLT, least squares).");
  m.def(
      "homography_transfer_rms",
      [](const Array& H, const Array& x1, const Array& x2) {
        return HomographyTransferRms(ToMat3(H, "H"), ToPoints2D(x1, "x1"), ToPoints2D(x2, "x2"));
      },
      "H"_a, "x1"_a, "x2"_a, "RMS ‖x2 − H x1‖ in pixels of image 2.");
  m.def(
      "fundamental_eight_point",
      [](const Array& x1, const Array& x2) {
        return FundamentalEightPoint(ToPoints2D(x1, "x1"), ToPoints2D(x2, "x2"));
      },
      "x1"_a, "x2"_a, "Normalised 8-point F (x2ᵀ F x1 = 0) from ≥ 8 matches, unit norm, rank 2.");
  m.def(
      "sampson_distance",
      [](const Array& F, const Array& x1, const Array& x2) {
        const Eigen::Matrix3d f = ToMat3(F, "F");
        const Vector3dList a = ToPoints2D(x1, "x1"), b = ToPoints2D(x2, "x2");
        STRATVIEW_CHECK(a.size() == b.size(), "x1 and x2 have different lengths");
        Eigen::VectorXd d(static_cast<Eigen::Index>(a.size()));
        for (size_t i = 0; i < a.size(); ++i) d(i) = SampsonDistance(f, a[i], b[i]);
        return d;
      },
      "F"_a, "x1"_a, "x2"_a, "Sampson distances (pixels), one per match.");

  // ---- three and N views
  py::class_<ThreeViewProjective>(m, "ThreeViewProjective",
                                  "seed 000 eq. (35)–(41) quantities of three cameras.")
      .def_readonly("S12", &ThreeViewProjective::S12)
      .def_readonly("S13", &ThreeViewProjective::S13)
      .def_readonly("S23", &ThreeViewProjective::S23)
      .def_readonly("e21", &ThreeViewProjective::e21)
      .def_readonly("e31", &ThreeViewProjective::e31)
      .def_readonly("e32", &ThreeViewProjective::e32)
      .def_readonly("e12", &ThreeViewProjective::e12)
      .def_readonly("e_N21", &ThreeViewProjective::e_N21)
      .def_readonly("e_N31", &ThreeViewProjective::e_N31)
      .def_readonly("e_N32", &ThreeViewProjective::e_N32)
      .def_readonly("e_N12", &ThreeViewProjective::e_N12)
      .def_readonly("q1", &ThreeViewProjective::q1)
      .def_readonly("q2", &ThreeViewProjective::q2)
      .def_readonly("q_N1", &ThreeViewProjective::q_N1)
      .def_readonly("q_N2", &ThreeViewProjective::q_N2)
      .def_readonly("beta1", &ThreeViewProjective::beta1)
      .def_readonly("beta2", &ThreeViewProjective::beta2)
      .def_readonly("gamma1", &ThreeViewProjective::gamma1);
  m.def(
      "three_view_projective",
      [](const Array& P1, const Array& P2, const Array& P3) {
        return ThreeViewProjectiveFromProjections(ToCamera(P1, "P1"), ToCamera(P2, "P2"),
                                                  ToCamera(P3, "P3"));
      },
      "P1"_a, "P2"_a, "P3"_a,
      "All quantities of seed 000 eq. (35)–(41) from three finite cameras.");
  m.def(
      "compose_projective",
      [](const Array& S12, const Array& e_N21, const Array& S23, const Array& e_N32, double beta2,
         const Array& q_N2, double gamma1, const Array& e_N12) {
        const ProjectiveComposition c = ComposeProjective(
            ToMat3(S12, "S12"), ToVec3(e_N21, "e_N21"), ToMat3(S23, "S23"), ToVec3(e_N32, "e_N32"),
            beta2, ToVec3(q_N2, "q_N2"), gamma1, ToVec3(e_N12, "e_N12"));
        return py::make_tuple(c.S13, c.beta1_e_N31);
      },
      "S12"_a, "e_N21"_a, "S23"_a, "e_N32"_a, "beta2"_a, "q_N2"_a, "gamma1"_a, "e_N12"_a,
      "(S13, β1 e_N31) from the descriptions 1–2, 2–3 and (β2, q_N2, γ1, e_N12) (eq. 38–39).");
  m.def(
      "trifocal_residual",
      [](const Array& F12, const Array& F13, const Array& F23) {
        return TrifocalResidual(ToMat3(F12, "F12"), ToMat3(F13, "F13"), ToMat3(F23, "F23"));
      },
      "F12"_a, "F13"_a, "F23"_a,
      "The three trifocal incidences of eq. (42) (sines), x_jᵀ F_ij x_i = 0; ≈ 0 iff consistent.");

  py::class_<ThreeViewReconstruction>(
      m, "ThreeViewReconstruction",
      "Global projective representation of three views from their F's: P1 = [I | 0], "
      "P2 = [S12 | e_N21], P3 = [S13 − β1 e_N31 q_N1ᵀ | β1 e_N31].")
      .def_readonly("P1", &ThreeViewReconstruction::P1)
      .def_readonly("P2", &ThreeViewReconstruction::P2)
      .def_readonly("P3", &ThreeViewReconstruction::P3)
      .def_readonly("S12", &ThreeViewReconstruction::S12)
      .def_readonly("S13", &ThreeViewReconstruction::S13)
      .def_readonly("e_N21", &ThreeViewReconstruction::e_N21)
      .def_readonly("e_N31", &ThreeViewReconstruction::e_N31)
      .def_readonly("q_N1", &ThreeViewReconstruction::q_N1)
      .def_readonly("beta1", &ThreeViewReconstruction::beta1)
      .def_readonly("trifocal_residual", &ThreeViewReconstruction::trifocal_residual)
      .def_readonly("f23_residual", &ThreeViewReconstruction::f23_residual)
      .def_property_readonly("cameras", [](const ThreeViewReconstruction& r) {
        return Matrix34dList{r.P1, r.P2, r.P3};
      });
  m.def(
      "three_view_from_fundamentals",
      [](const Array& F12, const Array& F23, const Array& F13) {
        return ThreeViewFromFundamentals(ToMat3(F12, "F12"), ToMat3(F13, "F13"),
                                         ToMat3(F23, "F23"));
      },
      "F12"_a, "F23"_a, "F13"_a,
      "Local → global for a triplet (seed 000 §5.4, §8.1); F_ij with x_jᵀ F_ij x_i = 0. "
      "ValueError for collinear centres or invalid F's.");
  m.def(
      "camera_from_fundamentals",
      [](const py::object& known, const py::object& Fs) {
        std::vector<Eigen::Matrix3d> F;
        for (const py::handle h : Fs) F.push_back(ToMat3(Array::ensure(h), "F"));
        return CameraFromFundamentals(ToCameras(known, "known"), F);
      },
      "known"_a, "Fs"_a,
      "The camera P with F(known[i], P) ∼ Fs[i] (x_newᵀ F x_i = 0), direct linear method.");
  m.def(
      "cameras_from_fundamental_graph",
      [](const py::dict& graph, int n) {
        FundamentalGraph F;
        for (const auto& kv : graph) {
          const auto key = kv.first.cast<std::pair<int, int>>();
          F[key] = ToMat3(Array::ensure(kv.second), "F");
        }
        return CamerasFromFundamentalGraph(F, n);
      },
      "F"_a, "num_views"_a,
      "N cameras from a dict {(i, j): F_ij} (i < j, x_jᵀ F_ij x_i = 0); P0 = [I | 0].");
  m.def(
      "resect_camera",
      [](const Array& X, const Array& x) {
        return ResectCamera(ToPoints3D(X, "X"), ToPoints2D(x, "x"));
      },
      "X"_a, "x"_a, "Normalised DLT resection (seed 001 §6) from ≥ 6 3D–2D correspondences.");
  m.def(
      "predict_point_from_cameras",
      [](const Array& Pa, const Array& Pb, const Array& Pt, const Array& xa, const Array& xb) {
        Eigen::Vector3d a, b;
        a = xa.size() == 2 ? Eigen::Vector3d(xa.at(0), xa.at(1), 1.0) : ToVec3(xa, "xa");
        b = xb.size() == 2 ? Eigen::Vector3d(xb.at(0), xb.at(1), 1.0) : ToVec3(xb, "xb");
        return PredictPoint(ToCamera(Pa, "Pa"), ToCamera(Pb, "Pb"), ToCamera(Pt, "Pt"), a, b);
      },
      "Pa"_a, "Pb"_a, "Pt"_a, "xa"_a, "xb"_a,
      "Transfer: the homogeneous image in Pt of the point seen at xa, xb. ValueError in the "
      "critical set (point on the baseline).");

  py::class_<CanonicalNView>(m, "CanonicalNView", "Table 4: Ps[i] = cameras[i] @ T.")
      .def_readonly("cameras", &CanonicalNView::cameras)
      .def_readonly("T", &CanonicalNView::T)
      .def_readonly("parameters", &CanonicalNView::parameters)
      .def_property_readonly("level", [](const CanonicalNView&) { return "projective"; });
  m.def(
      "canonical_projective_n_view",
      [](const py::object& Ps) { return CanonicalProjectiveNView(ToCameras(Ps, "Ps")); }, "Ps"_a,
      "Projective canonical decomposition of N cameras (Table 4, 11N − 15 + 15).");

  // ---- bundle adjustment
  py::class_<BundleAdjustmentResult>(m, "BundleAdjustmentResult")
      .def_readonly("cameras", &BundleAdjustmentResult::cameras)
      .def_property_readonly("points",
                             [](const BundleAdjustmentResult& r) { return ToRows(r.points); })
      .def_readonly("initial_rms", &BundleAdjustmentResult::initial_rms)
      .def_readonly("final_rms", &BundleAdjustmentResult::final_rms)
      .def_readonly("iterations", &BundleAdjustmentResult::iterations);
  m.def(
      "bundle_adjust_projective",
      [](const py::object& Ps, const Array& X, const Array& camera_idx, const Array& point_idx,
         const Array& xy, int max_iterations, double initial_trust_region_radius) {
        const Vector4dList pts = ToPoints3D(X, "X", 4);
        const std::vector<Observation> obs = ToObservations(camera_idx, point_idx, xy);
        BundleAdjustmentOptions o;
        o.max_iterations = max_iterations;
        o.initial_trust_region_radius = initial_trust_region_radius;
        return BundleAdjustProjective(ToCameras(Ps, "Ps"), pts, obs, o);
      },
      "Ps"_a, "X"_a, "camera_idx"_a, "point_idx"_a, "xy"_a,
      "max_iterations"_a = BundleAdjustmentOptions().max_iterations,
      "initial_trust_region_radius"_a = BundleAdjustmentOptions().initial_trust_region_radius,
      "Projective bundle adjustment (Ceres) of cameras and homogeneous points on pixel "
      "reprojection error; the first camera is held fixed. initial_trust_region_radius is "
      "Levenberg–Marquardt's first trust region (large: nearly Gauss–Newton steps).");
  py::class_<ProjectiveReconstruction>(m, "ProjectiveReconstruction",
                                       "Cameras and homogeneous points up to one 4×4 H.")
      .def_readonly("cameras", &ProjectiveReconstruction::cameras)
      .def_readonly("registered", &ProjectiveReconstruction::registered)
      .def_property_readonly("points",
                             [](const ProjectiveReconstruction& r) { return ToRows(r.points); })
      .def_readonly("triangulated", &ProjectiveReconstruction::triangulated)
      .def_readonly("order", &ProjectiveReconstruction::order)
      .def_readonly("rms", &ProjectiveReconstruction::rms)
      .def_readonly("inlier", &ProjectiveReconstruction::inlier)
      .def_readonly("status", &ProjectiveReconstruction::status)
      .def_readonly("metric_from_views", &ProjectiveReconstruction::metric_from_views,
                    "views registered when the frame became metric (0: projective)");
  py::class_<IncrementalOptions>(m, "IncrementalOptions",
                                 "Options of reconstruct_projective (defaults from C++).")
      .def(py::init<>())
      .def_readwrite("min_resection_points", &IncrementalOptions::min_resection_points)
      .def_readwrite("min_inlier_ratio", &IncrementalOptions::min_inlier_ratio)
      .def_readwrite("min_registration_inliers", &IncrementalOptions::min_registration_inliers)
      .def_readwrite("min_initial_matches", &IncrementalOptions::min_initial_matches)
      .def_readwrite("bundle_adjust_each_view", &IncrementalOptions::bundle_adjust_each_view)
      .def_readwrite("max_iterations", &IncrementalOptions::max_iterations)
      .def_readwrite("outlier_threshold", &IncrementalOptions::outlier_threshold)
      .def_readwrite("final_huber_loss", &IncrementalOptions::final_huber_loss)
      .def_readwrite("local_ba_views", &IncrementalOptions::local_ba_views)
      .def_readwrite("local_ba_iterations", &IncrementalOptions::local_ba_iterations)
      .def_readwrite("global_ba_ratio", &IncrementalOptions::global_ba_ratio)
      .def_readwrite("ransac_local_optimization", &IncrementalOptions::ransac_local_optimization)
      .def_readwrite("growth_function_tolerance", &IncrementalOptions::growth_function_tolerance)
      .def_readwrite("function_tolerance", &IncrementalOptions::function_tolerance)
      .def_readwrite("final_function_tolerance", &IncrementalOptions::final_function_tolerance)
      .def_readwrite("ransac_confidence", &IncrementalOptions::ransac_confidence)
      .def_readwrite("ransac_min_iterations", &IncrementalOptions::ransac_min_iterations)
      .def_readwrite("ransac_max_iterations", &IncrementalOptions::ransac_max_iterations)
      .def_readwrite("max_initial_pair_candidates",
                     &IncrementalOptions::max_initial_pair_candidates)
      .def_readwrite("progress", &IncrementalOptions::progress,
                     "None, or a callable (stage: str, done: int, total: int).");
  // reconstruct_projective is bound with the metric hooks (self_calibration.cc).
  py::class_<TrackStatistics>(m, "TrackStatistics", "How build_tracks grew its tracks.")
      .def_readonly("matches", &TrackStatistics::matches, "distinct matches")
      .def_readonly("supported", &TrackStatistics::supported,
                    "matches closing at least one triangle")
      .def_readonly("refused", &TrackStatistics::refused,
                    "merges refused (two features of one view in one track)")
      .def_readonly("ambiguous", &TrackStatistics::ambiguous,
                    "components dropped: a refused match closing a triangle touched them")
      .def_readonly("ambiguous_features", &TrackStatistics::ambiguous_features)
      .def_readonly("tracks", &TrackStatistics::tracks)
      .def("__repr__", [](const TrackStatistics& t) {
        return "<TrackStatistics " + std::to_string(t.tracks) + " tracks from " +
               std::to_string(t.matches) + " matches, " + std::to_string(t.refused) +
               " merges refused>";
      });
  m.def(
      "build_tracks",
      [](const py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>& node_view,
         const py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>& matches,
         int min_length) {
        STRATVIEW_CHECK(node_view.ndim() == 1, "node_view must be 1-D");
        STRATVIEW_CHECK(matches.ndim() == 2 && matches.shape(1) == 2,
                        "matches must be (m, 2), got ndim " << matches.ndim());
        auto to_int = [](std::int64_t v, const char* what) {
          STRATVIEW_CHECK(
              v >= std::numeric_limits<int>::min() && v <= std::numeric_limits<int>::max(),
              what << " value " << v << " out of range");
          return static_cast<int>(v);
        };
        std::vector<int> views(node_view.shape(0));
        for (py::ssize_t i = 0; i < node_view.shape(0); ++i)
          views[i] = to_int(node_view.at(i), "node_view");
        std::vector<std::pair<int, int>> m2(matches.shape(0));
        for (py::ssize_t k = 0; k < matches.shape(0); ++k)
          m2[k] = {to_int(matches.at(k, 0), "matches"), to_int(matches.at(k, 1), "matches")};
        TrackStatistics st;
        std::vector<std::vector<int>> tracks;
        {
          py::gil_scoped_release release;
          tracks = BuildTracks(views, m2, min_length, &st);
        }
        py::list out;
        for (const auto& t : tracks)
          out.append(
              py::array_t<std::int64_t>(static_cast<py::ssize_t>(t.size()),
                                        std::vector<std::int64_t>(t.begin(), t.end()).data()));
        return py::make_tuple(out, st);
      },
      "node_view"_a, "matches"_a, "min_length"_a = 2,
      "Feature tracks from pairwise matches (nodes = features, node_view[i] the view of node "
      "i; matches an (m, 2) array of node pairs): matches merged in order of decreasing "
      "support (triangles they close), a merge that would put two features of one view in one "
      "track refused, and both tracks of a refused match that closes a triangle dropped "
      "(repeated structure). Returns (tracks — sorted node arrays ordered by first node —, "
      "TrackStatistics). ValueError for a node out of range, a match within one view, "
      "min_length < 2.");
  m.def(
      "reprojection_error",
      [](const py::object& Ps, const Array& xs, const Array& X) {
        return ReprojectionError(ToCameras(Ps, "Ps"), ToPoints2D(xs, "xs"), ToVec4(X, "X"));
      },
      "Ps"_a, "xs"_a, "X"_a, "RMS reprojection error (pixels) of X.");
}

}  // namespace stratview::python
