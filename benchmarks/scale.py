"""Speed and scale: `stratview reconstruct` vs COLMAP's incremental mapper on the same database.

Synthetic COLMAP databases are written with pycolmap's Database API: N views on an arc (yaw steps
of 6°; a closed loop from 60 views on, steps 360°/N) looking outwards at a textured cylindrical wall 10 units away (yaw following
the loop, ±8° pitch and ±5° roll jitter, so the motion is not planar), one shared SIMPLE_PINHOLE
camera (f = 1000 px, 1024 × 768) with COLMAP's uncalibrated prior (1.2 · max(w, h)) in the
database, keypoints with 0.5 px noise, 10 % outlier keypoints, matches between views up to
`window` apart along the loop with 5 % wrong matches kept among the verified inliers
(two-view geometries with the true F). A view sees ~1200 wall points; tracks are ~10 views long.

For each N: wall time, peak RSS (each program in its own child process), views registered,
camera-centre error (after the best similarity) and focal error of stratview (C++ through the Python bindings, the CLI's code path) and of
pycolmap.incremental_mapping (COLMAP 4.2.1's mapper, CPU). Optionally castle-P30 (real photos).
Writes benchmarks/results/scale.md and scale.png (time vs images, matplotlib).

    .venv/bin/python benchmarks/scale.py --sizes 10 30 100 300
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import os
import pathlib
import resource
import shutil
import tempfile
import time

import numpy as np

WIDTH, HEIGHT, FOCAL = 1024, 768, 1000.0


def rot(axis, a):
    c, s = np.cos(a), np.sin(a)
    i, j = [(1, 2), (0, 2), (0, 1)][axis]
    R = np.eye(3)
    R[i, i] = R[j, j] = c
    R[i, j], R[j, i] = -s, s
    return R


def loop_scene(n, seed=0, spacing=1.0, depth=10.0, height=10.0, per_view=1200):
    """True cameras (R, t: x_cam = R X + t) and wall points of a loop of n views."""
    rng = np.random.default_rng(seed)
    # Yaw steps of at most 6° (a view overlaps ~9 neighbours): an arc for n < 60, a loop above.
    arc = min(2 * np.pi, n * np.deg2rad(6.0))
    radius = max(n * spacing / arc, 1.5)
    wall = radius + depth
    # Visible wall width per view ≈ 2 · depth · tan(fov/2); points so that a view sees per_view.
    visible = 2 * depth * (WIDTH / 2) / FOCAL * (height * 0.8)
    num_points = int(per_view * 2 * np.pi * wall * height / visible)
    phi = rng.uniform(0, 2 * np.pi, num_points)
    z = rng.uniform(-height / 2, height / 2, num_points)
    r = wall + rng.uniform(-1.0, 1.0, num_points)  # relief
    X = np.stack([r * np.cos(phi), r * np.sin(phi), z], 1)
    cams = []
    for i in range(n):
        a = arc * i / n
        c = np.array([radius * np.cos(a), radius * np.sin(a), rng.uniform(-0.5, 0.5)])
        # Camera axes: z (optical axis) radially outwards, y down (world −z), x = y × z.
        zc = np.array([np.cos(a), np.sin(a), 0.0])
        yc = np.array([0.0, 0.0, -1.0])
        xc = np.cross(yc, zc)
        R0 = np.stack([xc, yc, zc])  # rows: camera axes in world coordinates
        R = rot(2, np.deg2rad(rng.uniform(-5, 5))) @ rot(0, np.deg2rad(rng.uniform(-8, 8))) @ R0
        cams.append((R, -R @ c))
    return cams, X


def project(R, t, X):
    Y = X @ R.T + t
    x = FOCAL * Y[:, :2] / Y[:, 2:3] + np.array([WIDTH / 2, HEIGHT / 2])
    ok = (Y[:, 2] > 0.1) & (x[:, 0] >= 0) & (x[:, 0] < WIDTH) & (x[:, 1] >= 0) & (x[:, 1] < HEIGHT)
    return x, ok


def write_database(path, n, seed=0, window=12, noise=0.5, outlier_keypoints=0.10, wrong_matches=0.05):
    import pycolmap

    rng = np.random.default_rng(seed + 1)
    cams, X = loop_scene(n, seed)
    if os.path.exists(path):
        os.remove(path)
    db = pycolmap.Database.open(str(path))
    prior = 1.2 * max(WIDTH, HEIGHT)
    cam = pycolmap.Camera.create_from_model_id(1, pycolmap.CameraModelId.SIMPLE_PINHOLE, prior, WIDTH, HEIGHT)
    cid = db.write_camera(cam)
    ids, kp_of = [], []  # per view: image id, {point: keypoint index}
    K = np.array([[FOCAL, 0, WIDTH / 2], [0, FOCAL, HEIGHT / 2], [0, 0, 1]])
    for i, (R, t) in enumerate(cams):
        x, ok = project(R, t, X)
        pts = np.flatnonzero(ok)
        kps = x[pts] + rng.normal(0, noise, (len(pts), 2))
        extra = rng.uniform([0, 0], [WIDTH, HEIGHT], (int(outlier_keypoints * len(pts)), 2))
        allk = np.vstack([kps, extra]).astype(np.float32)
        order = rng.permutation(len(allk))
        allk = allk[order]
        where = np.empty(len(order), int)
        where[order] = np.arange(len(order))
        kp_of.append({int(p): int(where[k]) for k, p in enumerate(pts)})
        iid = db.write_image(pycolmap.Image(name=f"view_{i:04d}.png", camera_id=cid))
        db.write_keypoints(iid, allk)
        ids.append((iid, len(allk)))
    pairs = 0
    for a in range(n):
        for b in range(a + 1, n):
            if min(b - a, n - (b - a)) > window:
                continue
            shared = sorted(set(kp_of[a]) & set(kp_of[b]))
            if len(shared) < 30:
                continue
            m = np.array([[kp_of[a][p], kp_of[b][p]] for p in shared], np.uint32)
            bad = int(wrong_matches * len(m))
            if bad:
                rows = rng.choice(len(m), bad, replace=False)
                m[rows, 1] = rng.integers(0, ids[b][1], bad)
            Ra, ta = cams[a]
            Rb, tb = cams[b]
            Rr = Rb @ Ra.T
            tr = tb - Rr @ ta
            tx = np.array([[0, -tr[2], tr[1]], [tr[2], 0, -tr[0]], [-tr[1], tr[0], 0]])
            Kinv = np.linalg.inv(K)
            F = Kinv.T @ tx @ Rr @ Kinv
            db.write_matches(ids[a][0], ids[b][0], m)
            g = pycolmap.TwoViewGeometry()
            g.config = pycolmap.TwoViewGeometryConfiguration.UNCALIBRATED
            g.F = F / np.linalg.norm(F)
            g.inlier_matches = m
            db.write_two_view_geometry(ids[a][0], ids[b][0], g)
            pairs += 1
    db.close()
    return pairs, len(X)


def _child(queue, fn, args):
    t = time.perf_counter()
    try:
        out = fn(*args)
    except Exception as e:  # reported, not raised: one failure must not stop the table
        out = {"error": f"{type(e).__name__}: {e}"}
    out["time"] = time.perf_counter() - t
    out["rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    queue.put(out)


def median_run(runs):
    """The first run's results with the median time and the largest peak RSS of all runs ({} if none)."""
    if not runs:
        return {}
    out = dict(runs[0])
    times = [r["time"] for r in runs if "time" in r]
    if times:
        out["time"] = float(np.median(times))
        out["times"] = times
    if all("rss_mb" in r for r in runs):
        out["rss_mb"] = max(r["rss_mb"] for r in runs)
    return out


def run_isolated(fn, *args):
    """fn(*args) in a fresh process (peak RSS of that run alone)."""
    ctx = mp.get_context("spawn")
    q = ctx.Queue()
    p = ctx.Process(target=_child, args=(q, fn, args))
    p.start()
    out = q.get()
    p.join()
    return out


def quat_to_R(q):
    w, x, y, z = np.asarray(q, float) / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def centre_error(centres, n):
    """Camera centres against the truth: RMS distance after the best similarity (Umeyama), in %
    of the true centres' RMS distance from their mean. centres: {view index: centre}."""
    cams, _ = loop_scene(n, 0)
    keys = sorted(centres)
    if len(keys) < 3:
        return float("nan")
    from stratview.demo import _umeyama  # the demo's similarity fit (Umeyama 1991)

    A = np.array([centres[k] for k in keys])
    B = np.array([-R.T @ t for R, t in (cams[k] for k in keys)])
    s, R, t = _umeyama(A, B)
    E = s * A @ R.T + t - B
    B0 = B - B.mean(0)
    return float(100 * np.sqrt((E ** 2).sum(1).mean() / (B0 ** 2).sum(1).mean()))


def view_index(name):
    return int(name.split("_")[1].split(".")[0])  # view_0042.png


def run_stratview(db_path, out_dir):
    import stratview.colmap as svc

    r = svc.reconstruct(db_path, camera_model="SIMPLE_PINHOLE", progress=False) if _has_progress() else \
        svc.reconstruct(db_path, camera_model="SIMPLE_PINHOLE")
    f = float(r.model.cameras[0].params[0]) if len(r.model.cameras) else float("nan")
    images = list(r.model.images.values()) if hasattr(r.model.images, "values") else list(r.model.images)
    centres = {view_index(im.name): -quat_to_R(im.qvec).T @ np.asarray(im.tvec) for im in images}
    return {"registered": len(r.model.images), "focal": f, "status": str(r.status), "centres": centres}


def _has_progress():
    import stratview.colmap as svc

    return "progress" in (svc.reconstruct.__doc__ or "")


def run_colmap(db_path, out_dir):
    import pycolmap

    opts = pycolmap.IncrementalPipelineOptions()
    opts.num_threads = 1
    os.makedirs(out_dir, exist_ok=True)
    recs = pycolmap.incremental_mapping(db_path, out_dir, out_dir, options=opts)  # no images are read
    if not recs:
        return {"registered": 0, "focal": float("nan"), "status": "failed"}
    best = max(recs.values(), key=lambda r: r.num_reg_images())
    cam = next(iter(best.cameras.values()))
    centres = {view_index(im.name): np.asarray(im.projection_center()) for im in best.images.values()}
    return {"registered": best.num_reg_images(), "focal": float(cam.params[0]), "status": "ok", "centres": centres}


def plot(out, views, stratview_s, colmap_s=None):
    """Time vs images (log–log) to out/scale.png."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.loglog(views, stratview_s, "o-", label="stratview reconstruct")
    if colmap_s is not None:
        ax.loglog(views, colmap_s, "s-", label="COLMAP incremental mapper")
    ax.set_xlabel("images")
    ax.set_ylabel("wall time (s)")
    ax.legend()
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(pathlib.Path(out) / "scale.png", dpi=120)


def replot(out):
    """The figure again from the table in out/scale.md (no run)."""
    rows = []
    for l in (pathlib.Path(out) / "scale.md").read_text().splitlines():
        if l.startswith("| ") and l[2].isdigit():
            rows.append(l.split("|")[1:-1])
        elif rows:  # the first table only (older tables may follow in the notes)
            break
    plot(out, [int(r[0]) for r in rows], [float(r[3]) for r in rows], [float(r[4]) for r in rows])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sizes", type=int, nargs="+", default=[10, 30, 100, 300])
    ap.add_argument("--out", default=str(pathlib.Path(__file__).parent / "results"))
    ap.add_argument("--skip-colmap", action="store_true")
    ap.add_argument("--replot", action="store_true", help="only redraw scale.png from scale.md")
    ap.add_argument("--keep", action="store_true", help="keep the databases and models (printed folder)")
    ap.add_argument("--repeat", type=int, default=1,
                    help="runs of each program per size, alternated (stratview, COLMAP, stratview, …); "
                         "the table gives the median times and the ratio of the medians — this machine's "
                         "CPU speed varies by ±25 %% between runs of seconds")
    args = ap.parse_args(argv)
    if args.replot:
        return replot(args.out)
    work = pathlib.Path(tempfile.mkdtemp(prefix="stratview_scale_"))
    try:
        rows = measure(args, work)
    finally:
        if args.keep:
            print("kept", work)
        else:
            shutil.rmtree(work, ignore_errors=True)
    write_tables(args, rows)


def measure(args, work):
    rows = []
    for n in args.sizes:
        db = work / f"loop_{n}.db"
        pairs, npts = write_database(db, n)
        runs_s, runs_c = [], []
        for k in range(max(1, args.repeat)):
            runs_s.append(run_isolated(run_stratview, str(db), str(work / f"sv_{n}_{k}")))
            if not args.skip_colmap:
                runs_c.append(run_isolated(run_colmap, str(db), str(work / f"colmap_{n}_{k}")))
        s, c = median_run(runs_s), median_run(runs_c)
        for r in (s, c):
            if "centres" in r:
                r["centre_err"] = centre_error(r.pop("centres"), n)
        rows.append((n, pairs, npts, s, c))
        print(n, s, c, flush=True)
    return rows


def write_tables(args, rows):
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    lines = ["# Speed and scale (benchmarks/scale.py)", "",
             "Synthetic databases: arcs (6° yaw steps) below 60 views, closed loops above (see the script's docstring); "
             + (f"{args.repeat} alternated runs of each program per size (median times; each run's time in the notes)"
                if args.repeat > 1 else "one run each") + " on this machine, each",
             "program in its own process. Focal error against the true f = 1000 px; centre error: RMS distance of the",
             "camera centres from the true ones after the best similarity, in % of the true centres' RMS spread.", "",
             "| views | pairs | points | stratview s | COLMAP s | ratio | stratview RSS MB | COLMAP RSS MB | registered (sv / COLMAP) | focal err % (sv / COLMAP) | centre err % (sv / COLMAP) | stratview status |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for n, pairs, npts, s, c in rows:
        fe = lambda r: abs(r.get("focal", float("nan")) / FOCAL - 1) * 100
        ratio = s["time"] / c["time"] if c.get("time") else float("nan")
        lines.append(f"| {n} | {pairs} | {npts} | {s['time']:.1f} | {c.get('time', float('nan')):.1f} | {ratio:.2f} | "
                     f"{s['rss_mb']:.0f} | {c.get('rss_mb', float('nan')):.0f} | {s.get('registered', 0)} / {c.get('registered', 0)} | "
                     f"{fe(s):.3f} / {fe(c):.3f} | {s.get('centre_err', float('nan')):.3f} / {c.get('centre_err', float('nan')):.3f} | "
                     f"{s.get('status', s.get('error'))} |")
    if args.repeat > 1:
        lines.append("")
        for n, pairs, npts, s, c in rows:
            lines.append(f"- {n} views: stratview " + ", ".join(f"{t:.1f}" for t in s.get("times", []))
                         + " s; COLMAP " + ", ".join(f"{t:.1f}" for t in c.get("times", [])) + " s")
    (out / "scale.md").write_text("\n".join(lines) + "\n")
    plot(out, [r[0] for r in rows], [r[3]["time"] for r in rows],
         None if args.skip_colmap else [r[4]["time"] for r in rows])
    print((out / "scale.md").read_text())


if __name__ == "__main__":
    main()
