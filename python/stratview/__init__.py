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


def locate_plane_at_infinity(Ps, method: str = "modulus", H_inf_12=None, options=None):
    """The plane at infinity (a 4-vector, π∞ᵀX = 0) of a projective reconstruction.

    ``method="modulus"``: ≥ 3 views with constant intrinsics, no scene knowledge (§7.3).
    ``method="homography"``: from the infinity homography ``H_inf_12`` of the first pair
    (e.g. from vanishing points, §7.2). Returns ``(plane, info)``.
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
    raise ValueError(f"method must be 'modulus' or 'homography', got {method!r}")


def upgrade(Ps, points=None, plane_at_infinity=None, options=None):
    """Projective → affine → metric for constant intrinsics (seed 000 §6.4, §7.3, eq. 50).

    Returns the MetricUpgrade (``cameras`` = Ps[i] @ H, ``A`` per view, ``H``, ``status``,
    ``plane_at_infinity``, ``calibration``) and, if ``points`` ((N, 4) homogeneous) are given,
    the metric points H⁻¹ X as a second value. Not yet: metric bundle adjustment, varying
    intrinsics, critical-motion classification (see the open self-calibration issue).
    """
    import numpy as _np

    if plane_at_infinity is None:
        res = _core.upgrade_constant_intrinsics(Ps, options or _core.PlaneAtInfinityOptions())
    else:
        res = _core.upgrade_with_plane_at_infinity(Ps, plane_at_infinity)
    if points is None:
        return res
    if res.status != "ok":
        return res, None
    X = _np.asarray(points, float)
    return res, _np.linalg.solve(res.H, X.T).T


__all__ += ["locate_plane_at_infinity", "upgrade"]
