"""stratview — stratified multi-view geometry (projective → affine → metric).

Conventions (as in the C++ headers): cameras are (3, 4) arrays ``P = [P | p]`` with ``x ∼ P X``;
``x2ᵀ F x1 = 0``; ``e1``/``e2`` are the epipoles in images 1/2 (``F e1 = 0``, ``Fᵀ e2 = 0``);
canonical first camera ``[I | 0]``. Equation numbers refer to Luong & Viéville 1996 (seed 000)
and Hartley 1994 (seed 001). Bad input raises ``ValueError``.
"""

from __future__ import annotations

try:
    from . import _core
    from ._core import *  # noqa: F401,F403
except ImportError as exc:  # pragma: no cover - exercised only on a broken install
    raise ImportError(
        "stratview's compiled extension (stratview._core) could not be imported. Build and "
        "install the package with `pip install .` from the repository root (it needs Eigen 3.4 "
        "and Ceres 2.1; see scripts/setup.sh). Original error: " + str(exc)
    ) from exc

__version__ = _core.__version__

_LEVELS = {
    "projective": _core.canonical_projective,
    "affine": _core.canonical_affine,
    "euclidean": _core.canonical_euclidean,
}


def canonical_two_view(P1, P2, level: str = "projective"):
    """Canonical decomposition of two cameras (seed 000, Table 2).

    Returns an object with ``first``, ``second`` and ``T`` such that ``P1 = first @ T`` and
    ``P2 = second @ T`` (exactly, scale included), plus the invariants of the level:
    ``S, e_N`` (projective), ``H_inf, e_N`` (affine), ``A1, A2, R, t`` (euclidean), and the
    parameter counts in ``parameters`` (7+15, 10+12, 15+7).
    """
    try:
        fn = _LEVELS[level]
    except (KeyError, TypeError):
        raise ValueError(
            f"level must be one of {sorted(_LEVELS)}, got {level!r}"
        ) from None
    return fn(P1, P2)


_N_LEVELS = {
    "projective": _core.canonical_projective_n_view,
    "affine": _core.canonical_affine_n_view,
    "euclidean": _core.canonical_euclidean_n_view,
    "unimodular": _core.canonical_unimodular_n_view,
    "displacement": _core.canonical_displacement_n_view,
}


def canonical_n_view(Ps, level: str = "projective"):
    """Canonical decomposition of N cameras (seed 000, Table 4).

    Returns an object with ``cameras`` (the canonical 𝓘_i) and ``T`` such that
    ``Ps[i] = cameras[i] @ T`` exactly, ``parameters`` (projective 11N − 15 + 15, affine
    11N − 12 + 12, unimodular 11(N − 1) + 11, euclidean 11N − 7 + 7, displacement 11N − 6 + 6)
    and the named invariants of the level (affine: ``H_inf, e_N, beta``; unimodular:
    ``Q, s, kappa``; euclidean: ``A, R, t, alpha``; displacement: ``A, R, translation, scale``).
    """
    try:
        fn = _N_LEVELS[level]
    except (KeyError, TypeError):
        raise ValueError(f"level must be one of {sorted(_N_LEVELS)}, got {level!r}") from None
    return fn(Ps)


def predict_point(reconstruction, xa, xb, views=(0, 1), target=2):
    """Transfer (seed 000 §9, seed 001 §6): the pixel position in view ``target`` of the point
    seen at ``xa`` in view ``views[0]`` and ``xb`` in view ``views[1]``.

    ``reconstruction`` is a ThreeViewReconstruction or a sequence of (3, 4) cameras. Raises
    ValueError in the critical set (a point on the baseline of the two views).
    """
    cams = getattr(reconstruction, "cameras", reconstruction)
    a, b = views
    x = _core.predict_point_from_cameras(cams[a], cams[b], cams[target], xa, xb)
    if abs(x[2]) < 1e-300:
        raise ValueError("the predicted point is at infinity in the target view")
    return x[:2] / x[2]


__all__ = [name for name in dir(_core) if not name.startswith("_")] + [
    "canonical_two_view", "canonical_n_view", "predict_point",
]


def locate_plane_at_infinity(Ps, method: str = "modulus", H_inf_12=None, options=None,
                             principal_points=None):
    """The plane at infinity (a 4-vector, π∞ᵀX = 0) of a projective reconstruction.

    ``method="modulus"``: ≥ 3 views with constant intrinsics, no scene knowledge (§7.3); raises
    ValueError unless an exact solution is found (use :func:`upgrade` with observations for
    noisy data: it verifies the approximate candidates by metric bundle adjustment).
    ``method="homography"``: from the infinity homography ``H_inf_12`` of the first pair
    (e.g. from vanishing points, §7.2).
    ``method="dual_quadric"``: the null vector of the linear absolute dual quadric (varying
    focal lengths; needs ``principal_points``). Returns ``(plane, info)``.
    """
    if method == "modulus":
        sol = _core.locate_plane_at_infinity_modulus(Ps, options or _core.PlaneAtInfinityOptions())
        if sol.status != "ok":
            raise ValueError("plane at infinity not found: " + sol.status)
        return sol.plane, sol
    if method == "homography":
        if H_inf_12 is None:
            raise ValueError("method='homography' needs H_inf_12")
        plane, residual = _core.plane_at_infinity_from_homography(Ps[0], Ps[1], H_inf_12)
        return plane, residual
    if method == "dual_quadric":
        if principal_points is None:
            raise ValueError("method='dual_quadric' needs principal_points")
        d = _core.self_calibrate_dual_quadric(Ps, principal_points)
        if d.status != "ok":
            raise ValueError("dual quadric: " + d.status)
        return d.plane_at_infinity, d
    raise ValueError(f"method must be 'modulus', 'homography' or 'dual_quadric', got {method!r}")


_CALIBRATION_KEYS = {"zero_skew", "square_pixels", "principal_point"}


def _observation_arrays(observations):
    import numpy as _np

    if observations is None:
        return None, None, None
    if isinstance(observations, (tuple, list)) and len(observations) == 3:
        ci, pi, xy = observations
        return _np.asarray(ci, float), _np.asarray(pi, float), _np.asarray(xy, float)
    o = _np.asarray(observations, float)
    if o.ndim != 2 or o.shape[1] != 4:
        raise ValueError("observations must be (camera_idx, point_idx, xy) or an (M, 4) array of "
                         f"rows (camera, point, x, y), got shape {o.shape}")
    return o[:, 0], o[:, 1], o[:, 2:]


def camera_model(value) -> "CameraModel":
    """A :class:`CameraModel` from itself or COLMAP's name ("SIMPLE_RADIAL", …); ValueError otherwise."""
    if isinstance(value, _core.CameraModel):
        return value
    if not isinstance(value, str):
        raise ValueError(f"camera_model must be a CameraModel or a COLMAP model name, got {value!r}")
    return _core.camera_model_from_name(value)


def upgrade(Ps, points=None, observations=None, options=None, **settings):
    """The whole ladder: projective → affine → metric → refined (seed 000 §6.4, §7.3, eq. 50, 63).

    ``Ps``: (3, 4) projective cameras; ``points``: (N, 4) homogeneous (or (N, 3)) points in the
    same frame; ``observations``: ``(camera_idx, point_idx, xy)`` or an (M, 4) array of rows
    ``(camera, point, x, y)`` in pixels. ``options``: a :class:`SelfCalibrationOptions`;
    keyword settings override its fields (``intrinsics="constant"|"per_image"|"auto"``,
    ``principal_points`` (a guess also seeds the dual-quadric start), ``plane_at_infinity``,
    ``metric_refine``, ``camera_model`` ("PINHOLE" by default; "SIMPLE_RADIAL", "RADIAL",
    "OPENCV" estimate lens distortion in metric BA), …) and: ``zero_skew`` and ``square_pixels`` constrain
    both the calibration roots and metric BA (metric BA assumes zero skew by default),
    ``principal_point`` (known) the calibration.

    Returns a :class:`SelfCalibrationResult`: ``status`` ("ok", "near-critical", "critical",
    "failed") with ``reason`` and ``critical_motion``, ``unobservable``, metric ``cameras``,
    ``A`` (one per view), ``H`` (4×4, metric cameras ∼ Ps[i] @ H), Euclidean ``points``,
    ``plane_at_infinity``, ``camera_model``, ``distortion`` (k1, k2, p1, p2 per view),
    ``model_chosen`` (the rung of the camera-model ladder) and ``fixed`` (what it fixes, and why),
    ``stages`` and ``report()``.
    """
    import numpy as _np

    opts = options if options is not None else _core.SelfCalibrationOptions()
    for key, value in settings.items():
        if key in _CALIBRATION_KEYS:
            setattr(opts.calibration, key, value)
            if key in ("zero_skew", "square_pixels"):  # the same model in metric BA
                setattr(opts.bundle, key, bool(value))
        elif key == "principal_points":
            pp = _np.asarray(value, float)
            opts.principal_points = [pp] if pp.ndim == 1 else list(pp)
        elif key == "camera_model":
            opts.camera_model = camera_model(value)
        elif key.startswith("_") or not hasattr(opts, key):
            raise ValueError(f"unknown upgrade setting {key!r}")
        else:
            setattr(opts, key, value)
    ci, pi, xy = _observation_arrays(observations)
    X = None if points is None else _np.asarray(points, float)
    return _core.self_calibrate(Ps, X, ci, pi, xy, opts)


__all__ += ["locate_plane_at_infinity", "upgrade", "camera_model"]


_STRATA = ("projective", "affine", "similarity", "euclidean")


def invariants(level, points=None, known="projective", plane_at_infinity=None, reconstruction=None,
               sigma=None, cov=None):
    """Stratified invariants of a point structure (seed 001 Table 1, seed 000 §6.2).

    ``level``: which invariants ("projective", "affine", "similarity", "euclidean"); ``points``
    (N, 3) or (N, 4) in a frame known up to ``known`` (a projective reconstruction is
    "projective"; with its ``plane_at_infinity`` it becomes affine; after self-calibration
    "similarity"). ``reconstruction``: a :class:`SelfCalibrationResult` instead of points — its
    Euclidean points count as "similarity" when its status is "ok" or "near-critical".
    Asking for a level the data does not have raises ValueError.

    Returns a dict ``level``, ``values`` (complete invariant set: projective — §10.1 canonical-
    frame coordinates of points 6.. in the frame of 1..5; affine — affine coordinates of points
    5.. in the frame of 1..4, i.e. ratios of tetrahedral volumes; similarity — coordinates in the
    frame of points 1..3 with |x1x2| = 1; euclidean — the same unscaled) and ``names``; with
    ``sigma`` (per coordinate of ``points``) or ``cov`` also ``covariance``.
    """
    import numpy as _np

    if level not in _STRATA:
        raise ValueError(f"level must be one of {_STRATA}, got {level!r}")
    if reconstruction is not None:
        if points is not None:
            raise ValueError("give points or reconstruction, not both")
        status = getattr(reconstruction, "status", None)
        if status not in ("ok", "near-critical"):
            raise ValueError(
                f"the self-calibration did not reach a metric reconstruction (status {status!r}: "
                f"{getattr(reconstruction, 'reason', '')}); only its input points' projective "
                "invariants are available")
        points, known = reconstruction.points, "similarity"
    if points is None:
        raise ValueError("points (or reconstruction) are required")
    return _core._point_invariants(_np.asarray(points, float), level, known, plane_at_infinity, sigma, cov)


def transfer_by_reconstruction(ref1, ref2, ref3, x1, x2, P1=None, P2=None, F=None, min_conditioning=1e-3):
    """Transfer by projective reconstruction (seed 001 §6): triangulate from views 1–2,
    resect view 3 by DLT from ≥ 6 reference triplets ``ref1, ref2, ref3``, project the query
    points ``x1, x2``.

    Views 1–2 come from ``P1, P2``, or from ``F`` (x2ᵀ F x1 = 0, cameras [I | 0], [M | e2]), or
    are estimated from the references (≥ 8, normalised 8-point). Returns a dict with ``points``
    (N, 2), ``degenerate`` (points on the baseline of views 1–2: the critical set),
    ``conditioning`` (σ3/σ1 of the unit vectors X, C1, C2: 0 on the baseline), ``reason``, ``P3``.
    """
    import numpy as _np

    ref1, ref2, ref3 = (_np.asarray(a, float) for a in (ref1, ref2, ref3))
    if (P1 is None) != (P2 is None):
        raise ValueError("give both P1 and P2, or neither")
    if P1 is None:
        if F is None:
            F = _core.fundamental_eight_point(ref1, ref2)
        P1, P2 = _core.cameras_from_fundamental(_np.asarray(F, float))
    elif F is not None:
        raise ValueError("give cameras or F, not both")
    return _core._transfer_by_reconstruction(P1, P2, ref1, ref2, ref3, _np.asarray(x1, float),
                                             _np.asarray(x2, float), min_conditioning)


__all__ += ["invariants", "transfer_by_reconstruction"]


def query_options(**options) -> "QueryOptions":
    """A :class:`QueryOptions` (defaults from C++) with the given fields set; ValueError for an
    unknown field or a value out of range."""
    o = _core.QueryOptions()
    for key, value in options.items():
        if key.startswith("_") or not hasattr(o, key) or callable(getattr(o, key)):
            raise ValueError(f"unknown query option {key!r}")
        try:
            setattr(o, key, value)
        except TypeError as exc:
            raise ValueError(f"query option {key}: {exc}") from None
    o.check()
    return o


class InvariantIndex:
    """Invariant-based object index (seed 001 §8): models → codes of their feature groups →
    look-up → hypotheses → verification with a likelihood-ratio acceptance.

    ``kind="plane"`` (planar point models, (N, 2); matches carry a 3×3 homography) or
    ``"space"`` (3D point structures, (N, 3); queried with a reconstruction and its cameras, or
    with two views; matches carry the 3×4 camera that projects the model into the first query
    view), ``level="projective"|"affine"|"similarity"`` (the transformation the query may differ
    by), ``sigma`` (expected noise of the query's image points in pixels — it sets the code
    tolerances through the propagated covariance), ``structure="kdtree"|"hash"``, ``group``
    (points per feature group: 5 or 6 for planes — six points give codes with more degrees of
    freedom, far more selective, notably at the projective level —, 6 for space; default 5 /
    6), ``neighbours`` (grouping: every point with each (group − 1)-subset of its nearest
    neighbours; default 6 for five-point plane groups, 7 otherwise), ``local_affine`` (indexes at
    the projective level, default True: the groups' affine codes — a perspective view is affine
    over a group's few pixels; a space query is coded in the frame that sends its first camera's
    principal plane to infinity, image coordinates and inverse depth — with tolerances widened by
    the query option ``affine_deviation`` (0.02 of the group's radius), verified by homographies
    (space: 4×4 maps fitted to the query's images); False: their projective codes, which are
    noise for groups a few tens of pixels across).
    """

    def __init__(self, kind=None, level=None, sigma=None, structure=None, neighbours=None, group=None,
                 local_affine=None, _impl=None):
        if _impl is None:
            if kind is not None and kind not in ("plane", "space"):
                raise ValueError(f"kind must be 'plane' or 'space', got {kind!r}")
            # Options not given keep the C++ defaults (IndexOptions).
            given = dict(kind=kind, level=level, sigma=None if sigma is None else float(sigma), structure=structure,
                         neighbours=None if neighbours is None else int(neighbours),
                         group=None if group is None else int(group),
                         local_affine=None if local_affine is None else bool(local_affine))
            _impl = _core._InvariantIndex(**{k: v for k, v in given.items() if v is not None})
        self._impl = _impl
        self.kind = _impl.kind

    def add_model(self, name, points=None, lines=None, conics=None, model=None, image=None, max_corners=300,
                  image_features="all"):
        """Add a model from its points: (N, 2) for a plane index (N ≥ 5), (N, 3) for a space
        index (N ≥ 6); or, for a space index, ``model=`` a COLMAP model
        (:func:`stratview.colmap.read_model`) whose 3D points are the model; or, for a plane
        index, ``image=`` an image (path or 2-D uint8 array) whose features are the model
        (:func:`image_feature_points`; ``image_features``: ``"all"`` = corners, segment
        crossings and ellipse centres, or a comma-separated subset of those and ``regions`` —
        MSER centres, the repeatable features of real photographs: ``image_features="regions"``).
        Plane indexes also take ``lines`` (segments
        (M, 4): x1, y1, x2, y2) and ``conics`` (3×3 each), reduced to points by
        :func:`feature_points` (segment intersections; conic centres at the affine and
        similarity levels); space indexes take ``lines`` as 3D segments (M, 6) — x0, y0, z0, x1,
        y1, z1, e.g. a VGG l3d file — reduced to their junctions by :func:`space_feature_points`
        (merged within 0.5 % of the structure's extent)."""
        import numpy as _np

        if lines is not None or conics is not None:
            if self.kind != "plane":
                if conics is not None:
                    raise ValueError("space models take points and lines (conics are not indexed in space)")
                points = space_feature_points(points, lines, merge=_merge_distance(points, lines))
            else:
                points = feature_points(points, lines, conics, level=self.level)

        if image is not None:
            if points is not None or model is not None:
                raise ValueError("give one of points, model, image")
            if self.kind != "plane":
                raise ValueError("an image gives plane models: use kind='plane'")
            points = image_feature_points(image, self.level, image_features, max_corners=max_corners)
        if model is not None:
            if points is not None:
                raise ValueError("give either points or model")
            if self.kind != "space":
                raise ValueError("a COLMAP model is a 3D structure: use kind='space'")
            from . import colmap as _colmap_api

            points = _colmap_api.to_projective(model).points[:, :3]
        if points is None:
            raise ValueError("a model needs points")

        self._impl.add_model(str(name), _np.asarray(points, float))
        return self

    def build(self):
        self._impl.build()
        return self

    def save(self, path):
        self._impl.save(str(path))

    @classmethod
    def load(cls, path):
        return cls(_impl=_core._InvariantIndex.load(str(path)))

    def query(self, points=None, lines=None, conics=None, top_k=5, cameras=None, observations=None, views=None, F=None,
              model=None, image=None, max_corners=300, image_features="all", **options):
        """Ranked matches (``name``, ``score`` (log likelihood ratio), ``transform``, ``accepted``,
        ``inliers``).

        Plane index: ``points`` (N, 2) or ``image=`` (path or 2-D uint8 array: its features, as
        in :meth:`add_model`);
        ``transform`` is the 3×3 homography model → query.
        Space index, either ``points`` (N, 3) or (N, 4) — a reconstruction in the frame of the
        level — with its ``cameras`` (3×4 each) and ``observations`` (one (N, 2) array per
        camera, NaN where unseen), and/or ``lines`` (M, 6) 3D segments in that frame (their
        junctions join the points, observed at their projections), or ``views=(x1, x2)``: matched image points of two views,
        reconstructed projectively here (P1 = [I | 0], P2 from ``F``, or from the normalised
        eight-point F of the matches; projective level only), or ``model=`` a COLMAP model (its
        points, the cameras A_i [R_i | t_i] of its images and their undistorted observations; a
        metric model serves every level). ``transform`` is the 3×4 camera
        projecting the model into the first view; ``transform3d`` the 4×4 map into the
        reconstruction's frame.

        Options: ``tolerance_sigmas``, ``inlier_px``, ``accept_log_lr`` (the false-alarm
        control), ``query_neighbours``, ``max_models`` (models verified, most voted first;
        default max(4·top_k, 64)), ``max_votes_per_code`` (200), ``max_hits_per_code`` (2000: a
        code whose tolerance box holds more codes is skipped as uninformative; counted in
        ``last_uninformative_codes``), ``homography_pose`` (plane, default True: ``transform`` is
        the homography fitted to the verified matches at every level, not the level's map). Plane queries also take ``lines`` and ``conics`` (as in
        :meth:`add_model`). Too few points give an empty list (see ``last_status``)."""
        prepared = _prepare_query(self.kind, self.level, points, lines, conics, cameras, observations, views, F, model,
                                  image, max_corners, image_features)
        r = self._run(prepared, query_options(top_k=top_k, **options))
        self.last_status = r.status
        self.last_query_codes = r.query_codes
        self.last_candidates = r.candidates
        self.last_uninformative_codes = r.uninformative_codes
        self.last_result = r
        return list(r.matches)

    def _run(self, prepared, options):
        """The C++ query of a prepared query (:func:`_prepare_query`) with QueryOptions."""
        if prepared[0] != self.kind:
            raise ValueError(f"a {prepared[0]} query for a {self.kind} index")
        if self.kind == "plane":
            return self._impl.query(prepared[1], options)
        return self._impl.query_space(prepared[1], prepared[2], prepared[3], options)

    def candidates(self, code, tolerance, closest=0, max_hits=0):
        """Indices of the stored codes inside ``code ± tolerance`` (the raw look-up, requires
        :meth:`build`); with ``closest`` > 0 only that many, closest first in the tolerance-scaled
        distance; none when the box holds more than ``max_hits`` (> 0) codes."""
        import numpy as _np

        return _np.asarray(self._impl.candidates(_np.asarray(code, float), _np.asarray(tolerance, float), closest, max_hits),
                           dtype=_np.int64)

    def candidates_in_box(self, code, lo, hi, closest=0, max_hits=0):
        """Indices of the stored codes inside the box ``[lo, hi]`` about ``code`` — the box a query
        group casts (:func:`group_code_box`); ``closest`` and ``max_hits`` as in :meth:`candidates`,
        the distance scaled by the larger half-width of the box per dimension."""
        import numpy as _np

        return _np.asarray(self._impl.candidates_in_box(_np.asarray(code, float), _np.asarray(lo, float),
                                                        _np.asarray(hi, float), closest, max_hits), dtype=_np.int64)

    def stored_code(self, i):
        """The ``i``-th stored code (look-up order)."""
        return self._impl.stored_code(i)

    level = property(lambda self: self._impl.level)
    sigma = property(lambda self: self._impl.sigma)
    structure = property(lambda self: self._impl.structure)
    neighbours = property(lambda self: self._impl.neighbours)
    group = property(lambda self: self._impl.group)
    local_affine = property(lambda self: self._impl.local_affine)
    num_models = property(lambda self: self._impl.num_models)
    num_codes = property(lambda self: self._impl.num_codes)
    memory_bytes = property(lambda self: self._impl.memory_bytes)
    model_names = property(lambda self: self._impl.model_names)

    def __repr__(self):
        return (f"<InvariantIndex {self.kind}/{self.level} {self.num_models} models, {self.num_codes} codes, "
                f"{self.structure}>")


def _prepare_query(kind, level, points, lines, conics, cameras, observations, views, F, model, image, max_corners,
                   image_features):
    """The arrays a query of an index of this kind and level is made of, from the features
    :meth:`InvariantIndex.query` takes: ("plane", points) or ("space", points, cameras,
    observations)."""
    import numpy as _np

    if kind != "plane" and lines is not None:
        if conics is not None:
            raise ValueError("space queries take points and lines (conics are not indexed in space)")
        if cameras is None:
            raise ValueError("a space query with lines needs its cameras (the junctions are projected into them)")
        points, observations = _with_junctions(points, lines, cameras, observations)
        lines = None
    if lines is not None or conics is not None:
        if kind != "plane":
            raise ValueError("space queries take points and lines (conics are not indexed in space)")
        if image is not None:
            raise ValueError("give either an image or features (points, lines, conics)")
        points = feature_points(points, lines, conics, level=level)

    if kind == "plane":
        if image is not None:
            if points is not None:
                raise ValueError("give either points or image")
            points = image_feature_points(image, level, image_features, max_corners=max_corners)
        if points is None:
            raise ValueError("a query needs points")
        if cameras is not None or observations is not None or views is not None:
            raise ValueError("cameras/observations/views are for space indexes")
        return ("plane", _np.asarray(points, float))
    else:
        if model is not None:
            if points is not None or cameras is not None or observations is not None or views is not None:
                raise ValueError("give either model or points/cameras/observations/views")
            points, cameras, observations = colmap_space_query(model)
        if views is not None:
            if points is not None or cameras is not None or observations is not None:
                raise ValueError("give either views=(x1, x2) or points with cameras and observations")
            if level != "projective":
                raise ValueError("views=(x1, x2) give a projective reconstruction: use a projective space index, "
                                 "or pass an affine/metric reconstruction with its cameras")
            points, cameras, observations = two_view_reconstruction(views[0], views[1], F)
        if points is None or cameras is None or observations is None:
            raise ValueError("a space query needs points, cameras and observations (or views=(x1, x2))")
        return ("space", _np.asarray(points, float), [_np.asarray(P, float) for P in cameras],
                [_np.asarray(o, float) for o in observations])


def _merge_distance(points, lines):
    """Junctions closer than 0.5 % of the structure's extent count once."""
    import numpy as _np

    parts = [_np.asarray(lines, float).reshape(-1, 3)]
    if points is not None:
        p = _np.asarray(points, float)
        parts.append(p[:, :3] / p[:, 3:] if p.shape[1] == 4 else p)
    allp = _np.vstack(parts)
    return 0.005 * float(_np.linalg.norm(allp.max(0) - allp.min(0)))


def _with_junctions(points, lines, cameras, observations):
    """A space query's points and observations with the junctions of its 3D lines appended (each
    junction observed at its projection in every camera)."""
    import numpy as _np

    J = space_feature_points(None, lines, merge=_merge_distance(points, lines))
    Ps = [_np.asarray(P, float) for P in cameras]
    if points is None:
        pts = _np.c_[J, _np.ones(len(J))]
        obs = [_np.zeros((0, 2)) for _ in Ps]
    else:
        p = _np.asarray(points, float)
        pts = _np.vstack([p if p.shape[1] == 4 else _np.c_[p, _np.ones(len(p))], _np.c_[J, _np.ones(len(J))]])
        if observations is None:
            raise ValueError("a space query needs observations for its points")
        obs = [_np.asarray(o, float) for o in observations]
    proj = []
    for P, o in zip(Ps, obs):
        y = _np.c_[J, _np.ones(len(J))] @ P.T
        proj.append(_np.vstack([o, y[:, :2] / y[:, 2:]]))
    return pts, proj


def space_feature_points(points=None, lines=None, neighbours=None, reach=None, meet=None, min_angle_deg=None,
                         merge=None):
    """(N, 3) points for a space index from 3D points and line segments (M, 6) — x0, y0, z0, x1,
    y1, z1, e.g. VGG l3d (C++ recognition/features.h): the points and the junctions of each
    segment's line with its ``neighbours`` nearest segments' lines that meet it (common
    perpendicular ≤ ``meet`` × the shorter length, angle ≥ ``min_angle_deg``, within ``reach``
    lengths of both midpoints); a junction within ``merge`` of a point kept before is dropped.
    Options not given keep the C++ defaults (JunctionOptions; ``help(stratview._core.space_feature_points)``
    shows them)."""
    import numpy as _np

    pts = None if points is None else _np.asarray(points, float)
    if pts is not None and pts.ndim == 2 and pts.shape[1] == 4:
        pts = pts[:, :3] / pts[:, 3:]
    segs = None if lines is None else _np.asarray(lines, float)
    given = dict(neighbours=neighbours, reach=reach, meet=meet, min_angle_deg=min_angle_deg, merge=merge)
    return _core.space_feature_points(pts, segs, **{k: v for k, v in given.items() if v is not None})


def feature_points(points=None, lines=None, conics=None, level="affine", neighbours=None, reach=None, merge_px=None):
    """(N, 2) points for the invariant index from mixed planar features (C++
    recognition/features.h): the given points, the intersection of each line segment
    (x1, y1, x2, y2) with its ``neighbours`` nearest segments (kept within ``reach`` segment
    lengths of both midpoints), and the centres of the conics (affine and similarity levels only:
    the centre is not a projective construction; ValueError at the projective level). With
    ``merge_px`` > 0 a derived point within that distance of one kept before is dropped. Options
    not given keep the C++ defaults (DerivedPointOptions; ``help(stratview._core.feature_points)`` shows
    them)."""
    import numpy as _np

    pts = None if points is None else _np.asarray(points, float)
    segs = None if lines is None else _np.asarray(lines, float)
    cs = None if conics is None else [_np.asarray(c, float) for c in conics]
    given = dict(neighbours=neighbours, reach=reach, merge_px=merge_px)
    return _core.feature_points(pts, segs, cs, level, **{k: v for k, v in given.items() if v is not None})


def detect_segments(image, min_length=15.0):
    """Line segments (M, 4) — x1, y1, x2, y2 — of an image file or 2-D uint8 grey array by
    OpenCV's line segment detector (LSD), shorter than ``min_length`` px dropped."""
    from . import _vision

    return _vision.detect_segments(image, min_length)


def detect_ellipses(image, min_points=24, max_residual=0.75, min_coverage=0.85, min_axis=4.0):
    """Ellipses of an image (file or 2-D uint8 grey array) as conics (3×3, xᵀ C x = 0, negative
    inside): Canny edges → contours → direct least-squares ellipse fits, kept when the contour
    has ≥ ``min_points`` points, an RMS residual ≤ ``max_residual`` px, points in ≥
    ``min_coverage`` of 36 sectors around the ellipse and semi-axes ≥ ``min_axis`` px."""
    from . import _vision

    return list(_vision.detect_ellipses(image, min_points, max_residual, min_coverage, min_axis))


def image_feature_points(image, level="affine", features="all", max_corners=300, merge_px=3.0):
    """(N, 2) points of an image for a plane index: its corners, the crossings of its line
    segments' lines (:func:`detect_segments` → :func:`feature_points`) and its ellipses' centres
    (affine and similarity levels only), and — when asked for — the centres of its stable regions
    (:func:`detect_regions`, MSER), a point within ``merge_px`` of one kept before dropped.
    ``features``: ``"all"`` (corners, segments, ellipses) or a comma-separated subset of
    ``corners``, ``segments``, ``ellipses``, ``regions``."""
    from . import _vision

    kinds = {"corners", "segments", "ellipses", "regions"}
    chosen = {"corners", "segments", "ellipses"} if features == "all" else {f.strip() for f in features.split(",")}
    unknown = chosen - kinds
    if unknown or not chosen:
        raise ValueError(f"image features are 'all' or a subset of {', '.join(sorted(kinds))}; got {features!r}")
    return _vision.image_feature_points(image, level, "corners" in chosen, "segments" in chosen, "ellipses" in chosen,
                                        max_corners, merge_px, "regions" in chosen)


def detect_regions(image, delta=5, min_area=30, max_area=3000, min_separation=1.5):
    """Centres of maximally stable extremal regions (MSER, stratview::vision, OpenCV) of an image
    file or a 2-D uint8 grey array: (N, 2) pixel coordinates, (0, 0) the centre of the top-left
    pixel; each region's pixel centroid, nested regions with centres within ``min_separation``
    px counted once. Centroids are affine-covariant, so far more repeatable under a change of
    viewpoint than corners (graf1 → graf3: 44 % within 2 px against 24 %)."""
    from . import _vision

    return _vision.detect_regions(image, delta, min_area, max_area, min_separation)


def detect_corners(image, max_corners=300, quality=0.01, min_distance=8.0):
    """Shi–Tomasi corners refined to sub-pixel accuracy (stratview::vision, OpenCV) of an image
    file or a 2-D uint8 grey array: (N, 2) pixel coordinates, (0, 0) the centre of the top-left
    pixel."""
    import os as _os

    import numpy as _np

    from . import _vision

    if isinstance(image, (str, bytes, _os.PathLike)):
        return _vision.detect_corners_file(_os.fspath(image), max_corners, quality, min_distance)
    a = _np.asarray(image)
    if a.ndim != 2 or a.dtype != _np.uint8:
        raise ValueError(f"an image array must be 2-D uint8 (grey), got shape {a.shape} dtype {a.dtype}")
    return _vision.detect_corners_array(a, max_corners, quality, min_distance)


def colmap_space_query(model):
    """A COLMAP model as a space query: ``(X (N, 4), cameras, observations)`` with the cameras
    A_i [R_i | t_i] of its images and, per image, the (N, 2) undistorted observations (NaN where
    the image does not see a point)."""
    import numpy as _np

    from . import colmap as _colmap_api

    imp = _colmap_api.to_projective(model)
    X = _np.asarray(imp.points)
    cams, pts, xy = imp.observations
    obs = [_np.full((len(X), 2), _np.nan) for _ in imp.cameras]
    for c, p, x in zip(cams, pts, xy):
        obs[int(c)][int(p)] = x
    return X, list(imp.cameras), obs


def two_view_reconstruction(x1, x2, F=None):
    """Projective reconstruction of matched points (N, 2) of two views: ``(X (N, 4), [P1, P2],
    [x1, x2])`` with P1 = [I | 0] and P2 from F (seed 001 Prop. 4.6; F from the normalised eight
    point algorithm of the matches when not given; x2ᵀ F x1 = 0), each point triangulated by least
    squares on its reprojection error."""
    import numpy as _np

    x1 = _np.asarray(x1, float)
    x2 = _np.asarray(x2, float)
    if x1.ndim != 2 or x1.shape[1] != 2 or x1.shape != x2.shape:
        raise ValueError(f"x1 and x2 must both have shape (N, 2), got {x1.shape} and {x2.shape}")
    h1 = _np.column_stack([x1, _np.ones(len(x1))])
    h2 = _np.column_stack([x2, _np.ones(len(x2))])
    if F is None:
        F = _core.fundamental_eight_point(h1, h2)
    P1, P2 = _core.cameras_from_fundamental(_np.asarray(F, float))
    # Least squares on the reprojection error (the DLT point is far from it under forward motion,
    # and a space query's tolerances are that estimate's covariance).
    X = _np.array([_core.triangulate([P1, P2], _np.array([a, b]), refine=True) for a, b in zip(h1, h2)]).reshape(-1, 4)
    return X, [P1, P2], [x1, x2]


__all__ += ["InvariantIndex", "query_options", "two_view_reconstruction", "colmap_space_query", "detect_corners", "feature_points",
            "detect_segments", "detect_ellipses", "image_feature_points", "space_feature_points"]


def c_library(name: str = "stratview_c") -> str:
    """Path of the C API's shared library shipped in the package (``"stratview_c"``: the core,
    <stratview/stratview.h>; ``"stratview_colmap_c"``: the COLMAP plugin), for ctypes / cffi
    users. Raises FileNotFoundError when the package was built without it."""
    import glob
    import os

    here = os.path.dirname(os.path.abspath(__file__))
    found = sorted(glob.glob(os.path.join(here, f"lib{name}.so*")), key=len)
    if not found:
        raise FileNotFoundError(f"lib{name}.so is not in {here} (build with scikit-build-core: pip install .)")
    return found[0]


__all__ += ["c_library"]
