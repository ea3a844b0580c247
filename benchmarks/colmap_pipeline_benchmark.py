"""COLMAP pipeline benchmark (issue 5): stage times, metric BA vs pycolmap.bundle_adjustment, and
focal error vs COLMAP's incremental mapper on rendered scenes; real photographs if present.

Per rendered scene (stratview.render, 10 views, known K): render → pycolmap SIFT extraction and
exhaustive matching (CPU) → stratview.colmap.reconstruct from the database alone → COLMAP's
incremental mapper on the same database. Then, on stratview's metric model, the same metric
bundle adjustment problem (shared PINHOLE intrinsics f, cx, cy; the same observations and
start) by stratview.bundle_adjust_metric and by pycolmap.bundle_adjustment (Ceres in both).
Real photographs (../shared/data, when present): Merton-College-I (3 views) and sacre_coeur
(10 cameras, per-image intrinsics): registered views, reprojection error, focal lengths next to
COLMAP's.

Run: .venv/bin/python benchmarks/colmap_pipeline_benchmark.py [--scenes 3]
Writes benchmarks/results/colmap_pipeline.md (and prints it).
"""

from __future__ import annotations

import argparse
import os
import pathlib
import tempfile
import time

import numpy as np
import pycolmap

import stratview as sv
import stratview.colmap as svc
import stratview.render as render

OUT = pathlib.Path(__file__).resolve().parent / "results" / "colmap_pipeline.md"
SHARED = pathlib.Path(os.environ.get("STRATVIEW_SHARED_DATA",
                                     pathlib.Path(__file__).resolve().parents[2] / "shared" / "data"))


def features(db, images, per_image=False, model="SIMPLE_PINHOLE"):
    svc.build_database(db, images, camera_model=model, single_camera=not per_image)


def mapper(db, images, out):
    out.mkdir(parents=True, exist_ok=True)
    recs = pycolmap.incremental_mapping(str(db), str(images), str(out))
    return max(recs.values(), key=lambda r: r.num_reg_images()) if recs else None


def rms_of(rec):
    """RMS of the 2-D reprojection error of a pycolmap reconstruction (as stratview reports it)."""
    e = []
    for im in rec.images.values():
        cam = rec.cameras[im.camera_id]
        for p in im.points2D:
            if p.has_point3D():
                x = cam.img_from_cam(im.cam_from_world() * rec.points3D[p.point3D_id].xyz)
                e.append(np.sum((x - p.xy) ** 2))
    return float(np.sqrt(np.mean(e)))


def ba_comparison(model):
    """The same metric BA problem by both libraries, from stratview's metric model."""
    rec = svc.to_pycolmap(model)
    cams = {c.camera_id: c for c in model.cameras}
    P, index = [], {}
    for i, im in enumerate(model.images):
        c = cams[im.camera_id]
        A = np.array([[c.params[0], 0, c.params[2]], [0, c.params[1], c.params[3]], [0, 0, 1.0]])
        P.append(A @ np.c_[im.rotation(), im.tvec])
        index[im.image_id] = i
    pid = {p.point3D_id: k for k, p in enumerate(model.points3D)}
    X = np.array([p.xyz for p in model.points3D])
    ci, pi, xy = [], [], []
    for i, im in enumerate(model.images):
        for p in im.points2D:
            if p.point3D_id in pid:
                ci.append(i), pi.append(pid[p.point3D_id]), xy.append(p.xy)
    t0 = time.perf_counter()
    ours = sv.bundle_adjust_metric(P, X, np.array(ci), np.array(pi), np.array(xy), shared_intrinsics=True,
                                   square_pixels=False, zero_skew=True)
    t_ours = time.perf_counter() - t0
    o = pycolmap.BundleAdjustmentOptions()
    o.refine_focal_length = True
    o.refine_principal_point = True
    t0 = time.perf_counter()
    pycolmap.bundle_adjustment(rec, o)
    t_theirs = time.perf_counter() - t0
    return dict(ours_s=t_ours, theirs_s=t_theirs, ours_rms=ours.final_rms, theirs_rms=rms_of(rec),
                n_obs=len(ci))


def focal_error(model_cams, images, truth):
    by = {im["name"]: im["K"][0][0] for im in truth["images"]}
    cams = {c.camera_id: c for c in model_cams}
    return max(abs(cams[im.camera_id].params[0] - by[im.name]) / by[im.name] for im in images)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenes", type=int, default=3)
    ap.add_argument("--out", type=pathlib.Path, default=OUT)
    args = ap.parse_args(argv)
    pycolmap.logging.minloglevel = 2
    rows, ba_rows, real_rows = [], [], []
    with tempfile.TemporaryDirectory() as work:
        work = pathlib.Path(work)
        for motion in ("general", "zoom"):
            for seed in range(1, args.scenes + 1):
                d = work / f"{motion}{seed}"
                t0 = time.perf_counter()
                truth = render.render_dataset(d, motion, 10, seed=seed)
                t1 = time.perf_counter()
                features(d / "db.db", d / "images", per_image=(motion == "zoom"))
                t2 = time.perf_counter()
                t_read = time.perf_counter()
                svc.read_database(d / "db.db")
                t_read = time.perf_counter() - t_read
                r = svc.reconstruct(d / "db.db", assume="per_image" if motion == "zoom" else "constant",
                                    camera_model="PINHOLE")  # the BA comparison below is PINHOLE
                t3 = time.perf_counter()
                best = mapper(d / "db.db", d / "images", d / "mapper")
                t4 = time.perf_counter()
                ok = r.status in ("ok", "near-critical")
                ours_f = focal_error(r.model.cameras, r.model.images, truth) if ok else np.nan
                m = svc.from_pycolmap(best) if best is not None else None
                theirs_f = focal_error(m.cameras, m.images, truth) if m is not None else np.nan
                rows.append([motion, seed, r.status, len(r.model.images), 100 * ours_f,
                             best.num_reg_images() if best else 0, 100 * theirs_f,
                             t1 - t0, t2 - t1, t_read, t3 - t2 - t_read, t4 - t3])
                if ok and motion == "general":
                    ba_rows.append([seed] + list(ba_comparison(r.model).values()))
        for name, images, assume in (("Merton-College-I", SHARED / "vgg" / "Merton-College-I" / "images", "constant"),
                                     ("sacre_coeur", SHARED / "sacre_coeur" / "images", "per_image")):
            if not images.is_dir():
                real_rows.append(f"- {name}: not found at {images} (set STRATVIEW_SHARED_DATA)")
                continue
            d = work / name
            d.mkdir()
            features(d / "db.db", images, per_image=(assume == "per_image"), model="SIMPLE_RADIAL")
            r = svc.reconstruct(d / "db.db", assume=assume)
            best = mapper(d / "db.db", images, d / "mapper")
            ours = {im.name: [c for c in r.model.cameras if c.camera_id == im.camera_id][0].params[0] for im in r.model.images}
            theirs = {im.name: best.cameras[im.camera_id].params[0] for im in best.images.values()} if best else {}
            ratios = [ours[n] / theirs[n] for n in ours if n in theirs]
            real_rows.append(
                f"- {name} ({assume}): stratview {r.status}, {len(r.model.images)} views registered, "
                f"metric RMS {r.ladder.metric_rms:.3f} px (projective {r.ladder.projective_rms:.3f}); COLMAP "
                f"(SIMPLE_RADIAL) {best.num_reg_images() if best else 0} views, mean reprojection "
                f"{best.compute_mean_reprojection_error() if best else float('nan'):.3f} px; focal ours/COLMAP "
                f"median {np.median(ratios):.3f} (range {min(ratios):.3f}–{max(ratios):.3f}); ours "
                + ", ".join(f"{ours[n]:.0f}" for n in sorted(ours)) + "; COLMAP "
                + ", ".join(f"{theirs[n]:.0f}" for n in sorted(theirs)))
    lines = ["# COLMAP pipeline benchmark", "",
             "Rendered scenes (10 views, 640×480, known K); COLMAP = pycolmap 4.2.1 on CPU. "
             "Generated by `benchmarks/colmap_pipeline_benchmark.py`.", "",
             "| motion | seed | stratview status | views | stratview max focal error % | COLMAP mapper views | "
             "COLMAP max focal error % | render s | features+matching s | read DB s | stratview reconstruct s | COLMAP mapper s |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append("| " + " | ".join([r[0], str(r[1]), r[2], str(r[3]), f"{r[4]:.3f}", str(r[5]), f"{r[6]:.3f}"]
                                       + [f"{x:.2f}" for x in r[7:]]) + " |")
    lines += ["", "Metric bundle adjustment of the same problem (shared intrinsics, from stratview's model):", "",
              "| seed | stratview s | pycolmap s | time ratio | stratview RMS px | pycolmap RMS px | observations |",
              "|---|---|---|---|---|---|---|"]
    for b in ba_rows:
        lines.append(f"| {b[0]} | {b[1]:.3f} | {b[2]:.3f} | {b[1] / b[2]:.2f} | {b[3]:.6f} | {b[4]:.6f} | {b[5]} |")
    lines += ["", "Real photographs:", ""] + real_rows + [
        "", "Notes: the zoom scenes use per-image intrinsics for both (COLMAP: one camera per image). "
        "COLMAP's mapper fixes the principal point at the image centre (the truth here); stratview "
        "estimates it. Both BAs start from stratview's metric model (already at its optimum after the "
        "ladder's own metric BA), so the BA rows measure the cost of one more converged adjustment."]
    text = "\n".join(lines) + "\n"
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(text)
    print(text)


if __name__ == "__main__":
    main()
