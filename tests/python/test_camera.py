import numpy as np
import pytest

import stratview as sv
from conftest import TOL, rel, rel_up_to_scale


def test_decompose_camera_reproduces_the_camera(pair):
    P1 = pair[0]
    d = sv.decompose_camera(P1)
    assert rel(sv.compose_camera(d.A, d.R, d.T, d.scale), P1) < TOL
    assert np.allclose(d.R @ d.R.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(d.R) == pytest.approx(1.0, abs=1e-12)
    assert d.A[2, 2] == 1.0 and d.A[1, 0] == 0 and d.A[2, 0] == 0 and d.A[2, 1] == 0
    assert d.A[0, 0] > 0 and d.A[1, 1] > 0
    assert rel(d.center, sv.optical_center(P1)[:3]) < TOL
    assert np.linalg.norm(P1 @ sv.optical_center(P1)) < 1e-12 * np.linalg.norm(P1) * 10


def test_kruppa_round_trip(rng):
    for _ in range(20):
        A = rng.intrinsics()
        K = sv.kruppa_from_intrinsics(A)
        assert rel(K, A @ A.T) < 1e-15
        assert rel(sv.intrinsics_from_kruppa(K), A) < TOL
        assert rel(sv.intrinsics_from_kruppa(5.0 * K), A) < TOL
        assert rel(sv.image_of_absolute_conic(A), np.linalg.inv(K)) < TOL


def test_classify_camera_hierarchy(rng):
    R, T = rng.rotation(), np.array([0.1, 0.2, 5.0])
    A = np.array([[800.0, 2.0, 320], [0, 900, 240], [0, 0, 1]])
    assert sv.classify_camera(sv.compose_camera(A, R, T)) == "finite"
    A[0, 1] = 0
    assert sv.classify_camera(sv.compose_camera(A, R, T)) == "zero_skew"
    A[1, 1] = 800
    assert sv.classify_camera(sv.compose_camera(A, R, T)) == "pinhole"
    assert sv.classify_camera(sv.compose_camera(np.eye(3), R, T)) == "calibrated"
    P = sv.compose_camera(A, R, T)
    P[:, 2] = P[:, 0] + P[:, 1]
    assert sv.classify_camera(P) == "general_projective"
    opts = sv.CameraClassOptions()
    opts.skew_tol = 0.01
    A[0, 1] = 1.0  # 1/800 < 0.01: counts as zero skew
    assert sv.classify_camera(sv.compose_camera(A, R, T), opts) == "pinhole"


@pytest.mark.parametrize(
    "bad, what",
    [
        (np.zeros((3, 3)), "shape"),
        (np.zeros((4, 3)), "shape"),
        (np.ones(12), "shape"),
    ],
)
def test_wrong_shapes_raise_value_error(bad, what):
    with pytest.raises(ValueError, match=what):
        sv.decompose_camera(bad)


def test_bad_cameras_raise_value_error(rng):
    P = rng.camera()
    P[0, 1] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        sv.decompose_camera(P)
    P = rng.camera()
    P[2] = 2 * P[0]
    with pytest.raises(ValueError, match="rank"):
        sv.optical_center_homogeneous(P)
    P = rng.camera()
    P[:, 2] = P[:, 0] - P[:, 1]
    assert not sv.is_finite_camera(P)
    with pytest.raises(ValueError, match="infinity"):
        sv.optical_center(P)
    assert abs(sv.optical_center_homogeneous(P)[3]) < 1e-12
    assert "view 2 has its optical centre at infinity" in sv.finite_camera_defect(P, "view 2")
    assert sv.finite_camera_defect(rng.camera()) == ""
    assert "zero matrix" in sv.finite_camera_defect(np.zeros((3, 4)))
    with pytest.raises(ValueError, match="shape"):
        sv.finite_camera_defect(np.eye(3))


def test_bad_kruppa_raises_value_error():
    with pytest.raises(ValueError, match="positive definite"):
        sv.intrinsics_from_kruppa(np.diag([1.0, -2.0, 3.0]))
    K = np.eye(3)
    K[0, 1] = 0.3
    with pytest.raises(ValueError, match="symmetric"):
        sv.intrinsics_from_kruppa(K)
    with pytest.raises(ValueError):
        sv.kruppa_from_intrinsics(np.array([[1.0, 0, 0], [1, 1, 0], [0, 0, 1]]))
