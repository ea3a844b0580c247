"""Real photographs end to end (issue 16): the Strecha entry-P10 set (10 photos, ground-truth
cameras in truth.json) → pycolmap 4.2.1 SIFT + exhaustive matching on CPU → stratview reconstruct
from the database alone (default SIMPLE_RADIAL camera model) → errors against the truth.

The bounds are regression bounds around what this pipeline measured (benchmarks/results/
real_photos.md), not the issue's targets (focal error ≤ 0.05 %), which are not met yet."""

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


def test_entry_p10_gives_a_metric_model_with_every_view(shared_data, tmp_path):
    images = shared_data / "strecha" / "entry-P10" / "images"
    if not images.is_dir():
        pytest.fail(f"{images} missing from the shared data")
    truth = json.loads((shared_data / "strecha" / "entry-P10" / "truth.json").read_text())
    db = tmp_path / "database.db"
    ro = pycolmap.ImageReaderOptions()
    ro.camera_model = "SIMPLE_RADIAL"
    pycolmap.extract_features(str(db), str(images), camera_mode=pycolmap.CameraMode.SINGLE,
                              reader_options=ro, device=pycolmap.Device.cpu)
    pycolmap.match_exhaustive(str(db), device=pycolmap.Device.cpu)
    r = svc.reconstruct(db)
    assert r.status == "ok", r.ladder.report()
    assert r.ladder.camera_model == sv.CameraModel.SIMPLE_RADIAL
    assert len(r.model.images) == 10
    cam = r.model.cameras[0]
    assert cam.model_id == 2  # SIMPLE_RADIAL: f, cx, cy, k
    K = np.array(truth["0000.jpg"]["K"])
    f_true = np.sqrt(K[0, 0] * K[1, 1])
    focal_error = abs(cam.params[0] - f_true) / f_true
    pp_error = np.linalg.norm(np.array(cam.params[1:3]) - K[:2, 2])
    rot = []
    est = {im.name: im.rotation() for im in r.model.images}
    for a, b in itertools.combinations(sorted(est), 2):
        Rt = np.array(truth[b]["R_cam_to_world"]).T @ np.array(truth[a]["R_cam_to_world"])
        D = (est[b] @ est[a].T) @ Rt.T
        rot.append(np.degrees(np.arccos(np.clip((np.trace(D) - 1) / 2, -1, 1))))
    print(f"[entry-P10] focal error {100 * focal_error:.3f} % (vs √(fx fy)), pp error {pp_error:.2f} px, "
          f"rotation error median {np.median(rot):.3f}° max {np.max(rot):.3f}°, RMS {r.ladder.metric_rms:.3f} px, "
          f"model {r.ladder.model_chosen}")
    assert focal_error < 0.01 and pp_error < 10.0
    assert np.median(rot) < 0.3 and np.max(rot) < 1.0
    assert r.ladder.metric_rms < 1.5 * r.ladder.projective_rms


def test_the_cli_is_installed_with_the_package():
    exe = shutil.which("stratview") or str(sys.prefix + "/bin/stratview")
    out = subprocess.run([exe, "reconstruct", "--help"], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert "--camera_model" in out.stdout and "exit status" in out.stdout.lower()
