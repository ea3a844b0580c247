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


def test_canonical_form_and_transfer_through_the_c_abi(ctx):
    rng = np.random.default_rng(8)
    P = [np.ascontiguousarray(rng.normal(size=(3, 4))) for _ in range(3)]
    LIB.sv_canonical_two_view.argtypes = [ctypes.c_void_p, ctypes.c_int, D, D, D, D, D]
    first, second, T = np.zeros(12), np.zeros(12), np.zeros(16)
    assert LIB.sv_canonical_two_view(ctx, 1, ptr(P[0]), ptr(P[1]), ptr(first), ptr(second), ptr(T)) == 0
    ref = sv.canonical_two_view(P[0], P[1], "affine")
    assert np.allclose(second.reshape(3, 4), ref.second, rtol=1e-12, atol=1e-12)
    assert np.allclose(second.reshape(3, 4) @ T.reshape(4, 4), P[1], rtol=1e-9, atol=1e-9)
    LIB.sv_trifocal_transfer.argtypes = [ctypes.c_void_p, D, D, D, D, D, D]
    X = np.array([0.3, -0.2, 0.5, 1.0])
    x = [(Pi @ X)[:2] / (Pi @ X)[2] for Pi in P]
    out = np.zeros(2)
    assert LIB.sv_trifocal_transfer(ctx, ptr(P[0]), ptr(P[1]), ptr(P[2]), ptr(np.ascontiguousarray(x[0])),
                                    ptr(np.ascontiguousarray(x[1])), ptr(out)) == 0
    assert np.allclose(out, x[2], rtol=1e-8)


def test_index_through_the_c_abi_answers_as_the_python_index(ctx, tmp_path):
    class IndexOptions(ctypes.Structure):
        _fields_ = [("struct_size", ctypes.c_size_t), ("kind", ctypes.c_int), ("level", ctypes.c_int),
                    ("sigma", ctypes.c_double), ("structure", ctypes.c_int), ("group", ctypes.c_int),
                    ("neighbours", ctypes.c_int)]

    LIB.sv_index_options_init.argtypes = [ctypes.POINTER(IndexOptions)]
    LIB.sv_index_create.argtypes = [ctypes.c_void_p, ctypes.POINTER(IndexOptions), ctypes.POINTER(ctypes.c_void_p)]
    LIB.sv_index_add_model.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_char_p, ctypes.c_size_t, D]
    LIB.sv_index_build.argtypes = [ctypes.c_void_p, ctypes.c_void_p]
    LIB.sv_index_save.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_char_p]
    LIB.sv_index_destroy.argtypes = [ctypes.c_void_p]
    LIB.sv_index_query.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_size_t, D, ctypes.c_void_p,
                                   ctypes.POINTER(ctypes.c_void_p)]
    LIB.sv_query_result_num_matches.argtypes = [ctypes.c_void_p]
    LIB.sv_query_result_num_matches.restype = ctypes.c_size_t
    LIB.sv_query_result_match.argtypes = [ctypes.c_void_p, ctypes.c_size_t, ctypes.POINTER(ctypes.c_char_p),
                                          D, ctypes.POINTER(ctypes.c_int), ctypes.POINTER(ctypes.c_int), D]
    LIB.sv_query_result_destroy.argtypes = [ctypes.c_void_p]
    o = IndexOptions()
    LIB.sv_index_options_init(ctypes.byref(o))
    assert o.struct_size == ctypes.sizeof(IndexOptions)
    o.level, o.sigma = 1, 0.5  # affine
    g = np.random.default_rng(2)
    models = [np.ascontiguousarray(g.uniform(0, 640, (30, 2))) for _ in range(6)]
    idx = ctypes.c_void_p()
    assert LIB.sv_index_create(ctx, ctypes.byref(o), ctypes.byref(idx)) == 0
    for i, m in enumerate(models):
        assert LIB.sv_index_add_model(ctx, idx, f"m{i}".encode(), 30, ptr(m)) == 0
    assert LIB.sv_index_build(ctx, idx) == 0
    path = tmp_path / "c.svx"
    assert LIB.sv_index_save(ctx, idx, str(path).encode()) == 0
    q = np.ascontiguousarray(models[2] @ np.array([[1.1, 0.1], [-0.2, 0.9]]).T + [4, -3] + g.normal(0, 0.3, (30, 2)))
    res = ctypes.c_void_p()
    assert LIB.sv_index_query(ctx, idx, 30, ptr(q), None, ctypes.byref(res)) == 0
    try:
        py = sv.InvariantIndex.load(path).query(points=q)  # the file the C library wrote
        assert LIB.sv_query_result_num_matches(res) == len(py) > 0
        name, score, acc, inl, T = ctypes.c_char_p(), ctypes.c_double(), ctypes.c_int(), ctypes.c_int(), np.zeros(12)
        assert LIB.sv_query_result_match(res, 0, ctypes.byref(name), ctypes.byref(score), ctypes.byref(acc),
                                         ctypes.byref(inl), ptr(T)) == 0
        assert name.value.decode() == py[0].name == "m2" and acc.value == 1 and score.value == py[0].score
        assert np.allclose(T[:9].reshape(3, 3), py[0].transform)
    finally:
        LIB.sv_query_result_destroy(res)
        LIB.sv_index_destroy(idx)


def test_colmap_model_read_and_upgrade_through_the_c_abi(ctx, tmp_path):
    pycolmap = pytest.importorskip("pycolmap")
    import stratview.colmap  # noqa: F401 (sv.colmap)

    lib = ctypes.CDLL(sv.c_library("stratview_colmap_c"))
    lib.sv_colmap_model_read.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.POINTER(ctypes.c_void_p)]
    lib.sv_colmap_model_num_images.argtypes = [ctypes.c_void_p]
    lib.sv_colmap_model_num_images.restype = ctypes.c_size_t
    lib.sv_colmap_model_num_points.argtypes = [ctypes.c_void_p]
    lib.sv_colmap_model_num_points.restype = ctypes.c_size_t
    lib.sv_colmap_model_image.argtypes = [ctypes.c_void_p, ctypes.c_size_t, ctypes.POINTER(ctypes.c_char_p), D, D]
    lib.sv_colmap_model_point.argtypes = [ctypes.c_void_p, ctypes.c_size_t, D, ctypes.POINTER(ctypes.c_size_t)]
    lib.sv_colmap_model_destroy.argtypes = [ctypes.c_void_p]
    lib.sv_colmap_upgrade.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_char_p, ctypes.c_void_p]
    o = pycolmap.SyntheticDatasetOptions()
    o.num_frames_per_rig = 7
    o.num_points3D = 200
    o.camera_model_id = pycolmap.CameraModelId.SIMPLE_PINHOLE
    o.camera_params = [850.0, 512.0, 384.0]
    pycolmap.set_random_seed(30)
    rec = pycolmap.synthesize_dataset(o)
    rec.write_binary(str(tmp_path))
    m = ctypes.c_void_p()
    assert lib.sv_colmap_model_read(ctx, str(tmp_path).encode(), ctypes.byref(m)) == 0
    try:
        assert lib.sv_colmap_model_num_images(m) == len(rec.images) and lib.sv_colmap_model_num_points(m) == 200
        name, P, K = ctypes.c_char_p(), np.zeros(12), np.zeros(9)
        assert lib.sv_colmap_model_image(m, 0, ctypes.byref(name), ptr(P), ptr(K)) == 0
        X, n = np.zeros(3), ctypes.c_size_t()
        assert lib.sv_colmap_model_point(m, 0, ptr(X), ctypes.byref(n)) == 0 and n.value >= 2
        ref = sv.colmap.read_model(tmp_path)
        assert name.value.decode() == ref.images[0].name and np.isclose(K[0], 850.0)
        assert np.allclose(X, ref.points3D[0].xyz)
        y = P.reshape(3, 4) @ np.append(X, 1.0)
        assert np.all(np.isfinite(y)) and y[2] > 0  # in front of the camera
    finally:
        lib.sv_colmap_model_destroy(m)
    out = tmp_path / "metric"
    assert lib.sv_colmap_upgrade(ctx, str(tmp_path).encode(), str(out).encode(), None) == 0, \
        LIB.sv_context_last_error(ctx)
    up = sv.colmap.read_model(out)
    assert abs(up.cameras[0].params[0] - 850.0) < 0.01 * 850.0


def test_colmap_database_and_model_write_through_the_c_abi(ctx, tmp_path):
    pycolmap = pytest.importorskip("pycolmap")
    import stratview.colmap as svc

    lib = ctypes.CDLL(sv.c_library("stratview_colmap_c"))
    lib.sv_colmap_database_read.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.POINTER(ctypes.c_void_p)]
    lib.sv_colmap_database_num_images.argtypes = [ctypes.c_void_p]
    lib.sv_colmap_database_num_images.restype = ctypes.c_size_t
    lib.sv_colmap_database_num_two_view_geometries.argtypes = [ctypes.c_void_p]
    lib.sv_colmap_database_num_two_view_geometries.restype = ctypes.c_size_t
    lib.sv_colmap_database_image.argtypes = [ctypes.c_void_p, ctypes.c_size_t, ctypes.POINTER(ctypes.c_char_p),
                                             ctypes.POINTER(ctypes.c_uint), ctypes.POINTER(ctypes.c_size_t)]
    lib.sv_colmap_database_destroy.argtypes = [ctypes.c_void_p]
    lib.sv_colmap_model_read.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.POINTER(ctypes.c_void_p)]
    lib.sv_colmap_model_write.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int]
    lib.sv_colmap_model_destroy.argtypes = [ctypes.c_void_p]
    path = tmp_path / "db.db"
    db = pycolmap.Database.open(str(path))
    o = pycolmap.SyntheticDatasetOptions()
    o.num_frames_per_rig = 5
    o.num_points3D = 80
    pycolmap.set_random_seed(2)
    rec = pycolmap.synthesize_dataset(o, db)
    db.close()
    before = path.read_bytes()
    d = ctypes.c_void_p()
    assert lib.sv_colmap_database_read(ctx, str(path).encode(), ctypes.byref(d)) == 0
    try:
        ref = svc.read_database(path)
        assert lib.sv_colmap_database_num_images(d) == len(ref.images)
        assert lib.sv_colmap_database_num_two_view_geometries(d) == len(ref.pairs) > 0
        name, iid, nk = ctypes.c_char_p(), ctypes.c_uint(), ctypes.c_size_t()
        assert lib.sv_colmap_database_image(d, 0, ctypes.byref(name), ctypes.byref(iid), ctypes.byref(nk)) == 0
        assert name.value.decode() == ref.images[0].name and iid.value == ref.images[0].image_id and nk.value > 0
    finally:
        lib.sv_colmap_database_destroy(d)
    assert path.read_bytes() == before  # read-only
    # A model read and written back as text by the C library reads as the same model.
    (tmp_path / "bin").mkdir()
    rec.write_binary(str(tmp_path / "bin"))
    m = ctypes.c_void_p()
    assert lib.sv_colmap_model_read(ctx, str(tmp_path / "bin").encode(), ctypes.byref(m)) == 0
    try:
        assert lib.sv_colmap_model_write(ctx, m, str(tmp_path / "txt").encode(), 1) == 0
        assert lib.sv_colmap_model_write(ctx, m, None, 1) == -1
    finally:
        lib.sv_colmap_model_destroy(m)
    a, b = svc.read_model(tmp_path / "bin"), svc.read_model(tmp_path / "txt")
    assert (tmp_path / "txt" / "images.txt").exists() and len(a.images) == len(b.images)
    assert np.allclose([p.xyz for p in a.points3D], [p.xyz for p in b.points3D])
