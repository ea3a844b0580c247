"""The installed package: API surface, stubs, demo."""

import pathlib
import shutil
import subprocess
import sys

import numpy as np
import pytest

import stratview as sv

REPO = pathlib.Path(__file__).resolve().parents[2]


def test_api_names_from_the_issue_exist():
    for name in [
        "decompose_camera", "kruppa_from_intrinsics", "intrinsics_from_kruppa",
        "fundamental_from_projections", "epipoles", "epipolar_projection", "infinity_homography",
        "is_compatible_homography", "plane_vector", "cameras_from_fundamental", "triangulate",
        "essential_decompose", "canonical_two_view",
    ]:
        assert callable(getattr(sv, name)), name
    assert sv.__version__ == "0.1.0"
    assert "x2ᵀ F x1 = 0" in sv.fundamental_from_projections.__doc__


def test_package_ships_py_typed_and_stubs():
    pkg = pathlib.Path(sv.__file__).parent
    assert (pkg / "py.typed").exists()
    assert (pkg / "_core.pyi").exists()


def test_committed_stubs_match_the_extension(tmp_path):
    pytest.importorskip("pybind11_stubgen")
    subprocess.run(
        [sys.executable, "-m", "pybind11_stubgen", "stratview._core", "-o", str(tmp_path),
         "--exit-code"],
        check=True, cwd=tmp_path, capture_output=True,
    )
    generated = (tmp_path / "stratview" / "_core.pyi").read_text()
    committed = (REPO / "python" / "stratview" / "_core.pyi").read_text()
    assert generated == committed, "stubs are stale: run scripts/gen_stubs.sh"


def test_demo_runs_and_all_identities_hold():
    from stratview import demo

    rows = demo.run(seed=7)
    assert len(rows) >= 8
    assert max(r[2] for r in rows) < 1e-9


def test_numpy_inputs_are_cast():
    # Lists and integer arrays are accepted (forcecast); results are float arrays.
    P1 = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]
    P2 = np.array([[1, 0, 0, 1], [0, 1, 0, 0], [0, 0, 1, 0]])
    F = sv.fundamental_from_projections(P1, P2)
    assert F.dtype == np.float64 and F.shape == (3, 3)
