"""Real photographs end to end (issue 16): the Strecha entry-P10 set (10 photos, ground-truth
cameras in truth.json) → pycolmap 4.2.1 SIFT + exhaustive matching on CPU → stratview reconstruct
from the database alone (default SIMPLE_RADIAL camera model) → errors against the truth.

The database is the same on every run here (`build_database`: SIFT on one thread, RANSAC seed 0;
with pycolmap's defaults the keypoints differ from run to run, and on some of those databases the
projective stage mis-registered views of this mostly planar scene). Another machine's SIFT may
still differ, and where the reconstruction fails the ladder must say so (status "failed", the RMS numbers, no metric model) rather
than return a wrong K labelled ok. So the test holds the contract on every branch: an "ok" model is
accurate (regression bounds around benchmarks/results/real_photos.md, not the issue's 0.05 %
target), a "near-critical" one says what it needed, a failure keeps the projective
reconstruction."""

import itertools
import json
import shutil
import subprocess
import sys

import numpy as np
import pytest

import stratview as sv
import stratview.colmap as svc

pycolmap = pytest.importorskip("pycolmap")


def test_entry_p10_is_metric_and_accurate_or_reports_its_failure(shared_data, tmp_path):
    images = shared_data / "strecha" / "entry-P10" / "images"
    if not images.is_dir():
        pytest.fail(f"{images} missing from the shared data")
    truth = json.loads((shared_data / "strecha" / "entry-P10" / "truth.json").read_text())
    db = svc.build_database(tmp_path / "database.db", images)  # the same on every run
    r = svc.reconstruct(db)
    assert r.ladder.camera_model == sv.CameraModel.SIMPLE_RADIAL
    print(f"[entry-P10] status {r.status}, projective RMS {r.ladder.projective_rms:.3f} px, "
          f"metric RMS {r.ladder.metric_rms:.3f} px, model {r.ladder.model_chosen}")
    if r.status not in ("ok", "near-critical"):
        # Never a wrong K labelled ok: the failure names the costs, the projective stage stands.
        assert r.status in ("failed", "critical"), r.ladder.report()
        assert r.ladder.reason and len(r.model.cameras) == 0
        assert sum(r.projective.registered) == 10 and len(r.ladder_cameras) == 10
        # The final attempt's reason (after a retry at a wider projective gate the earlier
        # attempts follow "; projective gate …": their costs are not metric_rms).
        final_reason = r.ladder.reason.split("; projective gate ")[0]
        if "costs too much" in final_reason:
            assert r.ladder.metric_rms > 1.5 * r.ladder.projective_rms
        return
    if r.status == "near-critical":
        # Returned but flagged: the reason says which rung was needed and why.
        assert r.ladder.reason and (list(r.ladder.intrinsics_changes) or r.ladder.fixed or r.ladder.critical_motion)
        assert len(r.model.images) == 10
        return
    assert r.status == "ok", r.ladder.report()
    assert len(r.model.images) == 10
    main = max(r.model.cameras, key=lambda c: sum(im.camera_id == c.camera_id for im in r.model.images))
    cam = main
    assert cam.model_id == 2  # SIMPLE_RADIAL: f, cx, cy, k
    K = np.array(truth["0000.jpg"]["K"])
    f_true = np.sqrt(K[0, 0] * K[1, 1])
    focal_error = abs(cam.params[0] - f_true) / f_true
    # truth.json: pixel centres at integers; COLMAP's keypoints: the first pixel's centre at 0.5.
    pp_error = np.linalg.norm(np.array(cam.params[1:3]) - (K[:2, 2] + 0.5))
    rot = []
    est = {im.name: im.rotation() for im in r.model.images}
    for a, b in itertools.combinations(sorted(est), 2):
        Rt = np.array(truth[b]["R_cam_to_world"]).T @ np.array(truth[a]["R_cam_to_world"])
        D = (est[b] @ est[a].T) @ Rt.T
        rot.append(np.degrees(np.arccos(np.clip((np.trace(D) - 1) / 2, -1, 1))))
    print(f"[entry-P10] focal error {100 * focal_error:.3f} % (vs √(fx fy)), pp error {pp_error:.2f} px, "
          f"rotation error median {np.median(rot):.3f}° max {np.max(rot):.3f}°, RMS {r.ladder.metric_rms:.3f} px, "
          f"model {r.ladder.model_chosen}")
    assert focal_error < 0.01 and pp_error < 10.0  # against the main camera (views that changed aside)
    assert np.median(rot) < 0.3 and np.max(rot) < 1.0
    assert r.ladder.metric_rms < 1.5 * r.ladder.projective_rms


def test_the_cli_is_installed_with_the_package():
    exe = shutil.which("stratview") or str(sys.prefix + "/bin/stratview")
    out = subprocess.run([exe, "reconstruct", "--help"], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert "--camera_model" in out.stdout and "exit status" in out.stdout.lower()
