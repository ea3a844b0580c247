"""Real-photograph benchmark (issue 16): stratview reconstruct vs COLMAP's uncalibrated incremental
mapper on the same COLMAP database, against ground-truth cameras where they exist.

Sets (from ../shared/data, STRATVIEW_SHARED_DATA): strecha/entry-P10 and strecha/castle-P30 (true K,
R, C in truth.json), vgg/Merton-College-I (3 photos; VGG's own cameras, an estimate, used for
rotations only) and sacre_coeur (10 Internet photos, per-image cameras, no truth).

Per set: pycolmap 4.2.1 SIFT extraction (SIMPLE_RADIAL, one camera for the set unless per-image)
and exhaustive matching on CPU, then, on that database, `stratview.colmap.reconstruct` and
`pycolmap.incremental_mapping` (its uncalibrated defaults: SIMPLE_RADIAL, focal prior
1.2·max(w, h), principal point fixed at the centre). Reported: views registered, focal error
(|f_x − f_x,true| / f_x,true; the true camera has aspect 1.0017, so a square-pixel model cannot do
better than ≈ 0.085 % against f_x — the error against √(f_x f_y) is given beside it), principal point
error (px), median / max relative rotation error over all pairs of registered views (gauge-free),
reprojection RMS, camera model chosen, status and wall time.

Run: .venv/bin/python benchmarks/real_photos.py [--sets entry-P10 castle-P30 ...] [--work DIR]
Writes benchmarks/results/real_photos.md (and prints it). Databases are cached in --work.
"""

from __future__ import annotations

import argparse
import itertools
import json
import os
import pathlib
import tempfile
import time

import numpy as np
import pycolmap

import stratview.colmap as svc
from colmap_pipeline_benchmark import rms_of  # the RMS of a pycolmap model, as stratview reports it

OUT = pathlib.Path(__file__).resolve().parent / "results" / "real_photos.md"
SHARED = pathlib.Path(os.environ.get("STRATVIEW_SHARED_DATA",
                                     pathlib.Path(__file__).resolve().parents[2] / "shared" / "data"))

SETS = {
    "entry-P10": ("strecha/entry-P10/images", "strecha", False),
    "castle-P30": ("strecha/castle-P30/images", "strecha", False),
    # Eight photos of one façade of repeated windows (sorted names 18–25), a harder short sequence:
    # self-calibration once found no plane at infinity there (the calibrated fallback, docs/colmap.md);
    # since the ladder fits the multi-view tracks it does, at the 4 px projective gate.
    "castle-P30[18:26]": ("strecha/castle-P30/images", "strecha", False),
    # Two more 8-photo stretches of façades where COLMAP's focal length was the better one (stop 44).
    "castle-P30[20:28]": ("strecha/castle-P30/images", "strecha", False),
    # Photos 22–29: the last view faced away from its points after every metric fit until views
    # facing away were registered again (stop 49; before, the calibrated fallback).
    "castle-P30[22:30]": ("strecha/castle-P30/images", "strecha", False),
    "Merton-College-I": ("vgg/Merton-College-I/images", "vgg", False),
    "sacre_coeur": ("sacre_coeur/images", None, True),
}


def build_database(db: pathlib.Path, images: pathlib.Path, per_image: bool) -> float:
    if db.exists():
        return 0.0
    t0 = time.perf_counter()
    tmp = db.with_suffix(".partial")
    tmp.unlink(missing_ok=True)
    # The same database on every run (SIFT on one thread, RANSAC seed 0): with pycolmap's threaded
    # defaults the short castle-P30 stretches self-calibrated on one extraction and needed the
    # calibrated fallback on another.
    svc.build_database(tmp, images, camera_model="SIMPLE_RADIAL", single_camera=not per_image)
    tmp.rename(db)
    return time.perf_counter() - t0


def base_set(name: str) -> str:
    """"castle-P30[18:26]" → "castle-P30"."""
    return name.split("[")[0]


def set_images(name: str, work: pathlib.Path) -> pathlib.Path:
    """The images folder of a set; for a "set[a:b]" subset, a folder of links to the sorted
    images a … b − 1 under work."""
    images = SHARED / SETS[name][0]
    if "[" not in name:
        return images
    a, b = (int(v) for v in name.split("[")[1].rstrip("]").split(":"))
    out = work / "images"
    out.mkdir(parents=True, exist_ok=True)
    for src in sorted(images.glob("*.jpg"))[a:b]:
        if not (out / src.name).exists():
            (out / src.name).symlink_to(src)
    return out


def truth_of(name: str, kind: str | None):
    """name → (K, R world→cam) or None."""
    name = base_set(name)
    if kind == "strecha":
        d = json.loads((SHARED / "strecha" / name / "truth.json").read_text())
        return {k: (colmap_pixel_convention(np.array(v["K"])), np.array(v["R_cam_to_world"]).T)
                for k, v in d.items()}
    if kind == "vgg":
        root = SHARED / "vgg" / name
        out = {}
        for p in sorted(root.glob("*.P")):
            P = np.loadtxt(p)
            K, R = rq(P[:, :3])
            out[p.stem + ".jpg"] = (K, R)
        return out
    return None


def colmap_pixel_convention(K):
    """truth.json's K puts pixel centres at integer coordinates (SOURCE.md scales it by
    c' = (c + 0.5)/2 − 0.5); COLMAP's keypoints — and so every camera estimated from them — put
    the first pixel's centre at (0.5, 0.5) (its SIFT adds 0.5 to VLFeat's positions): the truth's
    principal point in COLMAP's convention is c + 0.5."""
    K = K.copy()
    K[:2, 2] += 0.5
    return K


def rq(M):
    """M = K R with K upper triangular, positive diagonal, R a rotation."""
    Q, U = np.linalg.qr(np.flipud(M).T)
    K = np.flipud(np.fliplr(U.T))
    R = np.flipud(Q.T)
    S = np.diag(np.sign(np.diag(K)))
    K, R = K @ S, S @ R
    if np.linalg.det(R) < 0:
        R = -R
    return K / K[2, 2], R


def main_camera_images(model):
    """Names of the images of the camera shared by most images (a model with intrinsics changes
    has further cameras for the views that changed)."""
    count = {}
    for im in model.images:
        count[im.camera_id] = count.get(im.camera_id, 0) + 1
    main = max(count, key=count.get)
    return {im.name for im in model.images if im.camera_id == main}


def cameras_of(model):
    """image name → (K, R world→cam) of a stratview Model."""
    cams = {c.camera_id: c for c in model.cameras}
    out = {}
    for im in model.images:
        c = cams[im.camera_id]
        p = list(c.params)
        if len(p) == 3 or c.model_id in (0, 2, 3):  # SIMPLE_PINHOLE, SIMPLE_RADIAL, RADIAL: f cx cy …
            K = np.array([[p[0], 0, p[1]], [0, p[0], p[2]], [0, 0, 1.0]])
        else:  # PINHOLE, OPENCV: fx fy cx cy …
            K = np.array([[p[0], 0, p[2]], [0, p[1], p[3]], [0, 0, 1.0]])
        out[im.name] = (K, im.rotation())
    return out


def rotation_errors(est, truth):
    names = sorted(set(est) & set(truth))
    errs = []
    for a, b in itertools.combinations(names, 2):
        Re = est[b][1] @ est[a][1].T
        Rt = truth[b][1] @ truth[a][1].T
        c = (np.trace(Re @ Rt.T) - 1) / 2
        errs.append(np.degrees(np.arccos(np.clip(c, -1, 1))))
    return (float(np.median(errs)), float(np.max(errs))) if errs else (np.nan, np.nan)


def intrinsics_errors(est, truth, main=None):
    names = sorted(set(est) & set(truth) & (main if main is not None else set(est)))
    fe, fg, pe = [], [], []
    for n in names:
        K, Kt = est[n][0], truth[n][0]
        fe.append(abs(K[0, 0] - Kt[0, 0]) / Kt[0, 0])
        fg.append(abs(np.sqrt(K[0, 0] * K[1, 1]) - np.sqrt(Kt[0, 0] * Kt[1, 1])) / np.sqrt(Kt[0, 0] * Kt[1, 1]))
        pe.append(np.linalg.norm(K[:2, 2] - Kt[:2, 2]))
    if not names:
        return np.nan, np.nan, np.nan
    return 100 * float(np.max(fe)), 100 * float(np.max(fg)), float(np.max(pe))


def run_stratview(db, per_image, camera_model="SIMPLE_RADIAL"):
    t0 = time.perf_counter()
    r = svc.reconstruct(db, assume="per_image" if per_image else "constant", camera_model=camera_model)
    t = time.perf_counter() - t0
    ok = r.status in ("ok", "near-critical")
    model = f"{r.ladder.camera_model.name} ({r.ladder.model_chosen or '—'})"
    if ok and len(r.model.cameras) > 1 and r.ladder.intrinsics == "constant":
        model += f", {len(r.model.cameras)} cameras (changes at views {list(r.ladder.intrinsics_changes)})"
    return dict(status=r.status, views=len(r.model.images) if ok else 0,
                cams=cameras_of(r.model) if ok else {}, rms=r.ladder.metric_rms if ok else np.nan,
                main=main_camera_images(r.model) if ok else set(), model=model, time=t,
                note=r.ladder.reason, result=r)


def run_colmap(db, images, work):
    out = work / "mapper"
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    recs = pycolmap.incremental_mapping(str(db), str(images), str(out))
    t = time.perf_counter() - t0
    if not recs:
        return dict(status="no model", views=0, cams={}, rms=np.nan, main=set(), model="SIMPLE_RADIAL", time=t,
                    note="")
    best = max(recs.values(), key=lambda r: r.num_reg_images())
    m = svc.from_pycolmap(best)
    return dict(status="ok", views=best.num_reg_images(), cams=cameras_of(m), rms=rms_of(best),
                main=main_camera_images(m), model="SIMPLE_RADIAL", time=t, note="")


def truth_consistency_rows(name, db, r):
    """How the ground truth fits the observations stratview kept (its final fit's inliers): the
    truth's cameras with the points adjusted; K adjusted with every pose held at the truth
    (calibration from known poses: PINHOLE, fx fy cx cy); and free metric bundle adjustments
    (SIMPLE_RADIAL, the first pose held) started from the truth and from stratview's result — the
    same minimum from both means the errors of the table above are those of the least-squares
    optimum on these observations, not of the pipeline's path to it; then the same without the
    observations that the truth (its cameras, the points adjusted) misses by more than 2 px — a
    selection by the truth, for the diagnosis only."""
    import stratview as sv

    d = json.loads((SHARED / "strecha" / base_set(name) / "truth.json").read_text())
    names = {im.image_id: im.name for im in svc.read_database(str(db)).images}
    reg = [i for i, ok in zip(r.image_ids, r.projective.registered) if ok]
    cams = []
    for i in reg:
        K = colmap_pixel_convention(np.array(d[names[i]]["K"]))
        R = np.array(d[names[i]]["R_cam_to_world"]).T
        cams.append(K @ np.c_[R, -R @ np.array(d[names[i]]["C"])])
    Kt = colmap_pixel_convention(np.array(d[names[reg[0]]]["K"]))
    ci, pi, xy = (np.asarray(a) for a in r.ladder_observations)
    finite = np.array([abs(x[3]) > 1e-12 for x in r.ladder.points])
    m = np.asarray(r.ladder.inlier, bool) & finite[pi]
    ci, pi, xy = ci[m], pi[m], xy[m]
    X = np.zeros((int(pi.max()) + 1, 3))
    for p in np.unique(pi):
        k = pi == p
        Xh = np.asarray(sv.triangulate([cams[c] for c in ci[k]], [np.r_[u, 1] for u in xy[k]])).ravel()
        X[p] = Xh[:3] / Xh[3]

    def opts(**kw):
        o = sv.MetricBundleOptions()
        o.zero_skew, o.function_tolerance, o.max_iterations = True, 1e-10, 500
        for k, v in kw.items():
            setattr(o, k, v)
        return o

    held = list(range(len(cams)))
    pts = sv.bundle_adjust_metric_with(cams, X, ci, pi, xy, opts(
        constant_views=held, refine_focal=False, refine_aspect=False, refine_principal_point=False,
        huber_delta=1.0, max_iterations=50))
    X = np.asarray(pts.points)
    ours = ([np.asarray(P) for P in r.ladder.cameras],
            np.array([x[:3] / x[3] if f else np.zeros(3) for x, f in zip(r.ladder.points, finite)]))
    every = np.ones(len(pi), bool)
    fits = [("the truth's cameras, points adjusted", every, pts),
            ("poses held at the truth, K adjusted (PINHOLE)", every,
             sv.bundle_adjust_metric_with(cams, X, ci, pi, xy, opts(constant_views=held)))]
    # The observations the truth misses by > 2 px (tracks it does not explain, which the
    # reconstruction absorbs): the free fits again without them.
    Y = np.einsum("nij,nj->ni", np.array(cams)[ci], np.c_[X[pi], np.ones(len(pi))])
    near = np.linalg.norm(Y[:, :2] / Y[:, 2:] - xy, axis=1) <= 2.0
    for sel, what in ((np.ones(len(pi), bool), ""), (near, ", without the observations the truth misses by > 2 px")):
        for start, (P, Y) in (("the truth", (cams, X)), ("stratview's result", ours)):
            fits.append((f"free (SIMPLE_RADIAL) from {start}{what}", sel, sv.bundle_adjust_metric_with(
                P, Y, ci[sel], pi[sel], xy[sel], opts(square_pixels=True, radial_coefficients=1))))
    rows = []
    for label, sel, f in fits:
        A = np.array(f.A[0])
        rows.append(f"| {name} | {label} | {sel.sum()} | {f.final_rms:.4f} | {100 * (A[0, 0] / Kt[0, 0] - 1):+.3f} | "
                    f"{100 * (A[1, 1] / Kt[1, 1] - 1):+.3f} | {A[0, 2] - Kt[0, 2]:+.2f}, {A[1, 2] - Kt[1, 2]:+.2f} |")
    return rows


def corridor_rows():
    """The VGG Corridor tracks (11 views, forward motion: near-critical for self-calibration),
    discarded to a random projective frame and upgraded with each camera model."""
    import stratview as sv

    root = SHARED / "vgg" / "Corridor"
    if not root.is_dir():
        return [f"- Corridor: not found at {root}"]
    d = sv.load_vgg_dataset(str(root))
    X = np.c_[d.points, np.ones(len(d.points))]
    G = np.random.default_rng(0).normal(size=(4, 4)) + 3 * np.eye(4)
    ci, pi, xy = [], [], []
    for p, row in enumerate(d.tracks):
        for v, k in enumerate(row):
            if k >= 0:
                ci.append(v), pi.append(p), xy.append(d.corners[v][k])
    Kv = rq(np.asarray(d.cameras[0])[:, :3])[0]
    out = [f"VGG Corridor tracks ({len(d.cameras)} views, {len(X)} points; VGG's own camera 0: "
           f"f = {Kv[0, 0]:.1f}, {Kv[1, 1]:.1f}, pp = ({Kv[0, 2]:.1f}, {Kv[1, 2]:.1f})):", ""]
    for cm in ("PINHOLE", "SIMPLE_RADIAL"):
        t0 = time.perf_counter()
        res = sv.upgrade([P @ G for P in d.cameras], points=np.linalg.solve(G, X.T).T,
                         observations=(np.array(ci), np.array(pi), np.array(xy)), camera_model=cm,
                         principal_points=[256.0, 256.0])
        f = f"{res.A[0][0, 0]:.1f}" if len(res.A) else "—"
        out.append(f"- {cm}: status **{res.status}** ({res.critical_motion or 'no critical motion'}), model "
                   f"{res.model_chosen or '—'}, f = {f}, {time.perf_counter() - t0:.1f} s; fixed: "
                   f"{'; '.join(res.fixed) or '—'}; unobservable: {'; '.join(res.unobservable) or '—'}")
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sets", nargs="*", default=list(SETS))
    ap.add_argument("--work", type=pathlib.Path, default=None, help="database cache (default: a temporary folder)")
    ap.add_argument("--out", type=pathlib.Path, default=OUT)
    ap.add_argument("--camera_models", nargs="*", default=["SIMPLE_RADIAL"],
                    help="stratview rows: one per camera model (COLMAP's mapper keeps its default)")
    args = ap.parse_args(argv)
    pycolmap.logging.minloglevel = 2
    rows, notes, consistency = [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        work = args.work or pathlib.Path(tmp)
        for name in args.sets:
            rel, kind, per_image = SETS[name]
            images = SHARED / rel
            if not images.is_dir():
                notes.append(f"- {name}: not found at {images} (set STRATVIEW_SHARED_DATA)")
                continue
            d = work / name
            d.mkdir(parents=True, exist_ok=True)
            images = set_images(name, d)
            db = d / "database.db"
            t_db = build_database(db, images, per_image)
            truth = truth_of(name, kind)
            n_images = len(list(images.glob("*.jpg")))
            runs = [("stratview" if cm == "SIMPLE_RADIAL" else f"stratview, --camera_model {cm}",
                     run_stratview(db, per_image, cm)) for cm in args.camera_models]
            for who, res in runs + [("COLMAP mapper", run_colmap(db, images, d))]:
                fe, fg, pe = (intrinsics_errors(res["cams"], truth, res["main"]) if truth and kind == "strecha"
                              else (np.nan,) * 3)
                med, mx = rotation_errors(res["cams"], truth) if truth else (np.nan, np.nan)
                rows.append([name, who, f"{res['views']}/{n_images}", fe, fg, pe, med, mx, res["rms"],
                             res["model"], res["status"], res["time"]])
                if kind == "strecha" and res.get("result") is not None and res["status"] in ("ok", "near-critical"):
                    consistency += truth_consistency_rows(name, db, res["result"])
                if res["note"]:
                    notes.append(f"- {name}, {who}: {res['note']}")
            if t_db:
                notes.append(f"- {name}: features + exhaustive matching {t_db:.0f} s")
    f = lambda x, p=3: "—" if x is None or (isinstance(x, float) and np.isnan(x)) else f"{x:.{p}f}"
    lines = ["# Real photographs: stratview reconstruct vs COLMAP's mapper", "",
             "Generated by `benchmarks/real_photos.py` (pycolmap 4.2.1, CPU, same database for both; "
             "COLMAP with its uncalibrated defaults). Focal error (max over the images of the main camera, "
             "the one most images share): |f_x − f_x,true|/f_x,true; "
             "√(f_x f_y) error beside it (the true aspect is 1.0017). Rotation: relative rotation error "
             "over all pairs. Merton-I: VGG's cameras (an estimate) for rotations only.", "",
             "| set | program | views | focal error % | √(fx fy) error % | pp error px | rot. median ° | rot. max ° | "
             "RMS px | camera model | status | time s |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append("| " + " | ".join([r[0], r[1], r[2], f(r[3]), f(r[4]), f(r[5], 1), f(r[6]), f(r[7]), f(r[8]),
                                        r[9], r[10], f(r[11], 1)]) + " |")
    if consistency:
        lines += ["", "The ground truth against the observations stratview kept (`truth_consistency_rows`; "
                  "truth principal point in COLMAP's pixel convention, `colmap_pixel_convention`; plain least "
                  "squares but the points' placement, Huber 1 px). Errors relative to the truth's K:", "",
                  "| set | fit | observations | RMS px | fx error % | fy error % | pp error px (x, y) |",
                  "|---|---|---|---|---|---|---|"] + consistency
    lines += [""] + corridor_rows()
    lines += ["", "Notes:", ""] + notes
    text = "\n".join(lines) + "\n"
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(text)
    print(text)


if __name__ == "__main__":
    main()
