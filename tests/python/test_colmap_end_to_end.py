"""End to end with real COLMAP (pycolmap 4.2.1, CPU): rendered scenes → SIFT extraction and
matching → stratview reconstruct from the database alone → metric model vs the ground truth."""

import json

import numpy as np
import pytest

import stratview.colmap as svc
import stratview.render as render

pycolmap = pytest.importorskip("pycolmap")


def colmap_database(folder):
    """The rendered views' COLMAP database, the same on every run (`build_database`: SIFT on one
    thread, RANSAC seed 0). The turntable orbit's calibrated start is not stable across other
    extractions (docs/colmap.md)."""
    return svc.build_database(folder / "database.db", folder / "images", camera_model="SIMPLE_PINHOLE")


def errors(model, truth):
    by_name = {im["name"]: im for im in truth["images"]}
    cams = {c.camera_id: c for c in model.cameras}
    focal = [abs(cams[im.camera_id].params[0] - by_name[im.name]["K"][0][0]) / by_name[im.name]["K"][0][0]
             for im in model.images]
    ref = model.images[0]
    R0, T0 = ref.rotation(), np.array(by_name[ref.name]["R"])
    rot = []
    for im in model.images[1:]:
        D = (im.rotation() @ R0.T) @ (np.array(by_name[im.name]["R"]) @ T0.T).T
        rot.append(np.degrees(np.arccos(np.clip((np.trace(D) - 1) / 2, -1, 1))))
    return np.array(focal), np.array(rot)


@pytest.fixture(scope="module")
def scenes(tmp_path_factory):
    out = {}
    # Zoom seed 1: on 8 seeds of this path (2026-12-24) every per-image reconstruction was ok, focal
    # error 0.16–0.63 %, rotation error 0.13–0.50°; seed 1 with five slightly noisy renderings
    # (σ 0.7 grey levels, features found again) 0.16–0.26 % and 0.13–0.36°.
    for motion, seed in (("general", 1), ("zoom", 1), ("orbit", 2)):
        folder = tmp_path_factory.mktemp(motion)
        truth = render.render_dataset(folder, motion, 10, seed=seed)
        out[motion] = (folder, truth, colmap_database(folder))
    return out


def test_build_database_is_the_same_on_every_run_and_never_overwrites(scenes, tmp_path):
    """The same images give the same keypoints, matches and verified geometries twice; an existing
    database is refused (never written over), as are a missing folder and an unknown model."""
    import sqlite3

    folder, _, db = scenes["general"]
    again = svc.build_database(tmp_path / "again.db", folder / "images", camera_model="SIMPLE_PINHOLE")

    def tables(path):
        with sqlite3.connect(path) as c:
            return {t: c.execute(f"select * from {t} order by 1").fetchall()
                    for t in ("cameras", "images", "keypoints", "descriptors", "matches", "two_view_geometries")}

    first, second = tables(db), tables(again)
    assert len(first["keypoints"]) == 10 and len(first["two_view_geometries"]) > 0
    differ = {t: sum(a != b for a, b in zip(first[t], second[t])) + abs(len(first[t]) - len(second[t]))
              for t in first if first[t] != second[t]}
    assert not differ, f"rows that differ between two builds, per table: {differ}"
    before = again.read_bytes()
    with pytest.raises(ValueError, match="exists"):
        svc.build_database(again, folder / "images")
    assert again.read_bytes() == before
    with pytest.raises(ValueError, match="not a folder"):
        svc.build_database(tmp_path / "x.db", tmp_path / "missing")
    with pytest.raises(ValueError, match="unknown COLMAP camera model"):
        svc.build_database(tmp_path / "y.db", folder / "images", camera_model="FISHY")
    assert not (tmp_path / "x.db").exists() and not (tmp_path / "y.db").exists()


def test_constant_intrinsics_from_the_database_alone(scenes, tmp_path):
    folder, truth, db = scenes["general"]
    before = (db.stat().st_size, db.read_bytes())
    r = svc.reconstruct(db)
    assert (db.stat().st_size, db.read_bytes()) == before  # never written
    assert r.status == "ok", r.ladder.report()
    focal, rot = errors(r.model, truth)
    print(f"[e2e general] {len(r.model.images)} views, {len(r.model.points3D)} points, focal error "
          f"max {100 * focal.max():.3f} %, rotation error max {rot.max():.3f}°, RMS {r.ladder.metric_rms:.3f} px")
    assert len(r.model.images) == 10
    assert focal.max() <= 0.01 and rot.max() <= 0.2
    svc.write_model(r.model, tmp_path / "model")
    rec = pycolmap.Reconstruction(str(tmp_path / "model"))
    assert rec.num_reg_images() == 10 and rec.num_points3D() == len(r.model.points3D)


def test_the_ladder_fits_the_multi_view_tracks_and_places_the_two_view_ones_after(scenes):
    """ladder_min_track_views (default 3): self-calibration and the metric adjustment fit the tracks
    seen in three or more views; the two-view tracks are then triangulated with its metric cameras
    and kept within its outlier gate — every track is in the model, the stage report counts them.
    2: every track in the ladder (the former behaviour); 1 is refused."""
    import pathlib
    import shutil
    import subprocess
    import sys

    folder, truth, db = scenes["general"]
    assert svc.ReconstructOptions().ladder_min_track_views == 3
    r = svc.reconstruct(db)
    assert r.status == "ok", r.ladder.report()
    st = {s.name: s for s in r.ladder.stages}["tracks after the ladder"]
    v = st.values
    fitted, placed, dropped = v["tracks fitted by the ladder"], v["tracks placed"], v["tracks dropped"]
    tracks = len(r.ladder_points)
    assert fitted + placed + dropped == tracks and placed > 0 and fitted >= 0.3 * tracks
    assert dropped <= 0.05 * placed
    # Every observation of a placed track is an inlier; the model holds the placed tracks too.
    assert len(r.ladder.points) == tracks and len(r.ladder.inlier) == len(r.ladder_observations[0])
    assert len(r.model.points3D) >= fitted + placed - 0.02 * tracks
    focal, rot = errors(r.model, truth)
    all_tracks = svc.reconstruct(db, ladder_min_track_views=2)
    assert all_tracks.status == "ok", all_tracks.ladder.report()
    assert "tracks after the ladder" not in [s.name for s in all_tracks.ladder.stages]
    focal2, rot2 = errors(all_tracks.model, truth)
    print(f"[e2e general] tracks in >= 3 views: {fitted:.0f} fitted, {placed:.0f} placed, {dropped:.0f} dropped; "
          f"focal error {100 * focal.max():.3f} % (all tracks: {100 * focal2.max():.3f} %), rotation max "
          f"{rot.max():.3f}° ({rot2.max():.3f}°)")
    assert focal.max() <= 0.01 and rot.max() <= 0.2
    with pytest.raises(ValueError, match="ladder_min_track_views"):
        svc.reconstruct(db, ladder_min_track_views=1)
    # The command line checks its flags before it reads the database.
    exe = shutil.which("stratview") or str(pathlib.Path(sys.prefix) / "bin" / "stratview")
    out = subprocess.run([exe, "reconstruct", "--database_path", str(db.parent / "absent.db"), "--output_path",
                          str(db.parent / "never"), "--ladder_min_track_views", "1"], capture_output=True, text=True)
    assert out.returncode == 1 and "ladder_min_track_views must be" in out.stderr, out.stderr
    assert "reading" not in out.stderr and not (db.parent / "never").exists()


def test_zooming_camera_with_per_image_intrinsics(scenes):
    folder, truth, db = scenes["zoom"]
    r = svc.reconstruct(db, assume="per_image")
    assert r.status == "ok", r.ladder.report()
    focal, rot = errors(r.model, truth)
    print(f"[e2e zoom] focal error max {100 * focal.max():.3f} %, rotation error max {rot.max():.3f}°")
    assert focal.max() <= 0.01 and rot.max() <= 0.5
    assert len(r.ladder.intrinsics_changes) >= 5  # the focal length changes at every view


def test_single_axis_orbit_is_reported_critical(scenes):
    """A turntable orbit is critical for self-calibration: without the calibrated fallback no
    model ("critical"); with it (the default) a metric model from the focal guess, labelled
    near-critical, the orbit and what it leaves unobservable still stated."""
    folder, truth, db = scenes["orbit"]
    o = svc.ReconstructOptions()
    o.calibrated_fallback = False
    r = svc.reconstruct(db, options=o)
    print(f"[e2e orbit] {r.status}: {r.ladder.critical_motion}")
    assert r.status == "critical"
    assert "orbital" in r.ladder.critical_motion
    assert r.ladder.unobservable
    r = svc.reconstruct(db)
    assert r.status == "near-critical", r.ladder.report()
    assert "orbital" in r.ladder.critical_motion and r.ladder.unobservable
    assert any("calibrated start at the focal guess" in f for f in r.ladder.fixed), r.ladder.fixed
    # The orbit is the cameras' path: the looser projective gate is not tried before the fallback.
    assert "gate 4 px: not tried (a critical motion" in r.ladder.reason, r.ladder.reason
    focal, rot = errors(r.model, truth)
    print(f"[e2e orbit, calibrated fallback] {len(r.model.images)} views, focal error max "
          f"{100 * focal.max():.3f} %, rotation error max {rot.max():.3f}°")
    assert len(r.model.images) == 10 and focal.max() < 0.02


def test_reconstruct_bad_input(tmp_path):
    with pytest.raises(ValueError, match="not found"):
        svc.reconstruct(tmp_path / "none.db")
    with pytest.raises(ValueError, match="assume"):
        svc.reconstruct(tmp_path / "none.db", assume="zoom")
    with pytest.raises(ValueError, match="unknown reconstruct setting"):
        svc.reconstruct(tmp_path / "none.db", focal=3)
    # The ladder's settings go to options.ladder (set before the database is read).
    opts = svc.ReconstructOptions()
    assert opts.ladder.distortion_rung
    with pytest.raises(ValueError, match="not found"):
        svc.reconstruct(tmp_path / "none.db", options=opts, distortion_rung=False, focal_prior_sigma=0.5)
    assert not opts.ladder.distortion_rung and opts.ladder.focal_prior_sigma == 0.5
    opts = svc.ReconstructOptions()
    opts.retry_outlier_thresholds = [4.0, -1.0]
    with pytest.raises(ValueError, match="retry_outlier_thresholds"):
        opts.check()
    opts = svc.ReconstructOptions()
    opts.projective.local_ba_views = 5  # the projective stage's own settings, checked with the rest
    assert opts.projective.local_ba_views == 5
    opts.projective.max_iterations = 0
    with pytest.raises(ValueError, match="max_iterations"):
        opts.check()
    db = tmp_path / "empty.db"
    pycolmap.Database.open(str(db)).close()  # the schema, no images
    with pytest.raises(ValueError, match="no verified image pair"):
        svc.reconstruct(db)
