"""The C API through ctypes (no pybind11 in between): the ABI a C-speaking language sees."""

import ctypes

import numpy as np
import pytest

import stratview as sv

try:
    LIB = ctypes.CDLL(sv.c_library())
except FileNotFoundError as e:  # a build tree without the wheel's layout
    pytest.skip(str(e), allow_module_level=True)

D = ctypes.POINTER(ctypes.c_double)
LIB.sv_version.restype = ctypes.c_char_p
LIB.sv_context_create.restype = ctypes.c_void_p
LIB.sv_context_destroy.argtypes = [ctypes.c_void_p]
LIB.sv_context_last_error.restype = ctypes.c_char_p
LIB.sv_context_last_error.argtypes = [ctypes.c_void_p]
LIB.sv_fundamental_from_projections.argtypes = [ctypes.c_void_p, D, D, D]
LIB.sv_six_point_invariants.argtypes = [ctypes.c_void_p, D, D]
LIB.sv_upgrade.argtypes = [ctypes.c_void_p, ctypes.c_size_t, D, ctypes.c_size_t, D, ctypes.c_size_t, D,
                           ctypes.c_void_p, ctypes.POINTER(ctypes.c_void_p)]
LIB.sv_upgrade_result_status.argtypes = [ctypes.c_void_p]
LIB.sv_upgrade_result_num_cameras.argtypes = [ctypes.c_void_p]
LIB.sv_upgrade_result_num_cameras.restype = ctypes.c_size_t
LIB.sv_upgrade_result_camera.argtypes = [ctypes.c_void_p, ctypes.c_size_t, D, D]
LIB.sv_upgrade_result_destroy.argtypes = [ctypes.c_void_p]


def ptr(a):
    return a.ctypes.data_as(D)


@pytest.fixture()
def ctx():
    c = LIB.sv_context_create()
    yield c
    LIB.sv_context_destroy(c)


def test_version_and_fundamental_match_the_python_bindings(ctx):
    assert LIB.sv_version().decode() == "0.1.0"
    rng = np.random.default_rng(3)
    for _ in range(5):
        P1, P2 = rng.normal(size=(3, 4)), rng.normal(size=(3, 4))
        F = np.zeros(9)
        assert LIB.sv_fundamental_from_projections(ctx, ptr(np.ascontiguousarray(P1)), ptr(np.ascontiguousarray(P2)), ptr(F)) == 0
        ref = np.asarray(sv.fundamental_from_projections(P1, P2))
        assert np.allclose(F.reshape(3, 3), ref, rtol=0, atol=1e-12 * np.abs(ref).max())
    P = np.ascontiguousarray(rng.normal(size=(3, 4)))
    assert LIB.sv_fundamental_from_projections(ctx, ptr(P), ptr(P), ptr(np.zeros(9))) == -2  # same centre
    bad = np.full(12, np.nan)
    assert LIB.sv_fundamental_from_projections(ctx, ptr(bad), ptr(bad), ptr(np.zeros(9))) == -1
    assert b"finite" in LIB.sv_context_last_error(ctx)


def test_six_point_invariants_match_the_python_default_form(ctx):
    X = np.random.default_rng(4).normal(size=(6, 3))
    out = np.zeros(3)
    assert LIB.sv_six_point_invariants(ctx, ptr(np.ascontiguousarray(X)), ptr(out)) == 0
    assert np.allclose(out, np.asarray(sv.six_point_invariants(X)), rtol=1e-12)
    X[:4, 2] = 0.0  # four coplanar points
    assert LIB.sv_six_point_invariants(ctx, ptr(np.ascontiguousarray(X)), ptr(out)) == -2


def test_upgrade_recovers_the_intrinsics_of_a_projective_frame(ctx):
    rng = np.random.default_rng(5)
    K = np.array([[900.0, 0, 400], [0, 900, 300], [0, 0, 1]])
    Hinv = np.linalg.inv(np.eye(4) + np.vstack([np.zeros((3, 4)), [0.03, -0.02, 0.01, 0]]))
    Xw = rng.uniform(-1, 1, (40, 3))
    cams, obs = [], []
    for v in range(6):
        w = rng.normal(scale=0.3, size=3)
        th = np.linalg.norm(w)
        k = w / th
        Kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
        R = np.eye(3) + np.sin(th) * Kx + (1 - np.cos(th)) * Kx @ Kx
        P = K @ np.hstack([R, np.array([[0.2 * rng.normal()], [0.2 * rng.normal()], [5.0]])])
        cams.append(P @ Hinv)
        x = (P @ np.hstack([Xw, np.ones((40, 1))]).T).T
        obs += [[v, p, x[p, 0] / x[p, 2], x[p, 1] / x[p, 2]] for p in range(40)]
    Xh = (np.linalg.inv(Hinv) @ np.hstack([Xw, np.ones((40, 1))]).T).T
    pts = np.ascontiguousarray(Xh[:, :3] / Xh[:, 3:])
    cams = np.ascontiguousarray(np.array(cams).reshape(6, 12))
    obs = np.ascontiguousarray(np.array(obs))
    res = ctypes.c_void_p()
    assert LIB.sv_upgrade(ctx, 6, ptr(cams), 40, ptr(pts), len(obs), ptr(obs), None, ctypes.byref(res)) == 0
    try:
        assert LIB.sv_upgrade_result_status(res) == 0
        assert LIB.sv_upgrade_result_num_cameras(res) == 6
        Kout = np.zeros(9)
        assert LIB.sv_upgrade_result_camera(res, 0, None, ptr(Kout)) == 0
        assert np.allclose(Kout.reshape(3, 3), K, atol=1e-4)
    finally:
        LIB.sv_upgrade_result_destroy(res)
    # Bad input is a code and a message, never a crash.
    assert LIB.sv_upgrade(ctx, 6, None, 0, None, 0, None, None, ctypes.byref(res)) == -1
    assert b"NULL" in LIB.sv_context_last_error(ctx)
    obs[0, 0] = 17
    assert LIB.sv_upgrade(ctx, 6, ptr(cams), 40, ptr(pts), len(obs), ptr(obs), None, ctypes.byref(res)) == -1
    assert b"out of range" in LIB.sv_context_last_error(ctx)


def test_the_colmap_plugin_library_loads_and_refuses_missing_files(ctx, tmp_path):
    lib = ctypes.CDLL(sv.c_library("stratview_colmap_c"))
    lib.sv_colmap_reconstruct.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_char_p, ctypes.c_void_p]
    assert lib.sv_colmap_reconstruct(ctx, b"/nonexistent.db", str(tmp_path).encode(), None) == -3
    assert b"nonexistent" in LIB.sv_context_last_error(ctx)
