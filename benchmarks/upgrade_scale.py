"""Upgrade of a large existing model (issue 17): stratview's upgrade against pycolmap's bundle
adjustment of the same metric problem.

A synthetic metric COLMAP model (text format, written here): N cameras on a circle of radius
100 looking outward (±5° of yaw and pitch), one shared PINHOLE camera (f = 1000 px, 1920 × 1080),
M points on the ring wall around them (radius 112–125, height ±8), each point observed by at
most 8 of the cameras that see it (chosen at random), 0.5 px noise. Then, in one run:

* stratview: ``stratview.colmap.upgrade`` (the model's metric frame discarded by a random 4×4 H,
  the self-calibration ladder — its linear stages on a subset of tracks —, metric BA of every
  observation): total time, the time of each stage of its report, focal error, final RMS;
* COLMAP: ``pycolmap.bundle_adjustment`` of the true model with the noisy observations (the same
  parameters: shared f, cx, cy, every pose and point) — an easier start than stratview's, which
  begins from a projective reconstruction.

Run: .venv/bin/python benchmarks/upgrade_scale.py [--cameras 1000 --points 100000 --threads 0]
Writes benchmarks/results/upgrade_scale.md (and prints it).
"""

from __future__ import annotations

import argparse
import pathlib
import tempfile
import time

import numpy as np

OUT = pathlib.Path(__file__).parent / "results" / "upgrade_scale.md"
W, H_IMG, F = 1920, 1080, 1000.0


def rotation_outward(theta, yaw, pitch):
    """cam_from_world rotation of a camera looking along the outward radial direction at angle
    theta, perturbed by yaw and pitch (radians); image y points down (world z up)."""
    d = np.array([np.cos(theta + yaw) * np.cos(pitch), np.sin(theta + yaw) * np.cos(pitch), np.sin(pitch)])
    x = np.cross(d, [0.0, 0.0, 1.0])
    x /= np.linalg.norm(x)
    y = np.cross(d, x)
    return np.vstack([x, y, d])


def quaternion(R):
    """(qw, qx, qy, qz) of a rotation matrix (COLMAP's order)."""
    w = np.sqrt(max(1e-12, 1 + np.trace(R))) / 2
    return np.array([w, (R[2, 1] - R[1, 2]) / (4 * w), (R[0, 2] - R[2, 0]) / (4 * w), (R[1, 0] - R[0, 1]) / (4 * w)])


def write_scene(path: pathlib.Path, n_cams: int, n_points: int, seed: int = 0, max_views: int = 8):
    """The synthetic model as COLMAP text files; returns (observations, points kept)."""
    g = np.random.default_rng(seed)
    cx, cy = W / 2, H_IMG / 2
    Rs, ts = [], []
    for i in range(n_cams):
        th = 2 * np.pi * i / n_cams
        R = rotation_outward(th, g.uniform(-0.09, 0.09), g.uniform(-0.09, 0.09))
        C = np.array([100 * np.cos(th), 100 * np.sin(th), g.uniform(-1, 1)])
        Rs.append(R)
        ts.append(-R @ C)
    phi = g.uniform(0, 2 * np.pi, n_points)
    rho = g.uniform(112, 125, n_points)
    X = np.c_[rho * np.cos(phi), rho * np.sin(phi), g.uniform(-8, 8, n_points)]
    seen = [[] for _ in range(n_points)]  # (camera, x, y) per point
    for i, (R, t) in enumerate(zip(Rs, ts)):
        Y = X @ R.T + t
        z = Y[:, 2]
        with np.errstate(divide="ignore", invalid="ignore"):
            u = F * Y[:, 0] / z + cx
            v = F * Y[:, 1] / z + cy
        ok = np.flatnonzero((z > 1) & (u >= 0) & (u < W) & (v >= 0) & (v < H_IMG))
        for p in ok:
            seen[p].append(i)
    per_image = [[] for _ in range(n_cams)]  # (x, y, point id)
    tracks = []
    pid = 0
    for p in range(n_points):
        if len(seen[p]) < 2:
            continue
        cams = g.choice(seen[p], size=min(max_views, len(seen[p])), replace=False)
        pid += 1
        track = []
        for i in sorted(cams):
            y = Rs[i] @ X[p] + ts[i]
            xy = np.array([F * y[0] / y[2] + cx, F * y[1] / y[2] + cy]) + g.normal(0, 0.5, 2)
            track.append((i + 1, len(per_image[i])))
            per_image[i].append((xy[0], xy[1], pid))
        tracks.append((pid, X[p], track))
    path.mkdir(parents=True, exist_ok=True)
    (path / "cameras.txt").write_text(f"1 PINHOLE {W} {H_IMG} {F} {F} {cx} {cy}\n")
    with open(path / "images.txt", "w") as f:
        for i in range(n_cams):
            q = quaternion(Rs[i])
            f.write(f"{i + 1} {' '.join(f'{v:.17g}' for v in q)} {' '.join(f'{v:.17g}' for v in ts[i])} 1 img{i:05d}.jpg\n")
            f.write(" ".join(f"{x:.6f} {y:.6f} {p}" for x, y, p in per_image[i]) + "\n")
    with open(path / "points3D.txt", "w") as f:
        for p, xyz, track in tracks:
            f.write(f"{p} {xyz[0]:.17g} {xyz[1]:.17g} {xyz[2]:.17g} 128 128 128 0 "
                    + " ".join(f"{im} {k}" for im, k in track) + "\n")
    return sum(len(t[2]) for t in tracks), len(tracks)


def stratview_upgrade(path, threads, points_per_view=-1, linear_only=False):
    """``linear_only``: no projective refinement, no metric BA — the plane at infinity and the
    calibration from the input cameras (the linear stages)."""
    import stratview as sv
    import stratview.colmap as svc

    model = svc.read_model(str(path))
    opts = sv._core.SelfCalibrationOptions()
    opts.bundle.num_threads = threads
    opts.calibration_points_per_view = points_per_view
    if linear_only:
        opts.projective_refine = False
        opts.metric_refine = False
    t0 = time.perf_counter()
    out, res, _ = svc.upgrade(model, assume="constant", options=opts)
    total = time.perf_counter() - t0
    f_est = out.cameras[0].params[0] if out is not None else float("nan")
    return dict(total=total, status=res.status, focal_err=abs(f_est - F) / F * 100,
                rms=getattr(res, "final_rms", float("nan")), report=res.report())


def pycolmap_ba(path, threads):
    import pycolmap

    rec = pycolmap.Reconstruction(str(path))
    o = pycolmap.BundleAdjustmentOptions()
    o.refine_focal_length = True
    o.refine_principal_point = True
    o.ceres.solver_options.num_threads = threads if threads > 0 else -1
    t0 = time.perf_counter()
    pycolmap.bundle_adjustment(rec, o)
    dt = time.perf_counter() - t0
    cam = next(iter(rec.cameras.values()))
    errs = []
    for im in rec.images.values():
        for p2 in im.points2D:
            if p2.has_point3D():
                errs.append(np.sum((im.project_point(rec.points3D[p2.point3D_id].xyz) - p2.xy) ** 2)
                            if hasattr(im, "project_point") else np.nan)
    return dict(total=dt, focal_err=abs(cam.params[0] - F) / F * 100,
                rms=float(np.sqrt(np.nanmean(errs))) if errs else float("nan"))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cameras", type=int, default=1000)
    ap.add_argument("--points", type=int, default=100000)
    ap.add_argument("--threads", type=int, default=0, help="Ceres threads of both (0: automatic / all)")
    ap.add_argument("--points_per_view", type=int, nargs="+", default=[-1],
                    help="SelfCalibrationOptions.calibration_points_per_view values to run (0: all tracks, "
                         "-1: the library's automatic rule)")
    ap.add_argument("--out", type=pathlib.Path, default=OUT)
    args = ap.parse_args(argv)
    import pycolmap

    pycolmap.logging.minloglevel = 2
    with tempfile.TemporaryDirectory() as d:
        path = pathlib.Path(d) / "model"
        t0 = time.perf_counter()
        n_obs, n_pts = write_scene(path, args.cameras, args.points)
        print(f"scene: {args.cameras} cameras, {n_pts} points, {n_obs} observations ({time.perf_counter() - t0:.0f} s)", flush=True)
        runs = []
        lin = stratview_upgrade(path, args.threads, linear_only=True)
        print(f"stratview linear stages {lin['total']:.1f} s, status {lin['status']}", flush=True)
        for ppv in args.points_per_view:
            r = stratview_upgrade(path, args.threads, ppv)
            print(f"stratview upgrade (calibration_points_per_view {ppv}) {r['total']:.1f} s, status {r['status']}", flush=True)
            runs.append((ppv, r))
        cm = pycolmap_ba(path, args.threads)
        print(f"pycolmap.bundle_adjustment {cm['total']:.1f} s", flush=True)
    lines = ["# Upgrade of a large model (benchmarks/upgrade_scale.py)", "",
             f"{args.cameras} cameras, {n_pts} points, {n_obs} observations (one shared PINHOLE camera, f = 1000 px, "
             f"0.5 px noise); Ceres threads: {args.threads or 'automatic'} (both).", "",
             "| program | what | s | ratio to pycolmap | focal err % | status |", "|---|---|---|---|---|---|"]
    lines.append(f"| stratview | linear stages only (no projective refinement, no metric BA; import included) | "
                 f"{lin['total']:.1f} | {lin['total'] / cm['total']:.2f} | {lin['focal_err']:.4f} | {lin['status']} |")
    for ppv, r in runs:
        what = "upgrade (random H, ladder, metric BA)" + (f", calibration on {ppv} points per view" if ppv else "")
        lines.append(f"| stratview | {what} | {r['total']:.1f} | {r['total'] / cm['total']:.2f} | {r['focal_err']:.4f} | {r['status']} |")
    lines += [f"| pycolmap 4.2.1 | bundle_adjustment from the true model | {cm['total']:.1f} | 1 | {cm['focal_err']:.4f} | — |", ""]
    for ppv, r in runs:
        lines += [f"stratview's stage report (calibration_points_per_view {ppv}):", "", "```", r["report"].rstrip(), "```", ""]
    args.out.write_text("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
