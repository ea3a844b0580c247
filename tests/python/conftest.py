"""Shared pytest fixtures: seeded synthetic scenes and access to ../shared/data."""

from __future__ import annotations

import os
import pathlib

import numpy as np
import pytest

import stratview as sv
from stratview.demo import quiet_colmap

quiet_colmap()  # pycolmap's glog lines would flood the test log (pytest -s)

REPO = pathlib.Path(__file__).resolve().parents[2]
TOL = 1e-9  # relative tolerance of the seed identities


def rel(a, b) -> float:
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.linalg.norm(a - b) / max(np.linalg.norm(a), np.linalg.norm(b), 1e-300))


def rel_up_to_scale(a, b) -> float:
    return sv.relative_error_up_to_scale(np.asarray(a, float), np.asarray(b, float))


@pytest.fixture
def rng():
    return sv.Random(1234)


@pytest.fixture(params=range(10), ids=lambda s: f"seed{s}")
def pair(request):
    """A seeded random pair of finite cameras and a few exact correspondences."""
    r = sv.Random(100 + request.param)
    P1, P2 = r.camera(), r.camera()
    X = np.array([r.point_near_origin() for _ in range(12)])
    return P1, P2, X, (P1 @ X.T).T, (P2 @ X.T).T


def shared_data_dir() -> pathlib.Path:
    return pathlib.Path(os.environ.get("STRATVIEW_SHARED_DATA", REPO.parent / "shared" / "data"))


@pytest.fixture
def shared_data():
    """../shared/data (or $STRATVIEW_SHARED_DATA): skip when absent, fail under CI=true."""
    d = shared_data_dir()
    if not d.is_dir():
        msg = f"shared data not found at {d} (set STRATVIEW_SHARED_DATA)"
        if os.environ.get("CI", "").lower() == "true":
            pytest.fail(msg)
        pytest.skip(msg)
    return d
