"""Regenerates the fuzz seed corpus in data/fuzz/<target>/ from small pycolmap 4.2.1 outputs (and
small stratview index files).

    .venv/bin/python tests/fuzz/make_corpus.py

Seeds: a synthetic reconstruction (SIMPLE_RADIAL and OPENCV cameras, 2 rigs × 2 cameras, so rigs
and frames are non-trivial) written by pycolmap in binary and text, and a COLMAP 4.x database
holding 3 images with keypoints, matches and two-view geometries. Kept small on purpose.
"""

import pathlib
import sqlite3
import tempfile

import pycolmap

ROOT = pathlib.Path(__file__).resolve().parents[2] / "data" / "fuzz"


def reconstruction(model, seed):
    o = pycolmap.SyntheticDatasetOptions()
    o.num_rigs = 2
    o.num_cameras_per_rig = 2
    o.num_frames_per_rig = 2
    o.num_points3D = 6
    o.camera_model_id = getattr(pycolmap.CameraModelId, model)
    if model == "OPENCV":
        o.camera_params = [500.0, 510.0, 320.0, 240.0, 0.01, -0.002, 1e-4, -2e-4]
    pycolmap.set_random_seed(seed)
    return pycolmap.synthesize_dataset(o)


def main():
    with tempfile.TemporaryDirectory() as tmp:
        tmp = pathlib.Path(tmp)
        for k, model in enumerate(["SIMPLE_RADIAL", "OPENCV"]):
            rec = reconstruction(model, k)
            b, t = tmp / f"bin{k}", tmp / f"txt{k}"
            b.mkdir()
            t.mkdir()
            rec.write_binary(str(b))
            rec.write_text(str(t))
            for name in ["cameras", "images", "points3D", "rigs", "frames"]:
                out = ROOT / f"{name.lower()}_bin"
                out.mkdir(parents=True, exist_ok=True)
                (out / f"seed_{model.lower()}.bin").write_bytes((b / f"{name}.bin").read_bytes())
            text = b"\0".join((t / f"{n}.txt").read_bytes()
                              for n in ["cameras", "images", "points3D", "rigs", "frames"])
            out = ROOT / "model_text"
            out.mkdir(parents=True, exist_ok=True)
            (out / f"seed_{model.lower()}.txt").write_bytes(text)
        path = tmp / "db.db"
        db = pycolmap.Database.open(str(path))
        o = pycolmap.SyntheticDatasetOptions()
        o.num_frames_per_rig = 3
        o.num_points3D = 8
        pycolmap.synthesize_dataset(o, db)
        db.close()
        con = sqlite3.connect(str(path))
        con.execute("VACUUM")
        con.close()
        out = ROOT / "database"
        out.mkdir(parents=True, exist_ok=True)
        (out / "seed_4x.db").write_bytes(path.read_bytes())
    # Invariant index files (recognition): small, one per level/structure.
    import numpy as np
    import stratview as sv

    out = ROOT / "index"
    out.mkdir(parents=True, exist_ok=True)
    g = np.random.default_rng(0)
    for level, structure in [("projective", "kdtree"), ("affine", "hash"), ("similarity", "kdtree")]:
        idx = sv.InvariantIndex(level=level, structure=structure, sigma=0.5, group=5)
        for k in range(2):
            idx.add_model(f"model{k}", points=g.uniform(0, 100, (7, 2)))
        idx.build()
        idx.save(out / f"seed_{level}_{structure}.svx")
    for level, structure in [("projective", "hash"), ("similarity", "kdtree")]:
        idx = sv.InvariantIndex(kind="space", level=level, structure=structure, sigma=0.5, neighbours=5,
                                local_affine=False)
        for k in range(2):
            idx.add_model(f"structure{k}", points=g.uniform(0, 10, (7, 3)))
        idx.build()
        idx.save(out / f"seed_space_{level}_{structure}.svx")
    # Six-point plane groups (the projective default; code dimension 30).
    idx = sv.InvariantIndex(level="projective", structure="kdtree", sigma=0.5, group=6)
    for k in range(2):
        idx.add_model(f"model{k}", points=g.uniform(0, 100, (7, 2)))
    idx.build()
    idx.save(out / "seed_projective6_kdtree.svx")
    # A space index of local affine codes (the projective default; code dimension 20: plane codes
    # of flat groups and tagged volume codes).
    idx = sv.InvariantIndex(kind="space", level="projective", structure="hash", sigma=0.5, neighbours=5)
    for k in range(2):
        pts = g.uniform(0, 10, (7, 3))
        pts[:4, 2] = 5.0  # a flat group among them
        idx.add_model(f"structure{k}", points=pts)
    idx.build()
    idx.save(out / "seed_space_projective_local_hash.svx")
    for p in sorted(ROOT.rglob("*")):
        if p.is_file():
            print(p.relative_to(ROOT), p.stat().st_size)


if __name__ == "__main__":
    main()
