"""
stratview: stratified (projective → affine → metric) multi-view geometry.

Conventions: cameras are 3×4 arrays P = [P | p] with x ∼ P X; x2ᵀ F x1 = 0; e1, e2 are the
epipoles in images 1 and 2 (F e1 = 0, Fᵀ e2 = 0); the canonical first camera is [I | 0].
Equation numbers refer to Luong & Viéville 1996 (seed 000) and Hartley 1994 (seed 001).
Bad input raises ValueError naming the problem.
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import typing
__all__: list[str] = ['AbsolutePose', 'AbsolutePoseOptions', 'AbsolutePoseResult', 'BundleAdjustmentResult', 'CalibratedPlane', 'CalibrationCandidate', 'CalibrationOptions', 'CalibrationOutcome', 'CalibrationResult', 'CalibrationSequence', 'CameraClassOptions', 'CameraDecomposition', 'CameraModel', 'CanonicalAffineNView', 'CanonicalAffinePair', 'CanonicalDisplacementNView', 'CanonicalEuclideanNView', 'CanonicalEuclideanPair', 'CanonicalNView', 'CanonicalProjectivePair', 'CanonicalRelativeAffinePair', 'CanonicalUnimodularNView', 'ChiralitySigns', 'DualQuadricOutcome', 'DualQuadricResult', 'EssentialDecomposition', 'FocalCandidate', 'FocalSweepOptions', 'FourLineResult', 'IncrementalMetricOptions', 'IncrementalOptions', 'KruppaResult', 'MetricBundleOptions', 'MetricBundleResult', 'MetricUpgrade', 'ModulusSolution', 'NormalizedAffine', 'ParameterCount', 'PlaneAtInfinityOptions', 'PlaneCandidate', 'ProjectiveReconstruction', 'QuasiAffineCheck', 'QueryOptions', 'QueryResult', 'Random', 'RecognitionMatch', 'SelfCalibrationOptions', 'SelfCalibrationResult', 'SelfCalibrationStatus', 'StageReport', 'StratifiedFactorization', 'StratifiedPlane', 'ThreeViewProjective', 'ThreeViewReconstruction', 'TrackStatistics', 'UnimodularPair', 'VggDataset', 'affine_epipole_ratios', 'affine_plane_vector', 'affine_to_metric', 'angle', 'build_tracks', 'bundle_adjust_metric', 'bundle_adjust_metric_with', 'bundle_adjust_projective', 'butterfly_invariant', 'butterfly_invariant_3d', 'calibrate_from_infinity_homographies', 'calibrate_kruppa', 'camera_from_fundamentals', 'camera_model_from_name', 'cameras_from_fundamental', 'cameras_from_fundamental_graph', 'canonical_affine', 'canonical_affine_n_view', 'canonical_displacement_n_view', 'canonical_euclidean', 'canonical_euclidean_n_view', 'canonical_frame', 'canonical_projective', 'canonical_projective_n_view', 'canonical_relative_affine', 'canonical_unimodular_n_view', 'check_fundamental', 'check_quasi_affine', 'chirality_signs', 'classify_camera', 'classify_transform', 'cofactor', 'cofactor_centre', 'compatibility_residual', 'compose_affine', 'compose_camera', 'compose_euclidean', 'compose_projective', 'compose_unimodular', 'conic_line_invariant', 'conic_point_invariant', 'coplanarity_test', 'cross_ratio', 'cross_ratio_j', 'cross_ratio_of_lines', 'decompose_camera', 'distort', 'dual_conic', 'dual_fundamental', 'enforce_rank2', 'epipolar_projection', 'epipolar_projection_from_projections', 'epipolar_transfer', 'epipoles', 'essential_candidates', 'essential_decompose', 'essential_from_fundamental', 'essential_from_motion', 'estimate_absolute_pose', 'estimate_homography', 'estimate_transform', 'estimate_trifocal_tensor', 'factorize_fundamental', 'factorize_stratified', 'feature_points', 'finite_camera_defect', 'first_epipole', 'fit_conic', 'five_line_invariants', 'five_point_canonical_order', 'five_point_invariants', 'focal_sweep', 'four_line_invariants', 'four_line_invariants_two_view', 'four_line_transversals', 'four_points_one_line_invariant', 'four_points_one_line_invariant_3d', 'fundamental_eight_point', 'fundamental_from_essential', 'fundamental_from_projections', 'group_code', 'group_code_box', 'homography_from_fundamental_and_points', 'homography_from_plane', 'homography_from_plane_vector', 'homography_transfer_rms', 'image_of_absolute_conic', 'infinity_homography', 'infinity_homography_average', 'infinity_homography_from_far_points', 'infinity_homography_from_plane_vector', 'infinity_homography_from_vanishing_points', 'infinity_homography_moduli', 'infinity_homography_moduli_spread', 'intrinsics_from_kruppa', 'is_compatible_homography', 'is_finite_camera', 'is_non_singular_homography', 'j_invariant', 'kruppa_from_intrinsics', 'kruppa_residual', 'length_ratio', 'line_from_two_views', 'line_plane_intersection_two_view', 'line_through', 'load_vgg_dataset', 'locate_plane_at_infinity_modulus', 'meet', 'metric_focal_uncertainty', 'midpoint', 'moduli_suggest_equal_intrinsics', 'modulus_residual', 'normalized_affine', 'optical_center', 'optical_center_homogeneous', 'p3p', 'parallel_length_ratio', 'plane_at_infinity_from_calibration', 'plane_at_infinity_from_homography', 'plane_at_infinity_vector', 'plane_homography_from_projections', 'plane_vector', 'predict_point_from_cameras', 'projective_to_affine', 'propagate_calibration', 'propagate_infinity_homography', 'pure_translation_residual', 'reconstruct_projective', 'relative_affine_cameras', 'relative_error_up_to_scale', 'relative_motion', 'reprojection_error', 'resect_camera', 'sampson_distance', 'second_epipole', 'self_calibrate', 'self_calibrate_dual_quadric', 'six_point_invariants', 'six_point_invariants_two_view', 'six_points_gros_quan_invariants', 'six_points_gros_quan_invariants_3d', 'skew', 'space_feature_points', 'stratify_plane', 'swapped_epipolar_projection', 'swapped_fundamental', 'three_points_two_lines_invariants', 'three_points_two_lines_invariants_3d', 'three_view_from_fundamentals', 'three_view_projective', 'transform_between_camera_pairs', 'transform_camera', 'transform_conic', 'transform_line', 'transform_point', 'translation_ratios', 'triangulate', 'triangulate_canonical_pair', 'triangulate_points', 'triangulate_segment', 'trifocal_residual', 'trifocal_tensor', 'trifocal_tensor_residual', 'trifocal_transfer', 'two_conic_invariants', 'undistort', 'unimodular', 'update_calibration', 'upgrade_constant_intrinsics', 'upgrade_with_plane_at_infinity', 'volume_ratio']
class Random:
    """
    Seeded random geometry (std::mt19937_64): cameras λ A [R | T] looking at the origin from 4–8 units, intrinsics, rotations, space homographies.
    """
    def __init__(self, seed: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def camera(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 4]"]:
        """
        A random finite camera (3×4) with random intrinsics.
        """
    def camera_with_intrinsics(self, A: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 4]"]:
        ...
    def intrinsics(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        """
        Random upper-triangular A with A[2,2] = 1.
        """
    def point_near_origin(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        """
        A point of [-1, 1]³, homogeneous.
        """
    def rotation(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        """
        A uniformly distributed rotation.
        """
    def space_affinity(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        """
        A random affine 4×4 [M V; 0 μ].
        """
    def space_homography(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        """
        A well-conditioned random 4×4 H.
        """
class CameraDecomposition:
    """
    P = scale · A [R | T] (seed 000 eq. 6); center = −Rᵀ T.
    """
    def __repr__(self) -> str:
        ...
    @property
    def A(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        """
        intrinsics, upper triangular, A[2,2] = 1
        """
    @property
    def R(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        """
        world → camera rotation R_w
        """
    @property
    def T(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        world → camera translation T_w
        """
    @property
    def center(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        optical centre (3-vector)
        """
    @property
    def scale(self) -> float:
        """
        λ_w (sign of det P)
        """
class CameraClassOptions:
    """
    Tolerances of classify_camera.
    """
    def __init__(self) -> None:
        ...
    @property
    def aspect_tol(self) -> float:
        ...
    @aspect_tol.setter
    def aspect_tol(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def calibrated_tol(self) -> float:
        ...
    @calibrated_tol.setter
    def calibrated_tol(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def finite_tol(self) -> float:
        ...
    @finite_tol.setter
    def finite_tol(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def skew_tol(self) -> float:
        ...
    @skew_tol.setter
    def skew_tol(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class ParameterCount:
    """
    Parameter counts of a canonical decomposition.
    """
    @property
    def invariant(self) -> int:
        ...
    @property
    def total(self) -> int:
        ...
    @property
    def transform(self) -> int:
        ...
class CanonicalProjectivePair:
    """
    Table 2, projective level: P1 = first @ T, P2 = second @ T with first = [I | 0], second = [S | e_N].
    """
    parameters: typing.ClassVar[ParameterCount]
    @property
    def S(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        ...
    @property
    def T(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        ...
    @property
    def e_N(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def first(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 4]"]:
        ...
    @property
    def level(self) -> str:
        ...
    @property
    def second(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 4]"]:
        ...
class ThreeViewProjective:
    """
    seed 000 eq. (35)–(41) quantities of three cameras.
    """
    @property
    def S12(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        ...
    @property
    def S13(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        ...
    @property
    def S23(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        ...
    @property
    def beta1(self) -> float:
        ...
    @property
    def beta2(self) -> float:
        ...
    @property
    def e12(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def e21(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def e31(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def e32(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def e_N12(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def e_N21(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def e_N31(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def e_N32(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def gamma1(self) -> float:
        ...
    @property
    def q1(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def q2(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def q_N1(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def q_N2(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
class ThreeViewReconstruction:
    """
    Global projective representation of three views from their F's: P1 = [I | 0], P2 = [S12 | e_N21], P3 = [S13 − β1 e_N31 q_N1ᵀ | β1 e_N31].
    """
    @property
    def P1(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 4]"]:
        ...
    @property
    def P2(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 4]"]:
        ...
    @property
    def P3(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 4]"]:
        ...
    @property
    def S12(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        ...
    @property
    def S13(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        ...
    @property
    def beta1(self) -> float:
        ...
    @property
    def cameras(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 4]"]]:
        ...
    @property
    def e_N21(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def e_N31(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def f23_residual(self) -> float:
        ...
    @property
    def q_N1(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def trifocal_residual(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
class CanonicalNView:
    """
    Table 4: Ps[i] = cameras[i] @ T.
    """
    @property
    def T(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        ...
    @property
    def cameras(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 4]"]]:
        ...
    @property
    def level(self) -> str:
        ...
    @property
    def parameters(self) -> ParameterCount:
        ...
class BundleAdjustmentResult:
    @property
    def cameras(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 4]"]]:
        ...
    @property
    def final_rms(self) -> float:
        ...
    @property
    def initial_rms(self) -> float:
        ...
    @property
    def iterations(self) -> int:
        ...
    @property
    def points(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
class ProjectiveReconstruction:
    """
    Cameras and homogeneous points up to one 4×4 H.
    """
    @property
    def cameras(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 4]"]]:
        ...
    @property
    def inlier(self) -> list[bool]:
        ...
    @property
    def metric_from_views(self) -> int:
        """
        views registered when the frame became metric (0: projective)
        """
    @property
    def order(self) -> list[int]:
        ...
    @property
    def points(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def registered(self) -> list[bool]:
        ...
    @property
    def rms(self) -> float:
        ...
    @property
    def status(self) -> str:
        ...
    @property
    def triangulated(self) -> list[bool]:
        ...
class IncrementalOptions:
    """
    Options of reconstruct_projective (defaults from C++).
    """
    bundle_adjust_each_view: bool
    final_huber_loss: bool
    def __init__(self) -> None:
        ...
    @property
    def final_function_tolerance(self) -> float:
        ...
    @final_function_tolerance.setter
    def final_function_tolerance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def function_tolerance(self) -> float:
        ...
    @function_tolerance.setter
    def function_tolerance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def global_ba_ratio(self) -> float:
        ...
    @global_ba_ratio.setter
    def global_ba_ratio(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def growth_function_tolerance(self) -> float:
        ...
    @growth_function_tolerance.setter
    def growth_function_tolerance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def local_ba_iterations(self) -> int:
        ...
    @local_ba_iterations.setter
    def local_ba_iterations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def local_ba_views(self) -> int:
        ...
    @local_ba_views.setter
    def local_ba_views(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_initial_pair_candidates(self) -> int:
        ...
    @max_initial_pair_candidates.setter
    def max_initial_pair_candidates(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_iterations(self) -> int:
        ...
    @max_iterations.setter
    def max_iterations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def min_initial_matches(self) -> int:
        ...
    @min_initial_matches.setter
    def min_initial_matches(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def min_inlier_ratio(self) -> float:
        ...
    @min_inlier_ratio.setter
    def min_inlier_ratio(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def min_registration_inliers(self) -> int:
        ...
    @min_registration_inliers.setter
    def min_registration_inliers(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def min_resection_points(self) -> int:
        ...
    @min_resection_points.setter
    def min_resection_points(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def outlier_threshold(self) -> float:
        ...
    @outlier_threshold.setter
    def outlier_threshold(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def progress(self) -> collections.abc.Callable[[str, typing.SupportsInt | typing.SupportsIndex, typing.SupportsInt | typing.SupportsIndex], None]:
        """
        None, or a callable (stage: str, done: int, total: int).
        """
    @progress.setter
    def progress(self, arg0: collections.abc.Callable[[str, int, int], None]) -> None:
        ...
    @property
    def ransac_confidence(self) -> float:
        ...
    @ransac_confidence.setter
    def ransac_confidence(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def ransac_local_optimization(self) -> int:
        ...
    @ransac_local_optimization.setter
    def ransac_local_optimization(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def ransac_max_iterations(self) -> int:
        ...
    @ransac_max_iterations.setter
    def ransac_max_iterations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def ransac_min_iterations(self) -> int:
        ...
    @ransac_min_iterations.setter
    def ransac_min_iterations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class TrackStatistics:
    """
    How build_tracks grew its tracks.
    """
    def __repr__(self) -> str:
        ...
    @property
    def ambiguous(self) -> int:
        """
        components dropped: a refused match closing a triangle touched them
        """
    @property
    def ambiguous_features(self) -> int:
        ...
    @property
    def matches(self) -> int:
        """
        distinct matches
        """
    @property
    def refused(self) -> int:
        """
        merges refused (two features of one view in one track)
        """
    @property
    def supported(self) -> int:
        """
        matches closing at least one triangle
        """
    @property
    def tracks(self) -> int:
        ...
class NormalizedAffine:
    """
    seed 000 eq. 28–29: e_N, r∞N, L_N, ν_N and ‖e2‖.
    """
    @property
    def L_N(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def e_N(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def e_norm(self) -> float:
        ...
    @property
    def nu_N(self) -> float:
        ...
    @property
    def r_inf_N(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
class CanonicalAffinePair:
    """
    Table 2, affine level: P1 = first @ T, P2 = second @ T, first = [I | 0], second = [H_inf | e_N], T affine.
    """
    parameters: typing.ClassVar[ParameterCount]
    @property
    def H_inf(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        ...
    @property
    def T(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        ...
    @property
    def e_N(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def first(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 4]"]:
        ...
    @property
    def level(self) -> str:
        ...
    @property
    def second(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 4]"]:
        ...
class UnimodularPair:
    """
    (Q, s): P1 = kappa1 [I | 0] U, P2 = kappa2 [Q | s] U, det U[:3,:3] = 1.
    """
    @property
    def Q(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        ...
    @property
    def U(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        ...
    @property
    def kappa1(self) -> float:
        ...
    @property
    def kappa2(self) -> float:
        ...
    @property
    def s(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
class CanonicalAffineNView:
    """
    Table 4 affine: Ps[i] = cameras[i] @ T, cameras[i] = [H∞1i | β_i e_N i1].
    """
    @property
    def H_inf(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]]:
        ...
    @property
    def T(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        ...
    @property
    def beta(self) -> list[float]:
        ...
    @property
    def cameras(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 4]"]]:
        ...
    @property
    def e_N(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]]:
        ...
    @property
    def level(self) -> str:
        ...
    @property
    def parameters(self) -> ParameterCount:
        ...
class CanonicalUnimodularNView:
    """
    Table 4 unimodular: Ps[i] = cameras[i] @ T, cameras[i] = κ_i [Q_1i | s_i1].
    """
    @property
    def Q(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]]:
        ...
    @property
    def T(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        ...
    @property
    def cameras(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 4]"]]:
        ...
    @property
    def kappa(self) -> list[float]:
        ...
    @property
    def level(self) -> str:
        ...
    @property
    def parameters(self) -> ParameterCount:
        ...
    @property
    def s(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]]:
        ...
class CanonicalRelativeAffinePair:
    """
    §7.1: P1 = first @ T, P2 = second @ T, second = [H_Π | e_N].
    """
    @property
    def H_plane(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        ...
    @property
    def T(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        ...
    @property
    def T_plane(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        ...
    @property
    def e_N(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def first(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 4]"]:
        ...
    @property
    def second(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 4]"]:
        ...
class ChiralitySigns:
    """
    Signs σ_i, τ_j with σ_i τ_j (P_i X_j)₃ > 0 for the observations.
    """
    @property
    def camera(self) -> list[int]:
        ...
    @property
    def consistent(self) -> float:
        """
        share of the observations in front after the signs
        """
    @property
    def point(self) -> list[int]:
        """
        0 for a point without observations
        """
class QuasiAffineCheck:
    """
    Hartley's quasi-affine test of a plane at infinity.
    """
    @property
    def camera_violations(self) -> int:
        ...
    @property
    def consistent(self) -> float:
        ...
    @property
    def orientation(self) -> int:
        ...
    @property
    def point_violation_share(self) -> float:
        ...
    @property
    def point_violations(self) -> int:
        ...
    @property
    def points(self) -> int:
        """
        points counted (observed, no inconsistent observation)
        """
    @property
    def quasi_affine(self) -> bool:
        ...
class EssentialDecomposition:
    """
    E → (R, t) with cheirality.
    """
    @property
    def R(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        ...
    @property
    def num_in_front(self) -> int:
        ...
    @property
    def num_points(self) -> int:
        ...
    @property
    def t(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
class CanonicalEuclideanPair:
    """
    Table 2, Euclidean level: P1 = first @ T, P2 = second @ T with first = A1 [I | 0], second = scale_ratio · A2 [R | t], T a (scaled) similarity.
    """
    parameters: typing.ClassVar[ParameterCount]
    @property
    def A1(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        ...
    @property
    def A2(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        ...
    @property
    def R(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        ...
    @property
    def T(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        ...
    @property
    def baseline(self) -> float:
        ...
    @property
    def first(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 4]"]:
        ...
    @property
    def level(self) -> str:
        ...
    @property
    def scale_ratio(self) -> float:
        ...
    @property
    def second(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 4]"]:
        ...
    @property
    def t(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
class StratifiedFactorization:
    """
    seed 000 eq. (50): projective T = scale · T_P @ T_A @ D @ Lambda.
    """
    def product(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        ...
    @property
    def D(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        ...
    @property
    def Lambda(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        ...
    @property
    def T_A(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        ...
    @property
    def T_P(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        ...
    @property
    def scale(self) -> float:
        ...
class StratifiedPlane:
    """
    §6.2 table: r_Π, ν_Π, n/d.
    """
    @property
    def n_over_d(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def nu(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def r(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
class CalibrationCandidate:
    @property
    def A(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        ...
    @property
    def K(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        ...
    @property
    def degenerate(self) -> bool:
        ...
    @property
    def reason(self) -> str:
        ...
    @property
    def residual(self) -> float:
        ...
class CalibrationOutcome:
    """
    Outcome of K = H K Hᵀ (CalibrationResult.status says it in words).
    
    Members:
    
      ok
    
      one_parameter_family
    
      pure_translation
    
      underconstrained
    
      no_valid_root
    """
    __members__: typing.ClassVar[dict[str, CalibrationOutcome]]
    no_valid_root: typing.ClassVar[CalibrationOutcome]
    ok: typing.ClassVar[CalibrationOutcome]
    one_parameter_family: typing.ClassVar[CalibrationOutcome]
    pure_translation: typing.ClassVar[CalibrationOutcome]
    underconstrained: typing.ClassVar[CalibrationOutcome]
    @typing.overload
    def __eq__(self, other: CalibrationOutcome) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: CalibrationOutcome) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class CalibrationResult:
    """
    candidates (non-degenerate first, by residual), best, family, status.
    """
    @property
    def best(self) -> typing.Any:
        ...
    @property
    def candidates(self) -> list[CalibrationCandidate]:
        ...
    @property
    def family(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]]:
        ...
    @property
    def outcome(self) -> CalibrationOutcome:
        ...
    @property
    def status(self) -> str:
        ...
class MetricBundleResult:
    def project(self, camera: typing.SupportsInt | typing.SupportsIndex, X: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        """
        Pixel image of a Euclidean point in a camera of the fit (lens distortion included).
        """
    @property
    def A(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]]:
        ...
    @property
    def R(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]]:
        ...
    @property
    def cameras(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 4]"]]:
        ...
    @property
    def cost(self) -> float:
        ...
    @property
    def distortion(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]]:
        ...
    @property
    def final_rms(self) -> float:
        ...
    @property
    def initial_rms(self) -> float:
        ...
    @property
    def iterations(self) -> int:
        ...
    @property
    def points(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def t(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]]:
        ...
class AbsolutePose:
    """
    X_cam = R X + t (R world → camera).
    """
    @typing.overload
    def __init__(self) -> None:
        ...
    @typing.overload
    def __init__(self, R: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], t: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> None:
        ...
    @property
    def R(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        ...
    @R.setter
    def R(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 3]"]) -> None:
        ...
    @property
    def t(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @t.setter
    def t(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
class AbsolutePoseOptions:
    refine: bool
    def __init__(self) -> None:
        ...
    def check(self) -> None:
        """
        ValueError for invalid options.
        """
    @property
    def confidence(self) -> float:
        ...
    @confidence.setter
    def confidence(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_error(self) -> float:
        """
        inlier threshold, pixels
        """
    @max_error.setter
    def max_error(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_iterations(self) -> int:
        ...
    @max_iterations.setter
    def max_iterations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def min_iterations(self) -> int:
        ...
    @min_iterations.setter
    def min_iterations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class AbsolutePoseResult:
    @property
    def R(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        ...
    @property
    def inlier(self) -> list[bool]:
        ...
    @property
    def iterations(self) -> int:
        ...
    @property
    def num_inliers(self) -> int:
        ...
    @property
    def pose(self) -> AbsolutePose:
        ...
    @property
    def rms(self) -> float:
        ...
    @property
    def t(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
class PlaneAtInfinityOptions:
    trust_initial_planes: bool
    def __init__(self) -> None:
        ...
    @property
    def accept_residual(self) -> float:
        ...
    @accept_residual.setter
    def accept_residual(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_candidates(self) -> int:
        ...
    @max_candidates.setter
    def max_candidates(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_moduli_ratio(self) -> float:
        ...
    @max_moduli_ratio.setter
    def max_moduli_ratio(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_search_views(self) -> int:
        ...
    @max_search_views.setter
    def max_search_views(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_starts_without_plane(self) -> int:
        ...
    @max_starts_without_plane.setter
    def max_starts_without_plane(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def min_starts_noisy(self) -> int:
        ...
    @min_starts_noisy.setter
    def min_starts_noisy(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def num_starts(self) -> int:
        ...
    @num_starts.setter
    def num_starts(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def seed(self) -> int:
        ...
    @seed.setter
    def seed(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def stop_after_solutions(self) -> int:
        ...
    @stop_after_solutions.setter
    def stop_after_solutions(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class PlaneCandidate:
    @property
    def hits(self) -> int:
        ...
    @property
    def plane(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        ...
    @property
    def residual(self) -> float:
        ...
class ModulusSolution:
    @property
    def candidates(self) -> list[PlaneCandidate]:
        ...
    @property
    def plane(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        ...
    @property
    def residual(self) -> float:
        ...
    @property
    def starts_converged(self) -> int:
        ...
    @property
    def starts_tried(self) -> int:
        ...
    @property
    def starts_unequal_moduli(self) -> int:
        ...
    @property
    def status(self) -> str:
        ...
class MetricUpgrade:
    """
    cameras = Ps[i] @ H (metric up to similarity), A per view, status.
    """
    @property
    def A(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]]:
        ...
    @property
    def H(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        ...
    @property
    def calibration(self) -> CalibrationResult:
        ...
    @property
    def cameras(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 4]"]]:
        ...
    @property
    def plane_at_infinity(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        ...
    @property
    def status(self) -> str:
        ...
class CanonicalEuclideanNView:
    """
    Table 4 Euclidean: Ps[i] = cameras[i] @ T.
    """
    @property
    def A(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]]:
        ...
    @property
    def R(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]]:
        ...
    @property
    def T(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        ...
    @property
    def alpha(self) -> list[float]:
        ...
    @property
    def cameras(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 4]"]]:
        ...
    @property
    def level(self) -> str:
        ...
    @property
    def parameters(self) -> ParameterCount:
        ...
    @property
    def t(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]]:
        ...
class CanonicalDisplacementNView:
    """
    Table 4 displacement: Ps[i] = cameras[i] @ T = ρ_i A_i [R_1i | T_1i] @ T.
    """
    @property
    def A(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]]:
        ...
    @property
    def R(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]]:
        ...
    @property
    def T(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        ...
    @property
    def cameras(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 4]"]]:
        ...
    @property
    def level(self) -> str:
        ...
    @property
    def parameters(self) -> ParameterCount:
        ...
    @property
    def scale(self) -> list[float]:
        ...
    @property
    def translation(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]]:
        ...
class DualQuadricOutcome:
    """
    Outcome of the linear dual quadric (DualQuadricResult.status says why in words).
    
    Members:
    
      ok
    
      approximate
    
      too_few_views
    
      degenerate
    """
    __members__: typing.ClassVar[dict[str, DualQuadricOutcome]]
    approximate: typing.ClassVar[DualQuadricOutcome]
    degenerate: typing.ClassVar[DualQuadricOutcome]
    ok: typing.ClassVar[DualQuadricOutcome]
    too_few_views: typing.ClassVar[DualQuadricOutcome]
    @typing.overload
    def __eq__(self, other: DualQuadricOutcome) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: DualQuadricOutcome) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class DualQuadricResult:
    """
    Q (rank 3, PSD), H (metric cameras Ps[i] @ H), plane_at_infinity, A per view.
    """
    @property
    def A(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]]:
        ...
    @property
    def H(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        ...
    @property
    def Q(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        ...
    @property
    def cameras(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 4]"]]:
        ...
    @property
    def condition(self) -> float:
        ...
    @property
    def eigenvalues(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        ...
    @property
    def outcome(self) -> DualQuadricOutcome:
        ...
    @property
    def plane_at_infinity(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        ...
    @property
    def residual(self) -> float:
        ...
    @property
    def status(self) -> str:
        ...
class KruppaResult:
    @property
    def A(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        ...
    @property
    def iterations(self) -> int:
        ...
    @property
    def residual(self) -> float:
        ...
    @property
    def status(self) -> str:
        ...
class CalibrationSequence:
    """
    A per view, changed flags, moduli_equal flags, segments.
    """
    @property
    def A(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]]:
        ...
    @property
    def changed(self) -> list[bool]:
        ...
    @property
    def moduli_equal(self) -> list[bool]:
        ...
    @property
    def segments(self) -> list[int]:
        ...
class CalibratedPlane:
    @property
    def plane(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        ...
    @property
    def residual(self) -> float:
        ...
class FocalSweepOptions:
    def __init__(self) -> None:
        ...
    @property
    def max_candidates(self) -> int:
        ...
    @max_candidates.setter
    def max_candidates(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_focal(self) -> float:
        ...
    @max_focal.setter
    def max_focal(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_views(self) -> int:
        ...
    @max_views.setter
    def max_views(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def min_focal(self) -> float:
        ...
    @min_focal.setter
    def min_focal(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def principal_point(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        ...
    @principal_point.setter
    def principal_point(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"]) -> None:
        ...
    @property
    def scale(self) -> float:
        ...
    @scale.setter
    def scale(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def steps(self) -> int:
        ...
    @steps.setter
    def steps(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class FocalCandidate:
    @property
    def focal(self) -> float:
        ...
    @property
    def plane(self) -> CalibratedPlane:
        ...
class CameraModel:
    """
    Camera models of the metric stage (COLMAP's names).
    
    Members:
    
      SIMPLE_PINHOLE
    
      PINHOLE
    
      SIMPLE_RADIAL
    
      RADIAL
    
      OPENCV
    """
    OPENCV: typing.ClassVar[CameraModel]
    PINHOLE: typing.ClassVar[CameraModel]
    RADIAL: typing.ClassVar[CameraModel]
    SIMPLE_PINHOLE: typing.ClassVar[CameraModel]
    SIMPLE_RADIAL: typing.ClassVar[CameraModel]
    __members__: typing.ClassVar[dict[str, CameraModel]]
    @typing.overload
    def __eq__(self, other: CameraModel) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: CameraModel) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class CalibrationOptions:
    square_pixels: bool
    zero_skew: bool
    def __init__(self) -> None:
        ...
    @property
    def family_dimension(self) -> int:
        ...
    @family_dimension.setter
    def family_dimension(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_residual(self) -> float:
        ...
    @max_residual.setter
    def max_residual(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def null_space_tol(self) -> float:
        ...
    @null_space_tol.setter
    def null_space_tol(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def principal_point(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"] | None:
        ...
    @principal_point.setter
    def principal_point(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"] | None) -> None:
        ...
class MetricBundleOptions:
    refine_aspect: bool
    refine_focal: bool
    refine_principal_point: bool
    refine_skew: bool
    shared_intrinsics: bool
    square_pixels: bool
    tangential: bool
    zero_skew: bool
    def __init__(self) -> None:
        ...
    @property
    def constant_views(self) -> list[int]:
        ...
    @constant_views.setter
    def constant_views(self, arg0: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex]) -> None:
        ...
    @property
    def dense_schur_max_cameras(self) -> int:
        ...
    @dense_schur_max_cameras.setter
    def dense_schur_max_cameras(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def focal_prior(self) -> float:
        ...
    @focal_prior.setter
    def focal_prior(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def focal_prior_sigma(self) -> float:
        ...
    @focal_prior_sigma.setter
    def focal_prior_sigma(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def function_tolerance(self) -> float:
        ...
    @function_tolerance.setter
    def function_tolerance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def huber_delta(self) -> float:
        ...
    @huber_delta.setter
    def huber_delta(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def initial_distortion(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]]:
        ...
    @initial_distortion.setter
    def initial_distortion(self, arg0: collections.abc.Sequence[typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 1]"]]) -> None:
        ...
    @property
    def initial_trust_region_radius(self) -> float:
        ...
    @initial_trust_region_radius.setter
    def initial_trust_region_radius(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def intrinsics_groups(self) -> list[int]:
        ...
    @intrinsics_groups.setter
    def intrinsics_groups(self, arg0: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex]) -> None:
        ...
    @property
    def max_iterations(self) -> int:
        ...
    @max_iterations.setter
    def max_iterations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def num_threads(self) -> int:
        ...
    @num_threads.setter
    def num_threads(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def prior_noise(self) -> float:
        ...
    @prior_noise.setter
    def prior_noise(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def radial_coefficients(self) -> int:
        ...
    @radial_coefficients.setter
    def radial_coefficients(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class SelfCalibrationOptions:
    """
    Options of the ladder; see the C++ header for every field.
    """
    bundle: MetricBundleOptions
    calibration: CalibrationOptions
    camera_model: CameraModel
    detect_intrinsics_changes: bool
    distortion_rung: bool
    focal_sweep: bool
    intrinsics: str
    metric_refine: bool
    model_ladder: bool
    modulus: PlaneAtInfinityOptions
    predict_rungs: bool
    projective_refine: bool
    def __init__(self) -> None:
        ...
    @property
    def calibration_points_per_view(self) -> int:
        ...
    @calibration_points_per_view.setter
    def calibration_points_per_view(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def change_rms_ratio(self) -> float:
        ...
    @change_rms_ratio.setter
    def change_rms_ratio(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def change_tol(self) -> float:
        ...
    @change_tol.setter
    def change_tol(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def coincident_centres_tol(self) -> float:
        ...
    @coincident_centres_tol.setter
    def coincident_centres_tol(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def focal_prior(self) -> float:
        ...
    @focal_prior.setter
    def focal_prior(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def focal_prior_sigma(self) -> float:
        ...
    @focal_prior_sigma.setter
    def focal_prior_sigma(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def focal_sweep_candidates(self) -> int:
        ...
    @focal_sweep_candidates.setter
    def focal_sweep_candidates(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def forward_motion_deg(self) -> float:
        ...
    @forward_motion_deg.setter
    def forward_motion_deg(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def hypotheses_refined(self) -> int:
        ...
    @hypotheses_refined.setter
    def hypotheses_refined(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_focal_uncertainty(self) -> float:
        ...
    @max_focal_uncertainty.setter
    def max_focal_uncertainty(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_hypotheses(self) -> int:
        ...
    @max_hypotheses.setter
    def max_hypotheses(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_metric_rms_ratio(self) -> float:
        ...
    @max_metric_rms_ratio.setter
    def max_metric_rms_ratio(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def metric_outlier_threshold(self) -> float:
        ...
    @metric_outlier_threshold.setter
    def metric_outlier_threshold(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def modulus_give_up_starts(self) -> int:
        ...
    @modulus_give_up_starts.setter
    def modulus_give_up_starts(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def near_critical_deg(self) -> float:
        ...
    @near_critical_deg.setter
    def near_critical_deg(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def plane_at_infinity(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"] | None:
        ...
    @plane_at_infinity.setter
    def plane_at_infinity(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 1]"] | None) -> None:
        ...
    @property
    def plane_at_infinity_self_calibrated(self) -> bool:
        """
        the given plane was self-calibrated from these views: a critical motion still makes the result critical
        """
    @plane_at_infinity_self_calibrated.setter
    def plane_at_infinity_self_calibrated(self, arg0: bool) -> None:
        ...
    @property
    def principal_points(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]]:
        ...
    @principal_points.setter
    def principal_points(self, arg0: collections.abc.Sequence[typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"]]) -> None:
        ...
    @property
    def pure_translation_tol(self) -> float:
        ...
    @pure_translation_tol.setter
    def pure_translation_tol(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def screen_iterations(self) -> int:
        ...
    @screen_iterations.setter
    def screen_iterations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def screen_points_per_view(self) -> int:
        ...
    @screen_points_per_view.setter
    def screen_points_per_view(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def small_rotation_deg(self) -> float:
        ...
    @small_rotation_deg.setter
    def small_rotation_deg(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def trust_region_radius(self) -> float:
        ...
    @trust_region_radius.setter
    def trust_region_radius(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def verified_modulus_starts(self) -> int:
        ...
    @verified_modulus_starts.setter
    def verified_modulus_starts(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class StageReport:
    def __repr__(self) -> str:
        ...
    @property
    def detail(self) -> str:
        ...
    @property
    def method(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def seconds(self) -> float:
        """
        wall time of the stage (from the end of the previous one)
        """
    @property
    def status(self) -> str:
        ...
    @property
    def values(self) -> dict:
        ...
class SelfCalibrationStatus:
    """
    Outcome of the self-calibration ladder (C API: SV_STATUS_*).
    
    Members:
    
      ok : the general camera model fitted
    
      near_critical : only a constrained model fitted, or the motion is nearly critical (cameras returned)
    
      critical : a critical motion: intrinsics undetermined
    
      failed : no camera model fits
    """
    __members__: typing.ClassVar[dict[str, SelfCalibrationStatus]]
    critical: typing.ClassVar[SelfCalibrationStatus]
    failed: typing.ClassVar[SelfCalibrationStatus]
    near_critical: typing.ClassVar[SelfCalibrationStatus]
    ok: typing.ClassVar[SelfCalibrationStatus]
    @typing.overload
    def __eq__(self, other: SelfCalibrationStatus) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: SelfCalibrationStatus) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class SelfCalibrationResult:
    """
    Metric cameras, A per view, H, points, status and the stage report.
    """
    def __repr__(self) -> str:
        ...
    def report(self) -> str:
        """
        The stage report as a Markdown table.
        """
    @property
    def A(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]]:
        ...
    @property
    def H(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        ...
    @property
    def calibration(self) -> CalibrationResult:
        ...
    @property
    def camera_model(self) -> CameraModel:
        ...
    @property
    def cameras(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 4]"]]:
        ...
    @property
    def critical_motion(self) -> str:
        ...
    @property
    def distortion(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]]:
        ...
    @property
    def fixed(self) -> list[str]:
        ...
    @property
    def focal_uncertainty(self) -> float:
        ...
    @property
    def inlier(self) -> list[bool]:
        ...
    @property
    def intrinsics(self) -> str:
        ...
    @property
    def intrinsics_changes(self) -> list[int]:
        ...
    @property
    def intrinsics_groups(self) -> list[int]:
        ...
    @property
    def metric_rms(self) -> float:
        ...
    @property
    def model_chosen(self) -> str:
        ...
    @property
    def plane_at_infinity(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        ...
    @property
    def points(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def principal_point_uncertainty(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        ...
    @property
    def projective_rms(self) -> float:
        ...
    @property
    def reason(self) -> str:
        ...
    @property
    def stages(self) -> list[StageReport]:
        ...
    @property
    def status(self) -> str:
        """
        'ok', 'near-critical', 'critical' or 'failed' (status_code: the enum)
        """
    @property
    def status_code(self) -> SelfCalibrationStatus:
        ...
    @property
    def unobservable(self) -> list[str]:
        ...
class IncrementalMetricOptions:
    """
    reconstruct_projective(metric=…): leave the projective stratum once upgrade_after_views views self-calibrate (status ok, one K) — calibrated resection and metric adjustments from then on, so that a long sequence cannot drift.
    """
    def __init__(self) -> None:
        ...
    def check(self) -> None:
        """
        ValueError for invalid options.
        """
    @property
    def pose(self) -> AbsolutePoseOptions:
        """
        calibrated resection (max_error used without an outlier threshold)
        """
    @pose.setter
    def pose(self, arg0: AbsolutePoseOptions) -> None:
        ...
    @property
    def principal_points(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]]:
        """
        principal-point priors: one, or one per view
        """
    @principal_points.setter
    def principal_points(self, arg0: collections.abc.Sequence[typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"]]) -> None:
        ...
    @property
    def self_calibration(self) -> SelfCalibrationOptions:
        """
        the ladder run on the registered set (constant intrinsics, pinhole)
        """
    @self_calibration.setter
    def self_calibration(self, arg0: SelfCalibrationOptions) -> None:
        ...
    @property
    def upgrade_after_views(self) -> int:
        ...
    @upgrade_after_views.setter
    def upgrade_after_views(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def upgrade_points_per_view(self) -> int:
        ...
    @upgrade_points_per_view.setter
    def upgrade_points_per_view(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class VggDataset:
    """
    A VGG multi-view dataset (cameras, corners, tracks, p3d).
    """
    @property
    def cameras(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 4]"]]:
        ...
    @property
    def corners(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]]:
        ...
    @property
    def line_tracks(self) -> typing.Annotated[numpy.typing.NDArray[numpy.int32], "[m, n]"]:
        """
        (L, V) line index per view, −1 where unseen
        """
    @property
    def lines(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]]:
        """
        per view, (L, 4) segments x0 y0 x1 y1
        """
    @property
    def points(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def segments3d(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        (L, 6) l3d segments
        """
    @property
    def tracks(self) -> typing.Annotated[numpy.typing.NDArray[numpy.int32], "[m, n]"]:
        """
        (P, V) corner index per view, −1 where unseen
        """
    @property
    def view_names(self) -> list[str]:
        ...
class FourLineResult:
    """
    Eq. (22) and the §11.3 configuration.
    """
    def __repr__(self) -> str:
        ...
    @property
    def configuration(self) -> str:
        ...
    @property
    def degenerate(self) -> bool:
        ...
    @property
    def description(self) -> str:
        ...
    @property
    def invariant(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def meet(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        ...
class RecognitionMatch:
    """
    One recognised model: name, score (log LR), transform, accepted.
    """
    def __getstate__(self) -> tuple[str, str, float, typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 4]"], bool, int, int, int]:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def _with_acceptance(self, accepted: bool) -> RecognitionMatch:
        """
        A copy with `accepted` set (the acceptance of a merged sharded answer).
        """
    @property
    def accepted(self) -> bool:
        ...
    @property
    def inliers(self) -> int:
        ...
    @property
    def kind(self) -> str:
        ...
    @property
    def model_points(self) -> int:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def score(self) -> float:
        ...
    @property
    def transform(self) -> typing.Any:
        """
        plane: the 3×3 homography model → query; space: the 3×4 camera P0·T projecting the model into the query's first view
        """
    @property
    def transform3d(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        """
        space: the 4×4 map model → query frame
        """
    @property
    def votes(self) -> int:
        ...
class QueryOptions:
    """
    Options of InvariantIndex.query (defaults are the C++ ones; see recognition/index.h).
    """
    homography_pose: bool
    def __init__(self) -> None:
        ...
    def check(self) -> None:
        """
        ValueError for an option out of its range
        """
    @property
    def accept_log_lr(self) -> float:
        ...
    @accept_log_lr.setter
    def accept_log_lr(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def affine_deviation(self) -> float:
        ...
    @affine_deviation.setter
    def affine_deviation(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def code_vote_limits(self) -> list[float]:
        ...
    @code_vote_limits.setter
    def code_vote_limits(self, arg0: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex]) -> None:
        ...
    @property
    def detection_probability(self) -> float:
        ...
    @detection_probability.setter
    def detection_probability(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def inlier_px(self) -> float:
        ...
    @inlier_px.setter
    def inlier_px(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_hits_per_code(self) -> int:
        ...
    @max_hits_per_code.setter
    def max_hits_per_code(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_hypotheses_per_model(self) -> int:
        ...
    @max_hypotheses_per_model.setter
    def max_hypotheses_per_model(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_models(self) -> int:
        ...
    @max_models.setter
    def max_models(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_votes_per_code(self) -> int:
        ...
    @max_votes_per_code.setter
    def max_votes_per_code(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def min_points(self) -> int:
        ...
    @min_points.setter
    def min_points(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def min_vote_weight(self) -> float:
        ...
    @min_vote_weight.setter
    def min_vote_weight(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def query_neighbours(self) -> int:
        ...
    @query_neighbours.setter
    def query_neighbours(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def stage(self) -> str:
        """
        'full' (default), 'census' or 'votes': the stages of a sharded query
        """
    @stage.setter
    def stage(self, arg1: str) -> None:
        ...
    @property
    def tolerance_sigmas(self) -> float:
        ...
    @tolerance_sigmas.setter
    def tolerance_sigmas(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def top_k(self) -> int:
        ...
    @top_k.setter
    def top_k(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class QueryResult:
    @property
    def candidates(self) -> int:
        ...
    @property
    def code_distances(self) -> list[list[float]]:
        ...
    @property
    def code_hits(self) -> list[int]:
        ...
    @property
    def hypotheses(self) -> int:
        ...
    @property
    def matches(self) -> list[RecognitionMatch]:
        ...
    @property
    def model_votes(self) -> list[tuple[str, float]]:
        ...
    @property
    def query_codes(self) -> int:
        ...
    @property
    def status(self) -> str:
        ...
    @property
    def uninformative_codes(self) -> int:
        ...
class _InvariantIndex:
    @staticmethod
    def load(path: str) -> _InvariantIndex:
        ...
    def __init__(self, kind: str = 'plane', level: str = 'projective', neighbours: typing.SupportsInt | typing.SupportsIndex = 0, sigma: typing.SupportsFloat | typing.SupportsIndex = 1.0, structure: str = 'kdtree', group: typing.SupportsInt | typing.SupportsIndex = 0, local_affine: bool = True) -> None:
        ...
    def add_model(self, name: str, points: typing.Any) -> None:
        ...
    def build(self) -> None:
        ...
    def candidates(self, code: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], tolerance: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], closest: typing.SupportsInt | typing.SupportsIndex = 0, max_hits: typing.SupportsInt | typing.SupportsIndex = 0) -> list[int]:
        """
        Indices of the stored codes inside code ± tolerance (the raw look-up); with closest > 0 only that many, closest first in the tolerance-scaled distance; none when the box holds more than max_hits (> 0) codes.
        """
    def candidates_in_box(self, code: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], lo: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], hi: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], closest: typing.SupportsInt | typing.SupportsIndex = 0, max_hits: typing.SupportsInt | typing.SupportsIndex = 0) -> list[int]:
        """
        Indices of the stored codes inside the box [lo, hi] about code (a query group's box: group_code_box); closest first in the distance scaled by the larger half-width per dimension.
        """
    def query(self, points: typing.Any, options: QueryOptions) -> QueryResult:
        ...
    def query_space(self, points: typing.Any, cameras: typing.Any, observations: typing.Any, options: QueryOptions) -> QueryResult:
        """
        Space index: points (N, 3|4) in the frame of the level, cameras (3×4 each) and per camera (N, 2) observations, NaN where a camera does not see a point.
        """
    def save(self, path: str) -> None:
        ...
    def stored_code(self, i: typing.SupportsInt | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        The i-th stored code (look-up order).
        """
    @property
    def built(self) -> bool:
        ...
    @property
    def group(self) -> int:
        ...
    @property
    def kind(self) -> str:
        ...
    @property
    def level(self) -> str:
        ...
    @property
    def local_affine(self) -> bool:
        ...
    @property
    def memory_bytes(self) -> int:
        ...
    @property
    def model_names(self) -> list[str]:
        ...
    @property
    def neighbours(self) -> int:
        ...
    @property
    def num_codes(self) -> int:
        ...
    @property
    def num_models(self) -> int:
        ...
    @property
    def sigma(self) -> float:
        ...
    @property
    def structure(self) -> str:
        ...
def _point_invariants(points: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], level: str, known: str, plane_at_infinity: typing.Any = None, sigma: typing.Any = None, cov: typing.Any = None) -> dict:
    ...
def _transfer_by_reconstruction(P1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], P2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], ref1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], ref2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], ref3: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], min_conditioning: typing.SupportsFloat | typing.SupportsIndex = 0.001) -> dict:
    ...
def affine_epipole_ratios(H23: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], e_N21: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], e_N31: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], e_N32: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
    """
    (β1, β2) with β1 e_N31 = H∞23 e_N21 + β2 e_N32 (eq. 48), least squares.
    """
def affine_plane_vector(P1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], P2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], plane: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
    """
    ν_Π with H_Π = H∞ + e2 ν_Πᵀ (seed 000 eq. 55); plane πᵀX = 0.
    """
def affine_to_metric(A1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
    """
    T_A = [A1 0; 0 1]: cameras P ↦ P T_A, points X ↦ T_A⁻¹ X.
    """
def angle(points: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], vertex: typing.SupportsInt | typing.SupportsIndex, a: typing.SupportsInt | typing.SupportsIndex, b: typing.SupportsInt | typing.SupportsIndex, known: str = 'projective') -> float:
    """
    The angle a–vertex–b in radians: similarity.
    """
def build_tracks(node_view: typing.Annotated[numpy.typing.ArrayLike, numpy.int64], matches: typing.Annotated[numpy.typing.ArrayLike, numpy.int64], min_length: typing.SupportsInt | typing.SupportsIndex = 2) -> tuple[list, TrackStatistics]:
    """
    Feature tracks from pairwise matches (nodes = features, node_view[i] the view of node i; matches an (m, 2) array of node pairs): matches merged in order of decreasing support (triangles they close), a merge that would put two features of one view in one track refused, and both tracks of a refused match that closes a triangle dropped (repeated structure). Returns (tracks — sorted node arrays ordered by first node —, TrackStatistics). ValueError for a node out of range, a match within one view, min_length < 2.
    """
def bundle_adjust_metric(Ps: typing.Any, X: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], camera_idx: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], point_idx: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], xy: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], shared_intrinsics: bool = True, refine_focal: bool = True, refine_aspect: bool = True, square_pixels: bool = False, refine_principal_point: bool = True, refine_skew: bool = False, zero_skew: bool = False, huber_delta: typing.SupportsFloat | typing.SupportsIndex = 0.0, max_iterations: typing.SupportsInt | typing.SupportsIndex = 100, function_tolerance: typing.SupportsFloat | typing.SupportsIndex = 1e-06, initial_trust_region_radius: typing.SupportsFloat | typing.SupportsIndex = 10000.0) -> MetricBundleResult:
    """
    Metric bundle adjustment (Ceres): A shared or per view with a choice of free parameters (f; aspect (fx, fy) unless square_pixels; principal point; skew), angle-axis poses (first fixed), Huber loss if huber_delta > 0; pixel RMS before/after. Stops after max_iterations or when a step changes the cost by less than function_tolerance of it; initial_trust_region_radius is Levenberg–Marquardt's first trust region (large: nearly Gauss–Newton steps).
    """
def bundle_adjust_metric_with(Ps: typing.Any, X: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], camera_idx: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], point_idx: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], xy: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], options: MetricBundleOptions) -> MetricBundleResult:
    """
    Metric bundle adjustment with every MetricBundleOptions field (intrinsics groups, lens distortion, focal prior, …).
    """
def bundle_adjust_projective(Ps: typing.Any, X: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], camera_idx: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], point_idx: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], xy: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], max_iterations: typing.SupportsInt | typing.SupportsIndex = 100, initial_trust_region_radius: typing.SupportsFloat | typing.SupportsIndex = 10000.0) -> BundleAdjustmentResult:
    """
    Projective bundle adjustment (Ceres) of cameras and homogeneous points on pixel reprojection error; the first camera is held fixed. initial_trust_region_radius is Levenberg–Marquardt's first trust region (large: nearly Gauss–Newton steps).
    """
def butterfly_invariant(x: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], sigma: typing.Any = None, cov: typing.Any = None) -> typing.Any:
    """
    §9.1 from one image: x1, x2 on the hinge, x3, x4 on one wing, x5, x6 on the other (6×2 or 6×3).
    """
def butterfly_invariant_3d(X: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> float:
    """
    §9.1 in space (6×3 or 6×4; the two wings must be planar).
    """
def calibrate_from_infinity_homographies(Hs: typing.Any, zero_skew: bool = False, square_pixels: bool = False, principal_point: typing.Any = None) -> CalibrationResult:
    """
    Constant intrinsics from infinity homographies: K = H K Hᵀ (eq. 63) solved linearly; a one-parameter family (one motion or parallel axes) is resolved by the constraints, every real root returned with degenerate ones flagged.
    """
def calibrate_kruppa(Fs: typing.Any, zero_skew: bool = True, square_pixels: bool = False, principal_point: typing.Any = None, initial_principal_point: typing.Any = None, initial_focal: typing.SupportsFloat | typing.SupportsIndex = 0.0, max_iterations: typing.SupportsInt | typing.SupportsIndex = 200) -> KruppaResult:
    """
    Constant intrinsics from fundamental matrices by the Kruppa equations (seed 001 §5), Ceres LM from a 1-D focal search.
    """
def camera_from_fundamentals(known: typing.Any, Fs: typing.Any) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 4]"]:
    """
    The camera P with F(known[i], P) ∼ Fs[i] (x_newᵀ F x_i = 0), direct linear method.
    """
def camera_model_from_name(name: str) -> CameraModel:
    """
    CameraModel from COLMAP's name (SIMPLE_PINHOLE, PINHOLE, SIMPLE_RADIAL, RADIAL, OPENCV); ValueError otherwise.
    """
def cameras_from_fundamental(F: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], a: typing.Any = None, scale: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 4]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 4]"]]:
    """
    (P1, P2) with P1 = [I | 0], P2 = [M + t aᵀ | scale·t] realizing F (seed 001 Prop. 4.6, Theorem 4.8: every realization has this form).
    """
def cameras_from_fundamental_graph(F: dict, num_views: typing.SupportsInt | typing.SupportsIndex) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 4]"]]:
    """
    N cameras from a dict {(i, j): F_ij} (i < j, x_jᵀ F_ij x_i = 0); P0 = [I | 0].
    """
def canonical_affine(P1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], P2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> CanonicalAffinePair:
    """
    Affine canonical decomposition (Table 2).
    """
def canonical_affine_n_view(Ps: typing.Any) -> CanonicalAffineNView:
    """
    Affine canonical decomposition of N cameras (Table 4, 11N − 12 + 12).
    """
def canonical_displacement_n_view(Ps: typing.Any) -> CanonicalDisplacementNView:
    """
    Displacement canonical decomposition of N cameras (Table 4, 11N − 6 + 6).
    """
def canonical_euclidean(P1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], P2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> CanonicalEuclideanPair:
    """
    Euclidean canonical decomposition (Table 2).
    """
def canonical_euclidean_n_view(Ps: typing.Any) -> CanonicalEuclideanNView:
    """
    Euclidean canonical decomposition of N cameras (Table 4, 11N − 7 + 7).
    """
def canonical_frame(X: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
    """
    §10.1: the 4×4 H with H x1..x4 = e1..e4 and H x5 ∼ (1, 1, 1, 1).
    """
def canonical_projective(P1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], P2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> CanonicalProjectivePair:
    """
    Projective canonical decomposition of two finite cameras (Table 2).
    """
def canonical_projective_n_view(Ps: typing.Any) -> CanonicalNView:
    """
    Projective canonical decomposition of N cameras (Table 4, 11N − 15 + 15).
    """
def canonical_relative_affine(P1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], P2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], plane: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> CanonicalRelativeAffinePair:
    """
    Canonical decomposition relative to the plane π (seed 000 §7.1).
    """
def canonical_unimodular_n_view(Ps: typing.Any) -> CanonicalUnimodularNView:
    """
    Unimodular (Q, s) canonical decomposition of N cameras (Table 4, 11(N − 1) + 11).
    """
def check_fundamental(F: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], rank_tol: typing.SupportsFloat | typing.SupportsIndex = 0.001) -> None:
    """
    ValueError unless F has rank 2.
    """
def check_quasi_affine(cameras: typing.Any, points: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], camera_idx: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], point_idx: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], xy: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], plane: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> QuasiAffineCheck:
    """
    Whether `plane` can be the plane at infinity of a frame with every observed point in front of its cameras (Hartley's chirality inequalities); the points and centres beyond it.
    """
def chirality_signs(cameras: typing.Any, points: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], camera_idx: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], point_idx: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], xy: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> ChiralitySigns:
    """
    Chirality-consistent signs of a projective reconstruction (breadth-first, then majority).
    """
def classify_camera(P: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], options: CameraClassOptions = ...) -> str:
    """
    Most specific class of seed 001 §2: 'general_projective', 'finite', 'zero_skew', 'pinhole' or 'calibrated'.
    """
def classify_transform(T: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], tol: typing.SupportsFloat | typing.SupportsIndex = 1e-09, allow_reflection: bool = False) -> str:
    """
    'euclidean', 'similarity', 'affine' or 'projective': the least-specific group of Table 1 containing T.
    """
def cofactor(M: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    cof(M) = det(M) M⁻ᵀ, with cof(M)[x]ₓy = [Mx]ₓMy (eq. 57).
    """
def cofactor_centre(P: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
    """
    C_k = (−1)^k det(P without column k): P C = 0, C₃ = −det M (Hartley's chirality).
    """
def compatibility_residual(H: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], F: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> float:
    """
    ‖HᵀF + FᵀH‖ / (‖H‖‖F‖) (seed 000 eq. 19).
    """
def compose_affine(H12: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], e21: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], H23: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], e32: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]]:
    """
    (H∞13, e31) = (H∞23 H∞12, H∞23 e21 + e32) (seed 000 eq. 33–34), scale-consistent inputs.
    """
def compose_camera(A: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], R: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], T: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], scale: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 4]"]:
    """
    scale · A [R | T].
    """
def compose_euclidean(R12: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], t12: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], R23: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], t23: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], alpha2: typing.SupportsFloat | typing.SupportsIndex) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]]:
    """
    (R13, α1 t13) = (R23 R12, R23 t12 + α2 t23) (seed 000 eq. 31–32).
    """
def compose_projective(S12: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], e_N21: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], S23: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], e_N32: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], beta2: typing.SupportsFloat | typing.SupportsIndex, q_N2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], gamma1: typing.SupportsFloat | typing.SupportsIndex, e_N12: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]]:
    """
    (S13, β1 e_N31) from the descriptions 1–2, 2–3 and (β2, q_N2, γ1, e_N12) (eq. 38–39).
    """
def compose_unimodular(Q12: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], s21: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], Q23: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], s32: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]]:
    """
    (Q13, s31) = (Q23 Q12, Q23 s21 + s32) (eq. 33–34, unit-determinant (Q, s)).
    """
def conic_line_invariant(C: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], l1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], l2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], sigma: typing.Any = None, cov: typing.Any = None) -> typing.Any:
    """
    (l1ᵀC*l2)² / ((l1ᵀC*l1)(l2ᵀC*l2)) with C* = adj(C) (eq. 16).
    """
def conic_point_invariant(C: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], sigma: typing.Any = None, cov: typing.Any = None) -> typing.Any:
    """
    (x1ᵀCx2)² / ((x1ᵀCx1)(x2ᵀCx2)) (eq. 15). sigma applies to the points; cov is over [C.ravel(), x1, x2].
    """
def coplanarity_test(F: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], tolerance_px: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> dict:
    """
    Prop. 12.11: are the four space points coplanar? (the homography u1,u2,u3,e1 → u′1,u′2,u′3,e2 must take u4 to u′4; transfer_error in pixels).
    """
def cross_ratio(points: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], sigma: typing.Any = None, cov: typing.Any = None) -> typing.Any:
    """
    Cross ratio (X3−X1)(X4−X2)/((X3−X2)(X4−X1)) of four collinear points (eq. 13): 4 positions, (4, 2) or (4, 3) points (noisy points are taken on their fitted line).
    """
def cross_ratio_j(points: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], sigma: typing.Any = None, cov: typing.Any = None) -> typing.Any:
    """
    j(λ) = (λ²−λ+1)³/(λ²(λ−1)²) of the cross ratio: the same for every labelling of the four points.
    """
def cross_ratio_of_lines(lines: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], sigma: typing.Any = None, cov: typing.Any = None) -> typing.Any:
    """
    Cross ratio of four concurrent lines ((4, 3) or segments (4, 4)), the dual of eq. (13).
    """
def decompose_camera(P: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> CameraDecomposition:
    """
    Unique decomposition P = scale · A [R | T] (seed 000 eq. 6) with A upper triangular, positive diagonal, A[2,2] = 1 and R a rotation. Raises ValueError for a centre at infinity, rank < 3 or NaN/Inf.
    """
def distort(d: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 1]"], u: typing.SupportsFloat | typing.SupportsIndex, v: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
    """
    Distorted normalised coordinates of (u, v) with d = (k1, k2, p1, p2) (COLMAP / OpenCV formulas).
    """
def dual_conic(C: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    adj(C) ∼ C⁻¹, the line conic.
    """
def dual_fundamental(F: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    G = [e2]ₓ F [e1]ₓ (seed 000 eq. 26), maps lines to points.
    """
def enforce_rank2(F: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    Closest rank-2 matrix (Frobenius).
    """
def epipolar_projection(F: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    S = −[e2]ₓ F with the unit e2 of epipoles(F) (seed 000 eq. 11): F = [e2]ₓ S, Sᵀ e2 = 0.
    """
def epipolar_projection_from_projections(P1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], P2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    S = −[e2]ₓ² H∞ / ‖e2‖² (seed 000 eq. 16) for the scale-consistent e2.
    """
def epipolar_transfer(F13: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], F23: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], min_sine: typing.SupportsFloat | typing.SupportsIndex = 0.01) -> dict:
    """
    x3 = (F13 x1) × (F23 x2) (x3ᵀ F13 x1 = 0). Returns points (N, 2), degenerate (near the trifocal plane), conditioning (|sin| between the epipolar lines), reason.
    """
def epipoles(F: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]]:
    """
    (e1, e2), unit vectors with F e1 = 0 and Fᵀ e2 = 0. ValueError unless rank F = 2.
    """
def essential_candidates(E: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> list:
    """
    The four (R, t), ‖t‖ = 1, with [t]ₓ R ∼ E.
    """
def essential_decompose(E: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> EssentialDecomposition:
    """
    (R, t) from E choosing the candidate with most points in front of both cameras; x1, x2 are normalised coordinates A⁻¹x, (N, 2) or (N, 3).
    """
def essential_from_fundamental(F: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], A1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], A2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    E = A2ᵀ F A1 (seed 000 eq. 61).
    """
def essential_from_motion(R: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], T: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    E = [T]ₓ R (seed 000 eq. 53), M2 = R M1 + T.
    """
def estimate_absolute_pose(A: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], X: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], distortion: typing.Any = None, options: AbsolutePoseOptions = ..., initial: AbsolutePose | None = None) -> typing.Any:
    """
    Pose of a camera with known intrinsics A and distortion (k1, k2, p1, p2) from ≥ 4 points X (N, 3) and pixels x (N, 2): RANSAC over P3P, then least squares on the inliers; None when no pose has four inliers. With `initial`, its inliers are refined (no RANSAC).
    """
def estimate_homography(x1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    x2 ∼ H x1 from ≥ 4 correspondences (normalised DLT, least squares).
    """
def estimate_transform(x1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], level: str = 'projective') -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    The transformation of that level mapping x1 to x2 (least squares).
    """
def estimate_trifocal_tensor(x1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x3: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Linear (normalised) estimate from ≥ 7 point triplets.
    """
def factorize_fundamental(F: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], alpha: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]]:
    """
    (M, t) with F = [t]ₓ M by the SVD (seed 001 Prop. 4.6).
    """
def factorize_stratified(P1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], P2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> StratifiedFactorization:
    """
    The factorization of eq. (50) for two finite cameras.
    """
def feature_points(points: typing.Any = None, lines: typing.Any = None, conics: typing.Any = None, level: str = 'affine', neighbours: typing.SupportsInt | typing.SupportsIndex = 3, reach: typing.SupportsFloat | typing.SupportsIndex = 1.5, merge_px: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    """
    Points for the invariant index from mixed planar features: the points, the intersections of each line segment (x1, y1, x2, y2) with its nearest segments (kept within `reach` segment lengths of both), and the conics' centres (affine/similarity levels only); a derived point within merge_px (> 0) of one kept before is dropped.
    """
def finite_camera_defect(P: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], name: str = 'P') -> str:
    """
    Why P is not a finite camera (NaN/Inf, zero, rank < 3, centre at infinity), or '' if it is one: what decompose_camera would raise for, without raising.
    """
def first_epipole(P1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], P2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
    """
    Scale-consistent e1 = p1 − P1 P2⁻¹ p2, with H∞ e1 = −e2 (eq. 30).
    """
def fit_conic(points: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    The conic through 5 points, or the least-squares conic of more (xᵀCx = 0).
    """
def five_line_invariants(lines: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], symmetric: bool = False, sigma: typing.Any = None, cov: typing.Any = None) -> typing.Any:
    """
    The dual of eq. (14) for five lines, no three concurrent ((5, 3) or segments (5, 4)).
    """
def five_point_canonical_order(points: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> list[int]:
    """
    The labelling that sorts the pencil j-invariants (a canonical ordering of the five points).
    """
def five_point_invariants(points: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], symmetric: bool = False, sigma: typing.Any = None, cov: typing.Any = None) -> typing.Any:
    """
    I1 = |431||521|/(|421||531|), I2 = |421||532|/(|432||521|) (eq. 14) of five points, no three collinear; symmetric=True: the five sorted pencil j-invariants (labelling-free).
    """
def focal_sweep(Ps: typing.Any, options: FocalSweepOptions) -> list[FocalCandidate]:
    """
    Local minima over a log-spaced focal sweep (zero skew, square pixels, given principal point) of the calibrated-plane residual, best first.
    """
def four_line_invariants(L: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], representation: str = 'points', sigma: typing.Any = None, cov: typing.Any = None) -> typing.Any:
    """
    Four lines in space, (4, 2, 3|4): each as two points (or two planes, representation='planes'). Returns a FourLineResult: the unit homogeneous vector (|λ1λ2||λ3λ4|, |λ1λ3||λ2λ4|, |λ1λ4||λ2λ3|) (eq. 22) and the named §11.3 configuration; with sigma/cov: (invariant, covariance).
    """
def four_line_invariants_two_view(F: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], lines1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], lines2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], sigma: typing.Any = None, cov: typing.Any = None) -> typing.Any:
    """
    Eq. (22) from two views by Carlsson's eq. (23), no reconstruction: lines (4, 3) or segments (4, 4) per view (x2ᵀ F x1 = 0). sigma applies to the line/segment entries; cov is over [F.ravel(), lines1.ravel(), lines2.ravel()].
    """
def four_line_transversals(L: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], representation: str = 'points') -> dict:
    """
    §11.4: the two transversals meeting all four lines (real or complex) and the cross ratio of the four intersections on each.
    """
def four_points_one_line_invariant(F: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], l1: typing.Any, l2: typing.Any, sigma: typing.Any = None, cov: typing.Any = None) -> typing.Any:
    """
    Gros–Quan (§12): the cross ratio of four points and one line ((3,) or a (4,) segment).
    """
def four_points_one_line_invariant_3d(X: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], line: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> float:
    """
    The space counterpart of four_points_one_line_invariant.
    """
def fundamental_eight_point(x1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    Normalised 8-point F (x2ᵀ F x1 = 0) from ≥ 8 matches, unit norm, rank 2.
    """
def fundamental_from_essential(E: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], A1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], A2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    F = A2⁻ᵀ E A1⁻¹ (seed 000 eq. 52).
    """
def fundamental_from_projections(P1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], P2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    F with x2ᵀ F x1 = 0; for finite P1 exactly F = [e2]ₓ P2 P1⁻¹ (seed 000 eq. 13, scale kept). ValueError for coincident centres.
    """
def group_code(points: typing.Any, level: str = 'projective') -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], list[int]]:
    """
    The labelling-free code of five or six points (projective: sorted log pencil j's; affine: sorted area shares; similarity: sorted distance shares) and the canonical ordering of the points.
    """
def group_code_box(points: typing.Any, level: str = 'projective', sigma: typing.SupportsFloat | typing.SupportsIndex = 1.0, sigmas: typing.SupportsFloat | typing.SupportsIndex = 3.0) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]]:
    """
    (code, lo, hi): group_code with the tolerance box a query casts for it at noise sigma — each unsorted value's interval ± sigmas σ (first-order propagation), sorted end by end.
    """
def homography_from_fundamental_and_points(F: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    Homography of the plane through ≥ 3 points (x1, x2: (N, 2) or (N, 3)), compatible with F. ValueError for collinear/degenerate points.
    """
def homography_from_plane(Pi: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], Pj: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], plane: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    The homography x_j ∼ H x_i induced by the plane πᵀX = 0.
    """
def homography_from_plane_vector(F: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], r: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    H_Π = S + e2 rᵀ (seed 000 eq. 25).
    """
def homography_transfer_rms(H: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> float:
    """
    RMS ‖x2 − H x1‖ in pixels of image 2.
    """
def image_of_absolute_conic(A: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    B = A⁻ᵀ A⁻¹ = K⁻¹ (the seed's OCR prints A⁻¹A⁻ᵀ).
    """
def infinity_homography(P1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], P2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    H∞ = P2 P1⁻¹ (seed 000 eq. 15): v2 ∼ H∞ v1 for vanishing points. Both cameras finite.
    """
def infinity_homography_average(x1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    The 'average homography' approximation of H∞ (§7.2): the homography of all correspondences; exact for pure rotation, approximate with translation.
    """
def infinity_homography_from_far_points(F: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    APPROXIMATION of H∞: the F-compatible homography through ≥ 3 distant points.
    """
def infinity_homography_from_plane_vector(F: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], r_inf: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    H∞ = S + e2 r∞ᵀ with the unit e2 of epipoles(F).
    """
def infinity_homography_from_vanishing_points(F: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], v1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], v2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    H∞ from ≥ 3 pairs of vanishing points ((N, 2) or (N, 3)) and F, least squares (§7.2).
    """
def infinity_homography_moduli(H: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
    """
    Moduli of the eigenvalues of H/∛det H, decreasing; all 1 for equal intrinsics (§7.3).
    """
def infinity_homography_moduli_spread(H: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> float:
    """
    Largest over smallest eigenvalue modulus of H: 1 for equal intrinsics, inf if singular.
    """
def intrinsics_from_kruppa(K: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    The upper-triangular A (A[2,2] = 1) with K ∼ A Aᵀ; ValueError unless K is symmetric positive definite.
    """
def is_compatible_homography(H: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], F: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], tol: typing.SupportsFloat | typing.SupportsIndex = 0.001) -> bool:
    """
    Hᵀ F + Fᵀ H = 0 within tol (eq. 19 ⇔ eq. 20); the default is sized for measured matrices.
    """
def is_finite_camera(P: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], tol: typing.SupportsFloat | typing.SupportsIndex = 1e-10) -> bool:
    """
    |det P| / ‖P‖³ > tol (finite optical centre).
    """
def is_non_singular_homography(H: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> bool:
    """
    Whether H is finite with |det H| > 1e-14 ‖H‖³: what calibrate_from_infinity_homographies requires of each H∞ (it raises otherwise).
    """
def j_invariant(cross_ratio: typing.SupportsFloat | typing.SupportsIndex) -> float:
    ...
def kruppa_from_intrinsics(A: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    Kruppa matrix K = A Aᵀ (seed 000 eq. 7).
    """
def kruppa_residual(F: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], K: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[6, 1]"]:
    """
    F K Fᵀ ∼ [e2]ₓ K [e2]ₓᵀ: the 6 entries of the difference of the normalised sides.
    """
def length_ratio(points: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], a0: typing.SupportsInt | typing.SupportsIndex, a1: typing.SupportsInt | typing.SupportsIndex, b0: typing.SupportsInt | typing.SupportsIndex, b1: typing.SupportsInt | typing.SupportsIndex, known: str = 'projective') -> float:
    """
    |a0a1|/|b0b1|: similarity.
    """
def line_from_two_views(P1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], l1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], P2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], l2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 4]"]:
    """
    Lemma 11.10: the planes P1ᵀl1 and P2ᵀl2 (a (2, 4) array) meeting in the line.
    """
def line_plane_intersection_two_view(F: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], l1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], l2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
    """
    §12: the image in view 2 (homogeneous) of the point where a line meets the plane of three points.
    """
def line_through(p: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
    """
    The line p × q through two points (§3.3).
    """
def load_vgg_dataset(dir: str) -> VggDataset:
    """
    Load a VGG multi-view folder (NNN.P, NNN.corners, nview-corners, p3d; NNN.lines, nview-lines, l3d).
    """
def locate_plane_at_infinity_modulus(Ps: typing.Any, options: PlaneAtInfinityOptions = ...) -> ModulusSolution:
    """
    π∞ of a projective reconstruction of ≥ 3 views with constant intrinsics, by the modulus constraint (§7.3) over all view pairs.
    """
def meet(l: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], m: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
    """
    The point l × m where two lines meet (§3.3).
    """
def metric_focal_uncertainty(fit: MetricBundleResult, camera_idx: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], point_idx: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], xy: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], options: MetricBundleOptions = ...) -> float:
    """
    Relative 1σ of view 0's focal length at a metric adjustment's optimum (Gauss–Newton, points eliminated, scale gauge removed); −1 if f is not refined or not determined.
    """
def midpoint(points: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], a: typing.SupportsInt | typing.SupportsIndex, b: typing.SupportsInt | typing.SupportsIndex, known: str = 'projective', plane_at_infinity: typing.Any = None) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
    """
    The midpoint (homogeneous, in the structure's affine frame): affine.
    """
def moduli_suggest_equal_intrinsics(H: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], tol: typing.SupportsFloat | typing.SupportsIndex = 1e-06) -> bool:
    """
    All eigenvalue moduli within tol of 1 (necessary for equal intrinsics).
    """
def modulus_residual(H: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> float:
    """
    (c2³c0 − c1³)/‖H‖⁶ of the characteristic polynomial: 0 iff the eigenvalue moduli are equal.
    """
def normalized_affine(P1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], P2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> NormalizedAffine:
    """
    Normalised affine quantities of a pair (seed 000 eq. 28–29).
    """
def optical_center(P: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
    """
    C = [−P⁻¹p; 1] (seed 000 eq. 4); ValueError if the centre is at infinity.
    """
def optical_center_homogeneous(P: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
    """
    Unit-norm kernel of P (defined for centres at infinity too).
    """
def p3p(bearings: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], X: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> list[AbsolutePose]:
    """
    P3P (Grunert): the 0–4 poses with bearings[i] ∼ R X[i] + t, positive depth; bearings (3, 3), X (3, 3). Empty for collinear points.
    """
def parallel_length_ratio(points: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], a0: typing.SupportsInt | typing.SupportsIndex, a1: typing.SupportsInt | typing.SupportsIndex, b0: typing.SupportsInt | typing.SupportsIndex, b1: typing.SupportsInt | typing.SupportsIndex, known: str = 'projective', plane_at_infinity: typing.Any = None) -> float:
    """
    Signed |a0a1|/|b0b1| for parallel segments: an affine invariant (parallelism checked).
    """
def plane_at_infinity_from_calibration(Ps: typing.Any, A: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> CalibratedPlane:
    """
    π∞ from ≥ 3 projective cameras and their assumed constant calibration A (eq. 63 made linear in a = ωv, b = vᵀωv, λ_i); residual 0 when A is exactly right.
    """
def plane_at_infinity_from_homography(P1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], P2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], H_inf_12: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], tol: typing.SupportsFloat | typing.SupportsIndex = 0.001) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"], float]:
    """
    (π∞, residual): the plane at infinity of the cameras' frame from H∞ of one pair (§6.3).
    """
def plane_at_infinity_vector(P1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], P2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
    """
    r∞ = H∞ᵀ e2 / ‖e2‖² (seed 000 eq. 17), so that H∞ = S + e2 r∞ᵀ.
    """
def plane_homography_from_projections(P1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], P2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], plane: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    H_Π with x2 ∼ H_Π x1 for points of the plane πᵀX = 0.
    """
def plane_vector(H: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], F: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], tol: typing.SupportsFloat | typing.SupportsIndex = 0.001) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
    """
    r_Π with λH = S + e2 r_Πᵀ (seed 000 eq. 25), e2 the unit epipole of epipoles(F).
    """
def predict_point_from_cameras(Pa: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], Pb: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], Pt: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], xa: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], xb: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
    """
    Transfer: the homogeneous image in Pt of the point seen at xa, xb. ValueError in the critical set (point on the baseline).
    """
def projective_to_affine(r_inf_N: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
    """
    T_P = [I 0; r∞Nᵀ 1]: cameras P ↦ P T_P, points X ↦ T_P⁻¹ X.
    """
def propagate_calibration(A0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], H_inf_from_first: typing.Any, change_tol: typing.SupportsFloat | typing.SupportsIndex = 1e-06, moduli_tol: typing.SupportsFloat | typing.SupportsIndex = 1e-06) -> CalibrationSequence:
    """
    K_i ∼ H∞0i K_0 H∞0iᵀ along a sequence (eq. 63), flagging where the intrinsics change.
    """
def propagate_infinity_homography(F12: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], F23: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], F13: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], H_inf_12: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]]:
    """
    (H∞23, H∞13) from the three F's and H∞12 (seed 000 §6.3), normalised to H[2,2] = 1.
    """
def pure_translation_residual(F: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> float:
    """
    Compatibility residual of H∞ = I with F (≈ 0 for a pure translation, same intrinsics).
    """
def reconstruct_projective(num_views: typing.SupportsInt | typing.SupportsIndex, camera_idx: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], point_idx: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], xy: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], options: IncrementalOptions | None = None, metric: IncrementalMetricOptions | None = None, **kwargs) -> ProjectiveReconstruction:
    """
    Projective reconstruction from point tracks: 8-point F of the initial pair (adaptive RANSAC), realization P1 = [I | 0], triangulation, DLT resection of each further view, local projective bundle adjustment windows and periodic global ones. With metric (IncrementalMetricOptions) the frame becomes metric once that many views self-calibrate (result.metric_from_views). Keyword arguments set IncrementalOptions fields (e.g. outlier_threshold=3.0, local_ba_views=8).
    """
def relative_affine_cameras(F: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], H_plane: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 4]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 4]"]]:
    """
    (P1, P2) = ([I | 0], [H | e2]) with [e2]ₓH = F: the frame in which the plane of H is at infinity (relative affine structure, seed 000 §7.1).
    """
def relative_error_up_to_scale(a: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], b: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> float:
    """
    min over s of ‖a − s b‖ / ‖a‖ (0 when a ∼ b, sign included).
    """
def relative_motion(P1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], P2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]]:
    """
    (R, T) with R = R′_w R_wᵀ, T = T′_w − R T_w (Table 2).
    """
def reprojection_error(Ps: typing.Any, xs: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], X: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> float:
    """
    RMS reprojection error (pixels) of X.
    """
def resect_camera(X: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 4]"]:
    """
    Normalised DLT resection (seed 001 §6) from ≥ 6 3D–2D correspondences.
    """
def sampson_distance(F: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
    """
    Sampson distances (pixels), one per match.
    """
def second_epipole(P1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], P2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
    """
    Scale-consistent e2 = p2 − P2 P1⁻¹ p1 (seed 000 eq. 12).
    """
def self_calibrate(Ps: typing.Any, points: typing.Any = None, camera_idx: typing.Any = None, point_idx: typing.Any = None, xy: typing.Any = None, options: SelfCalibrationOptions = ...) -> SelfCalibrationResult:
    """
    The whole ladder: projective (+ points, observations) → affine → metric → refined, with a report of every stage and critical motions named.
    """
def self_calibrate_dual_quadric(Ps: typing.Any, principal_points: typing.Any, square_pixels: bool = True, scale: typing.SupportsFloat | typing.SupportsIndex = 0.0, focal_prior_weight: typing.SupportsFloat | typing.SupportsIndex = 0.0, reweight_iterations: typing.SupportsInt | typing.SupportsIndex = 2) -> DualQuadricResult:
    """
    Linear absolute dual quadric: K_i ∼ P_i Q* P_iᵀ with zero skew, known principal points (one (2,) or (N, 2)), square pixels optional, free focal length per view.
    """
def six_point_invariants(X: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], form: str = 'eq24', sigma: typing.Any = None, cov: typing.Any = None) -> typing.Any:
    """
    Six points in space (6×3 or 6×4), general position. form='eq24': I(1;2,3|4;5,6), I(2;1,3|5;4,6), I(3;1,2|6;4,5) with I(a;b,c|d;e,f) = [abde][acdf]/([abdf][acde]) (eq. 24; the values eq. 25 gives from two views); 'eq17': [1234][1256]/([1235][1246]); 'canonical': §10.1 coordinates of x6 in the frame of x1..x5; 'symmetric': the 15 sorted pencil j-invariants (labelling-free).
    """
def six_point_invariants_two_view(F: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], sigma: typing.Any = None, cov: typing.Any = None) -> typing.Any:
    """
    Eq. (25) and two relabellings: the six_point_invariants (form 'eq24') of the space points, from their images in two views and F.
    """
def six_points_gros_quan_invariants(F: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], sigma: typing.Any = None, cov: typing.Any = None) -> typing.Any:
    """
    Gros–Quan (§12): three cross ratios of six points on the line x5x6.
    """
def six_points_gros_quan_invariants_3d(X: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
    """
    The space counterpart of six_points_gros_quan_invariants.
    """
def skew(v: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    [v]ₓ, the matrix with [v]ₓ x = v × x.
    """
def space_feature_points(points: typing.Any = None, lines: typing.Any = None, neighbours: typing.SupportsInt | typing.SupportsIndex = 6, reach: typing.SupportsFloat | typing.SupportsIndex = 1.5, meet: typing.SupportsFloat | typing.SupportsIndex = 0.1, min_angle_deg: typing.SupportsFloat | typing.SupportsIndex = 15.0, merge: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    """
    Points for a space index: the points and the junctions of 3D line segments (x0, y0, z0, x1, y1, z1) — each segment's line with its nearest segments' lines where they meet (common perpendicular ≤ meet × the shorter length, angle ≥ min_angle_deg, within reach lengths of both midpoints); a junction within merge of a point kept before is dropped.
    """
def stratify_plane(P1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], P2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], plane: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> StratifiedPlane:
    """
    Projective r_Π, affine ν_Π and Euclidean n/d (camera-1 frame) of a world plane.
    """
def swapped_epipolar_projection(F: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    S′ = [e1]ₓ Sᵀ [e2]ₓ, the epipolar projection of the swapped pair (up to scale).
    """
def swapped_fundamental(P1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], P2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    F′ = [e1]ₓ H∞⁻¹ = Fᵀ / det H∞ (eq. 30 corrected).
    """
def three_points_two_lines_invariants(F: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], lines1: typing.Any, lines2: typing.Any, sigma: typing.Any = None, cov: typing.Any = None) -> typing.Any:
    """
    Gros–Quan (§12): the two invariants of three points and two lines (lines (2, 3) or segments (2, 4)).
    """
def three_points_two_lines_invariants_3d(X: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], L: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
    """
    The space counterpart of three_points_two_lines_invariants.
    """
def three_view_from_fundamentals(F12: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], F23: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], F13: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> ThreeViewReconstruction:
    """
    Local → global for a triplet (seed 000 §5.4, §8.1); F_ij with x_jᵀ F_ij x_i = 0. ValueError for collinear centres or invalid F's.
    """
def three_view_projective(P1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], P2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], P3: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> ThreeViewProjective:
    """
    All quantities of seed 000 eq. (35)–(41) from three finite cameras.
    """
def transform_between_camera_pairs(P1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], P2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], Q1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], Q2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"], float]:
    """
    (G, residual) with Q1 ∼ P1 G, Q2 ∼ P2 G; residual ≈ 0 iff the pairs are projectively equivalent (seed 001 Theorem 4.8).
    """
def transform_camera(P: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], H: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 4]"]:
    """
    P H⁻¹: the camera after the space homography X ↦ H X (images unchanged).
    """
def transform_conic(T: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], C: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    C′ = T⁻ᵀ C T⁻¹ (§3.4).
    """
def transform_line(T: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], l: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
    """
    l′ = T⁻ᵀ l for the point map x′ = T x (§3.2).
    """
def transform_point(X: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], H: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
    """
    H X for a homogeneous 4-vector X.
    """
def translation_ratios(R23: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], t12: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], t23: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], t13: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
    """
    (α1, α2) of eq. (47) by least squares.
    """
def triangulate(Ps: typing.Any, xs: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], refine: bool = False) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
    """
    Homogeneous 4-vector X with xs[i] ∼ Ps[i] X: linear DLT (seed 001 §4.3), optionally refined by Ceres on reprojection error. xs: (V, 2) or (V, 3), one row per view.
    """
def triangulate_canonical_pair(P2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
    """
    seed 001 §4.3 for P1 = [I | 0], P2 = [M | t]: X = [x1; α] with M x1 = β x2 − α t.
    """
def triangulate_points(P1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], P2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    """
    (N, 4) homogeneous points from two views (DLT).
    """
def triangulate_segment(P1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], s1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], P2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], s2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[6, 1]"]:
    """
    The 3D segment (x0, y0, z0, x1, y1, z1) of image segments s1, s2 (x0, y0, x1, y1) of one line: the rays of s1's end points met with the plane P2ᵀ l2 of s2's line. ValueError on epipolar lines.
    """
def trifocal_residual(F12: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], F13: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], F23: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
    """
    The three trifocal incidences of eq. (42) (sines), x_jᵀ F_ij x_i = 0; ≈ 0 iff consistent.
    """
def trifocal_tensor(P1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], P2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], P3: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    T[i, j, k] = (−1)^{i+1} det[P1 without row i; P2 row j; P3 row k].
    """
def trifocal_tensor_residual(T: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x3: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> float:
    """
    ‖[x2]ₓ(Σ x1^i T_i)[x3]ₓ‖ for unit x's and ‖T‖ = 1.
    """
def trifocal_transfer(T: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], min_conditioning: typing.SupportsFloat | typing.SupportsIndex = 1e-06) -> dict:
    """
    x3 ∼ (Σ x1^i T_i)ᵀ l2 over the lines l2 through x2; degenerate only for x1 on the baseline of views 1–2.
    """
def two_conic_invariants(C1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], C2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], symmetric: bool = False, sigma: typing.Any = None, cov: typing.Any = None) -> typing.Any:
    """
    tr(C1⁻¹C2)(|C1|/|C2|)^{1/3} and tr(C2⁻¹C1)(|C2|/|C1|)^{1/3} (§7.4); symmetric=True sorts them. sigma applies to the conic entries.
    """
def undistort(d: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 1]"], ud: typing.SupportsFloat | typing.SupportsIndex, vd: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
    """
    The inverse of distort: normalised (u, v) with distort(d, u, v) = (ud, vd) (Newton); ValueError where it does not converge.
    """
def unimodular(P1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], P2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], normalization: str = 'unit_determinant') -> UnimodularPair:
    """
    The unimodular (Q, s) representation (seed 000 §4.2): det Q = 1 or ‖s‖ = 1.
    """
def update_calibration(A: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], H_inf: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    A′ with K′ = H∞ K H∞ᵀ (eq. 63, H∞ normalised to det 1).
    """
def upgrade_constant_intrinsics(Ps: typing.Any, options: PlaneAtInfinityOptions = ...) -> MetricUpgrade:
    """
    Projective → affine (modulus constraint) → metric for constant intrinsics.
    """
def upgrade_with_plane_at_infinity(Ps: typing.Any, plane: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], zero_skew: bool = False, square_pixels: bool = False) -> MetricUpgrade:
    """
    Affine → metric: K from the H∞'s of the plane, then the upgrade homography (eq. 50).
    """
def volume_ratio(points: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], a: typing.Annotated[collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], "FixedSize(4)"], b: typing.Annotated[collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], "FixedSize(4)"], known: str = 'projective', plane_at_infinity: typing.Any = None) -> float:
    """
    V(a)/V(b) for two tetrahedra (indices): an affine invariant.
    """
__version__: str = '0.1.0'
