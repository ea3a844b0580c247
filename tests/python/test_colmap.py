"""COLMAP plugin: model I/O against real pycolmap 4.2.1, camera models, projective import."""

import hashlib
import pathlib

import numpy as np
import pytest

import stratview as sv
import stratview.colmap as svc

pycolmap = pytest.importorskip("pycolmap")


def synthetic_database(path, frames, points, seed, rigs=None):
    """A pycolmap synthetic database: one PINHOLE camera f = 900, 1024 × 768, `frames` views."""
    db = pycolmap.Database.open(str(path))
    o = pycolmap.SyntheticDatasetOptions()
    if rigs is not None:
        o.num_rigs = rigs
    o.num_frames_per_rig = frames
    o.num_points3D = points
    o.camera_model_id = pycolmap.CameraModelId.PINHOLE
    o.camera_params = [900.0, 900.0, 512.0, 384.0]
    pycolmap.set_random_seed(seed)
    pycolmap.synthesize_dataset(o, db)
    return db


def synthetic_reconstruction(model="SIMPLE_RADIAL", params=None, rigs=1, cams_per_rig=1, frames=6,
                             points=60, seed=0):
    o = pycolmap.SyntheticDatasetOptions()
    o.num_rigs = rigs
    o.num_cameras_per_rig = cams_per_rig
    o.num_frames_per_rig = frames
    o.num_points3D = points
    o.camera_model_id = getattr(pycolmap.CameraModelId, model)
    if params is not None:
        o.camera_params = params
    pycolmap.set_random_seed(seed)
    return pycolmap.synthesize_dataset(o)


def write(rec, folder, text=False):
    folder = pathlib.Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    (rec.write_text if text else rec.write_binary)(str(folder))


def digest(folder):
    """SHA-256 of the model files (COLMAP's mapper also writes a project.ini beside them)."""
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(pathlib.Path(folder).iterdir()) if p.suffix in (".bin", ".txt")}


@pytest.mark.parametrize("rigs,cams", [(1, 1), (2, 2)])
def test_binary_model_written_by_pycolmap_round_trips_byte_identically(tmp_path, rigs, cams):
    rec = synthetic_reconstruction(rigs=rigs, cams_per_rig=cams)
    write(rec, tmp_path / "a")
    m = svc.read_model(tmp_path / "a")
    m.validate()
    assert m.has_rigs_and_frames and len(m.rigs) == rigs
    svc.write_model(m, tmp_path / "b")
    assert digest(tmp_path / "a") == digest(tmp_path / "b")
    # pycolmap reads ours back.
    rec2 = pycolmap.Reconstruction(str(tmp_path / "b"))
    assert rec2.num_reg_images() == rec.num_reg_images() and rec2.num_points3D() == rec.num_points3D()


def test_text_model_written_by_pycolmap_is_value_identical(tmp_path):
    rec = synthetic_reconstruction(rigs=2, cams_per_rig=2)
    write(rec, tmp_path / "t", text=True)
    write(rec, tmp_path / "b")
    mt, mb = svc.read_model(tmp_path / "t"), svc.read_model(tmp_path / "b")
    for a, b in zip(mt.cameras, mb.cameras):
        assert (a.camera_id, a.model_id, a.width, a.height, a.params) == (b.camera_id, b.model_id, b.width, b.height, b.params)
    for a, b in zip(mt.images, mb.images):
        assert a.name == b.name and np.array_equal(a.qvec, b.qvec) and np.array_equal(a.tvec, b.tvec)
        assert np.array_equal(a.xys, b.xys) and a.point3D_ids == b.point3D_ids
    for a, b in zip(mt.points3D, mb.points3D):
        assert np.array_equal(a.xyz, b.xyz) and a.rgb == b.rgb and a.error == b.error
        assert [(t.image_id, t.point2D_idx) for t in a.track] == [(t.image_id, t.point2D_idx) for t in b.track]
    assert [(f.frame_id, f.rig_id, [d.data_id for d in f.data]) for f in mt.frames] == \
        [(f.frame_id, f.rig_id, [d.data_id for d in f.data]) for f in mb.frames]
    svc.write_model(mt, tmp_path / "t2", format="text")
    # Our text is read by pycolmap to the same values.
    r2 = pycolmap.Reconstruction(str(tmp_path / "t2"))
    for image_id, im in rec.images.items():
        assert np.allclose(r2.images[image_id].cam_from_world().matrix(), im.cam_from_world().matrix(), atol=0, rtol=0)
    with pytest.raises(ValueError, match="format"):
        svc.write_model(mt, tmp_path / "x", format="json")


MODELS = {
    "SIMPLE_PINHOLE": [500, 320, 240],
    "PINHOLE": [500, 520, 320, 240],
    "SIMPLE_RADIAL": [500, 320, 240, 0.05],
    "RADIAL": [500, 320, 240, 0.05, -0.01],
    "OPENCV": [500, 510, 320, 240, 0.05, -0.01, 1e-3, -2e-3],
    "OPENCV_FISHEYE": [500, 510, 320, 240, 0.05, -0.01, 0.002, -0.001],
    "FULL_OPENCV": [500, 510, 320, 240, 0.05, -0.01, 1e-3, -2e-3, 1e-3, 0.01, -0.002, 1e-4],
    "FOV": [500, 510, 320, 240, 0.9],
    "SIMPLE_RADIAL_FISHEYE": [500, 320, 240, 0.05],
    "RADIAL_FISHEYE": [500, 320, 240, 0.05, -0.01],
    "THIN_PRISM_FISHEYE": [500, 510, 320, 240, 0.05, -0.01, 1e-3, -2e-3, 1e-3, 1e-4, 1e-3, -1e-3],
    "SIMPLE_DIVISION": [500, 320, 240, -0.05],
    "DIVISION": [500, 510, 320, 240, -0.05],
    "SIMPLE_FISHEYE": [500, 320, 240],
    "FISHEYE": [500, 510, 320, 240],
}


@pytest.mark.parametrize("name", sorted(MODELS))
def test_camera_models_match_pycolmap_and_undistort(name):
    params = MODELS[name]
    pc = pycolmap.Camera.create_from_model_id(1, getattr(pycolmap.CameraModelId, name), 500.0, 640, 480)
    pc.params = params
    ours = svc.Camera(1, svc.camera_model_id(name), 640, 480, params)
    g = np.random.default_rng(1)
    cam_xy = g.uniform(-0.5, 0.5, (40, 2))  # normalised ideal coordinates
    expect = pc.img_from_cam(np.c_[cam_xy, np.ones(40)])
    A = ours.pinhole_intrinsics()
    ideal = cam_xy @ np.diag([A[0, 0], A[1, 1]]) + A[:2, 2]
    assert np.allclose(ours.distort(ideal), expect, atol=1e-9, rtol=0), name
    assert np.allclose(ours.undistort(expect), ideal, atol=1e-7, rtol=0), name


def test_unsupported_and_bad_cameras_are_clear_errors(tmp_path):
    eq = svc.Camera(1, svc.camera_model_id("EQUIRECTANGULAR"), 640, 480, [640, 480])
    with pytest.raises(ValueError, match="not supported"):
        eq.undistort(np.zeros((1, 2)))
    assert svc.camera_model_id("NOPE") == -1
    with pytest.raises(ValueError, match="not found"):
        svc.read_model(tmp_path / "absent")
    rec = synthetic_reconstruction()
    write(rec, tmp_path / "m")
    data = (tmp_path / "m" / "images.bin").read_bytes()
    (tmp_path / "m" / "images.bin").write_bytes(data[: len(data) // 2])
    with pytest.raises(ValueError, match="truncated|exceeds"):
        svc.read_model(tmp_path / "m")


def test_pycolmap_bridge_and_projective_import_then_upgrade(tmp_path):
    rec = synthetic_reconstruction(model="PINHOLE", params=[1100.0, 1100.0, 512.0, 384.0], frames=8,
                                   points=120, seed=3)
    m = svc.from_pycolmap(rec)
    assert len(m.images) == 8
    back = svc.to_pycolmap(m)
    assert back.num_points3D() == rec.num_points3D()
    imp = svc.to_projective(m, random_H=True, seed=2)
    # The projective cameras and points reproject onto the (undistorted) observations.
    ci, pi, xy = imp.observations
    proj = np.array([imp.cameras[c] @ imp.points[p] for c, p in zip(ci, pi)])
    assert np.max(np.abs(proj[:, :2] / proj[:, 2:] - xy)) < 1e-6
    out, res, _ = svc.upgrade(m, seed=2, square_pixels=True)
    assert res.status in ("ok", "near-critical"), res.report()
    assert abs(res.A[0][0, 0] - 1100.0) < 1e-3 * 1100.0, res.report()
    svc.write_model(out, tmp_path / "metric")
    r2 = pycolmap.Reconstruction(str(tmp_path / "metric"))
    assert r2.num_reg_images() == 8 and r2.num_points3D() == rec.num_points3D()
    assert sorted(im.name for im in r2.images.values()) == sorted(im.name for im in rec.images.values())
    with pytest.raises(ValueError, match="assume"):
        svc.upgrade(m, assume="zoom")


def sha(path):
    return hashlib.sha256(pathlib.Path(path).read_bytes()).hexdigest()


def test_database_4x_matches_pycolmap_and_is_never_modified(tmp_path):
    path = tmp_path / "db4.db"
    db = pycolmap.Database.open(str(path))
    o = pycolmap.SyntheticDatasetOptions()
    o.num_frames_per_rig = 5
    o.num_points3D = 40
    pycolmap.synthesize_dataset(o, db)
    db.close()
    before = sha(path)
    d = svc.read_database(path)
    assert sha(path) == before
    assert d.schema == "4.x"
    import shutil

    shutil.copy(path, tmp_path / "copy.db")  # pycolmap may rewrite a database it opens
    ref = pycolmap.Database.open(str(tmp_path / "copy.db"))
    try:
        assert [c.camera_id for c in d.cameras] == sorted(c.camera_id for c in ref.read_all_cameras())
        assert sorted(im.name for im in d.images) == sorted(im.name for im in ref.read_all_images())
        for im in d.images:
            assert np.allclose(d.keypoints(im.image_id), ref.read_keypoints(im.image_id)[:, :2])
        for a, b in d.pairs:
            g = ref.read_two_view_geometry(a, b)
            ours = d.two_view_geometry(a, b)
            assert ours.config == int(g.config)
            assert np.array_equal(ours.inlier_matches, g.inlier_matches)
            if ours.has_F:
                assert np.allclose(ours.F, g.F)
            assert np.array_equal(d.matches(a, b), ref.read_matches(a, b))
            assert np.array_equal(d.matches(b, a), ref.read_matches(a, b)[:, ::-1])
    finally:
        ref.close()
    assert sha(path) == before
    assert svc.pair_id(3, 1) == 2147483647 * 1 + 3


def test_database_and_model_written_by_colmap_38_cli(tmp_path, shared_data):
    import shutil
    import sqlite3
    import subprocess

    colmap = shutil.which("colmap")
    if colmap is None:
        pytest.skip("Debian's colmap CLI is not installed (scripts/setup.sh installs it)")
    images = shared_data / "vgg" / "Merton-College-I" / "images"
    path = tmp_path / "db38.db"
    env = {"QT_QPA_PLATFORM": "offscreen", "PATH": "/usr/bin:/bin"}
    subprocess.run([colmap, "feature_extractor", "--database_path", str(path), "--image_path", str(images),
                    "--SiftExtraction.use_gpu", "0", "--SiftExtraction.max_num_features", "2000"],
                   check=True, capture_output=True, env=env)
    subprocess.run([colmap, "exhaustive_matcher", "--database_path", str(path), "--SiftMatching.use_gpu", "0"],
                   check=True, capture_output=True, env=env)
    before = sha(path)
    # Hold an exclusive lock from another connection: reading still works (immutable) and
    # nothing is written.
    lock = sqlite3.connect(str(path))
    lock.execute("BEGIN EXCLUSIVE")
    try:
        d = svc.read_database(path)
    finally:
        lock.rollback()
        lock.close()
    assert sha(path) == before
    assert d.schema == "3.8" and len(d.images) == 3
    assert all(len(d.keypoints(im.image_id)) > 100 for im in d.images)
    assert len(d.pairs) >= 2
    for a, b in d.pairs:
        g = d.two_view_geometry(a, b)
        if g.has_F and len(g.inlier_matches) >= 8:
            x1 = d.keypoints(a)[g.inlier_matches[:, 0]]
            x2 = d.keypoints(b)[g.inlier_matches[:, 1]]
            h1, h2 = np.c_[x1, np.ones(len(x1))], np.c_[x2, np.ones(len(x2))]
            # x2ᵀ F x1 ≈ 0 for the inliers (Sampson distance in pixels).
            d_s = np.abs(sv.sampson_distance(g.F, h1, h2))
            assert np.median(d_s) < 2.0
    print(f"[colmap 3.8 db] {len(d.images)} images, {sum(len(d.keypoints(i.image_id)) for i in d.images)} "
          f"keypoints, {len(d.pairs)} verified pairs")
    # A model written by COLMAP 3.8's mapper (no rigs/frames) round-trips byte-identically.
    sparse = tmp_path / "sparse"
    sparse.mkdir()
    subprocess.run([colmap, "mapper", "--database_path", str(path), "--image_path", str(images),
                    "--output_path", str(sparse)], check=True, capture_output=True, env=env)
    model_dir = sparse / "0"
    m = svc.read_model(model_dir)
    m.validate()
    assert not m.has_rigs_and_frames and len(m.images) == 3
    svc.write_model(m, tmp_path / "rt")
    assert digest(model_dir) == digest(tmp_path / "rt")
    (tmp_path / "txt38").mkdir()
    subprocess.run([colmap, "model_converter", "--input_path", str(model_dir), "--output_path",
                    str(tmp_path / "txt38"), "--output_type", "TXT"], check=True, capture_output=True, env=env)
    mt = svc.read_model(tmp_path / "txt38")
    # COLMAP's text writer orders images differently: compare by id.
    assert sorted(im.image_id for im in mt.images) == sorted(im.image_id for im in m.images)
    for b in m.images:
        a = mt.image(b.image_id)
        assert a.name == b.name and np.array_equal(a.qvec, b.qvec) and np.array_equal(a.xys, b.xys)


def test_database_bad_input(tmp_path):
    with pytest.raises(ValueError, match="not found"):
        svc.read_database(tmp_path / "missing.db")
    (tmp_path / "empty.db").write_bytes(b"")
    with pytest.raises(ValueError, match="not a COLMAP database"):
        svc.read_database(tmp_path / "empty.db")
    (tmp_path / "junk.db").write_bytes(b"this is not sqlite at all" * 100)
    with pytest.raises(ValueError):
        svc.read_database(tmp_path / "junk.db")


def test_reconstruct_skips_images_without_matches(tmp_path):
    path = tmp_path / "db.db"
    db = synthetic_database(path, 6, 150, 4)
    cam = pycolmap.Camera.create_from_model_id(99, pycolmap.CameraModelId.SIMPLE_PINHOLE, 800.0, 1024, 768)
    cid = db.write_camera(cam, use_camera_id=True) if "use_camera_id" in db.write_camera.__doc__ else db.write_camera(cam)
    img = pycolmap.Image(name="lonely.png", camera_id=cid)
    iid = db.write_image(img)
    db.write_keypoints(iid, np.random.default_rng(0).uniform(0, 700, (50, 2)).astype(np.float32))
    db.close()
    r = svc.reconstruct(path)
    assert r.status in ("ok", "near-critical"), r.ladder.report()
    names = [im.name for im in r.model.images]
    assert "lonely.png" not in names and len(names) == len(svc.read_database(path).images) - 1
    assert abs(r.model.cameras[0].params[0] - 900.0) < 0.01 * 900.0


def test_cli_reconstruct_without_a_metric_model_exits_3_and_writes_the_projective_one(tmp_path):
    import shutil
    import subprocess
    import sys

    path = tmp_path / "db.db"
    db = synthetic_database(path, 2, 120, 5, rigs=1)  # two views: the plane at infinity cannot be located
    db.close()
    exe = shutil.which("stratview") or str(pathlib.Path(sys.prefix) / "bin" / "stratview")
    out = subprocess.run([exe, "reconstruct", "--database_path", str(path), "--output_path", str(tmp_path / "out"),
                          "--calibrated_fallback", "0"], capture_output=True, text=True)
    assert out.returncode == 3, out.stdout + out.stderr
    assert "projective reconstruction was written" in out.stderr
    # No model under the first gate (2 px), nor under the retry (4 px): the last attempt is kept
    # and the reason lists the earlier one.
    o = svc.ReconstructOptions()
    o.calibrated_fallback = False
    r = svc.reconstruct(path, options=o)
    assert r.status in ("failed", "critical") and r.outlier_threshold == 4.0
    assert "after: gate 2 px" in r.ladder.reason, r.ladder.reason
    cams = [l.split() for l in (tmp_path / "out" / "projective" / "cameras.txt").read_text().splitlines()[1:]]
    assert len(cams) == 2 and all(len(c) == 13 for c in cams)
    pts = np.loadtxt(tmp_path / "out" / "projective" / "points.txt")
    assert pts.shape[1] == 4 and len(pts) >= 50
    # The cameras reproject the points (a projective reconstruction, pixels).
    P = np.array([np.array(c[1:], float).reshape(3, 4) for c in cams])
    x = P[0] @ pts.T
    assert np.all(np.isfinite(x[:2] / x[2]))


def test_reconstruct_falls_back_to_a_calibrated_start_when_self_calibration_finds_no_model(tmp_path):
    """Two views: no plane at infinity can be self-calibrated, so the last attempt is a
    calibrated start at the focal guess 1.2 · max(w, h) (COLMAP's way): a metric model, status
    near-critical, the guess stated; the CLI writes it and exits 0. Its option is checked in the
    C API's defaults too."""
    import shutil
    import subprocess
    import sys

    path = tmp_path / "db.db"
    db = synthetic_database(path, 2, 120, 5, rigs=1)
    db.close()
    r = svc.reconstruct(path)
    assert svc.ReconstructOptions().calibrated_fallback is True
    assert r.status == "near-critical", r.ladder.report()
    assert len(r.model.images) == 2 and len(r.model.points3D) >= 50
    assert any("calibrated start at the focal guess f = 1228.8 px" in f for f in r.ladder.fixed), r.ladder.fixed
    assert "self-calibration found no metric model" in r.ladder.reason
    assert r.ladder.metric_rms < 1.0
    exe = shutil.which("stratview") or str(pathlib.Path(sys.prefix) / "bin" / "stratview")
    out = subprocess.run([exe, "reconstruct", "--database_path", str(path), "--output_path", str(tmp_path / "out")],
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr
    m = svc.read_model(tmp_path / "out")
    assert len(m.images) == 2


def test_reconstruct_reports_progress_and_the_cli_is_quiet_on_request(tmp_path, capsys):
    import shutil
    import subprocess
    import sys

    path = tmp_path / "db.db"
    db = synthetic_database(path, 6, 150, 6, rigs=1)
    db.close()
    calls = []
    opts = svc.ReconstructOptions()
    opts.progress = lambda stage, done, total: calls.append((stage, done, total))
    r = svc.reconstruct(path, options=opts)
    assert r.status in ("ok", "near-critical"), r.ladder.report()
    assert opts.outlier_threshold == 2.0 and list(opts.retry_outlier_thresholds) == [4.0]
    assert r.outlier_threshold == 2.0  # the first gate gave a model: no retry
    stages = [c[0] for c in calls]
    assert stages[0] == "tracks" and stages[-1] == "metric model" and "self-calibration" in stages
    views = [d for s, d, t in calls if s == "projective"]
    assert views[-1] == 6 and views == sorted(views)
    # progress=True: a tqdm bar on stderr, the same result.
    r2 = svc.reconstruct(path, progress=True)
    assert r2.status == r.status and len(r2.model.images) == len(r.model.images)
    assert "view" in capsys.readouterr().err
    exe = shutil.which("stratview") or str(pathlib.Path(sys.prefix) / "bin" / "stratview")
    loud = subprocess.run([exe, "reconstruct", "--database_path", str(path), "--output_path", str(tmp_path / "a")],
                          capture_output=True, text=True)
    quiet = subprocess.run([exe, "reconstruct", "--quiet", "--database_path", str(path), "--output_path",
                            str(tmp_path / "b")], capture_output=True, text=True)
    assert loud.returncode == 0 and quiet.returncode == 0, loud.stderr + quiet.stderr
    assert "projective: 6 / 6 views" in loud.stderr and "[stratview" in loud.stderr
    assert "[stratview" not in quiet.stderr


def test_reconstruct_goes_metric_during_the_incremental_stage_on_long_sequences(tmp_path):
    """metric_after_views: from 2 × N images (constant intrinsics) the incremental stage leaves
    the projective stratum once N views self-calibrate (the drift of long sequences); the ladder
    then starts from the known plane at infinity."""
    import shutil
    import subprocess
    import sys

    path = tmp_path / "db.db"
    db = synthetic_database(path, 16, 300, 36, rigs=1)
    db.close()
    auto = svc.ReconstructOptions()
    assert auto.metric_after_views == -1  # automatic: a third of the images, 5 to 100, from 2 N
    assert [auto.metric_after_views_for(n) for n in (9, 10, 30, 300, 1000)] == [0, 5, 10, 100, 100]
    auto.intrinsics = "per_image"
    assert auto.metric_after_views_for(1000) == 0  # constant intrinsics only
    calls = []
    opts = svc.ReconstructOptions()
    opts.progress = lambda stage, done, total: calls.append((stage, done))
    r = svc.reconstruct(path, options=opts, metric_after_views=6, camera_model="SIMPLE_PINHOLE")
    assert r.status == "ok", r.ladder.report()
    assert 6 <= r.projective.metric_from_views < 16
    assert ("metric frame", r.projective.metric_from_views) in calls
    assert {s.name: s for s in r.ladder.stages}["plane at infinity"].method == "given"
    assert len(r.model.images) == 16 and abs(r.model.cameras[0].params[0] - 900.0) < 0.01 * 900.0
    # Fewer than 2 × N images, or 0: projective throughout.
    r0 = svc.reconstruct(path, metric_after_views=0, camera_model="SIMPLE_PINHOLE")
    r9 = svc.reconstruct(path, metric_after_views=9, camera_model="SIMPLE_PINHOLE")
    assert r0.projective.metric_from_views == 0 and r9.projective.metric_from_views == 0
    assert r0.status == "ok" and abs(r0.model.cameras[0].params[0] - 900.0) < 0.01 * 900.0
    with pytest.raises(ValueError, match="metric_after_views"):
        svc.reconstruct(path, metric_after_views=2)
    exe = shutil.which("stratview") or str(pathlib.Path(sys.prefix) / "bin" / "stratview")
    out = subprocess.run([exe, "reconstruct", "--database_path", str(path), "--output_path", str(tmp_path / "m"),
                          "--metric_after_views", "6"], capture_output=True, text=True)
    assert out.returncode == 0 and "metric frame" in out.stderr, out.stderr
