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


__all__ = [name for name in dir(_core) if not name.startswith("_")] + ["canonical_two_view"]
