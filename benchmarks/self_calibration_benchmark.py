"""Self-calibration benchmark (issue 4): the whole ladder vs an oracle and the peers.

Scene per trial: 10 views with one constant K (f ∈ [600, 1400], square pixels, zero skew,
principal point at the centre of a 640×480 image), 200 points in [-1, 1]³, cameras 4–8 units
away looking at the origin, pixel noise σ; the observations only are given to stratview.

Methods (all from the same noisy observations):
  stratview  sv.reconstruct_projective (8-point, resection, projective BA) → sv.upgrade
             (modulus constraint → K from eq. 63 → metric BA, shared intrinsics, zero skew,
             fx, fy, cx, cy free; the principal point is *not* given).
  oracle     metric BA started at the ground truth, same parameterisation (the best any
             method can reach with this model).
  poselib    poselib.focals_from_fundamental (Bougnoux) on every pair, median focal; given
             the true principal point (the image centre).
  pytheia    pytheia.sfm.SharedFocalLengthsFromFundamentalMatrix on every pair (F moved to
             centred coordinates), median focal; given the principal point.
  pycolmap   pycolmap.calibrate_view_graph on a scratch database holding the F's and inlier
             matches (one SIMPLE_PINHOLE camera, principal point at the centre).
The peers get the F's of stratview's projective reconstruction (the best F's available).

Run: .venv/bin/python benchmarks/self_calibration_benchmark.py [--trials 50]
Writes benchmarks/results/self_calibration.md (and prints it).
"""

from __future__ import annotations

import argparse
import pathlib
import platform
import sys
import tempfile
import time

import numpy as np

import stratview as sv

try:
    import poselib
except ImportError:  # pragma: no cover
    poselib = None
try:
    import pytheia as pt
except ImportError:  # pragma: no cover
    pt = None
try:
    import pycolmap
except ImportError:  # pragma: no cover
    pycolmap = None

OUT = pathlib.Path(__file__).resolve().parent / "results" / "self_calibration.md"
W, H = 640, 480


def look_at(C, g):
    z = -C + 0.3 * g.normal(size=3)
    z /= np.linalg.norm(z)
    x = np.cross(g.normal(size=3), z)
    x /= np.linalg.norm(x)
    return np.vstack([x, np.cross(z, x), z])


def make_trial(seed, views, points, sigma):
    g = np.random.default_rng(seed)
    f = g.uniform(600, 1400)
    A = np.array([[f, 0, W / 2], [0, f, H / 2], [0, 0, 1.0]])
    R, C = [], []
    for _ in range(views):
        c = g.uniform(4, 8) * (lambda v: v / np.linalg.norm(v))(g.normal(size=3))
        R.append(look_at(c, g))
        C.append(c)
    P = [A @ np.c_[Ri, -Ri @ Ci] for Ri, Ci in zip(R, C)]
    X = g.uniform(-1, 1, (points, 3))
    ci, pi, xy = [], [], []
    for i, Pi in enumerate(P):
        h = (Pi @ np.c_[X, np.ones(points)].T).T
        ci += [i] * points
        pi += list(range(points))
        xy.append(h[:, :2] / h[:, 2:] + g.normal(0, sigma, (points, 2)))
    return dict(A=A, R=R, P=P, X=X, obs=(np.array(ci), np.array(pi), np.vstack(xy)))


def rotation_error_deg(R_est, R_true):
    """Median over views i > 0 of the angle between estimated and true relative rotations."""
    errs = []
    for i in range(1, len(R_true)):
        D = (R_est[i] @ R_est[0].T) @ (R_true[i] @ R_true[0].T).T
        errs.append(np.degrees(np.arccos(np.clip((np.trace(D) - 1) / 2, -1, 1))))
    return float(np.median(errs))


def rotations(cameras):
    return [sv.decompose_camera(P).R for P in cameras]


def focal_err(A, f):
    return abs(0.5 * (A[0, 0] + A[1, 1]) - f) / f


def run_stratview(t):
    """The projective reconstruction and the upgrade, with the seconds each took."""
    t0 = time.perf_counter()
    rec = sv.reconstruct_projective(len(t["P"]), *t["obs"])
    t1 = time.perf_counter()
    res = sv.upgrade(rec.cameras, points=rec.points, observations=t["obs"])
    return rec, res, t1 - t0, time.perf_counter() - t1


def run_oracle(t):
    return sv.bundle_adjust_metric(t["P"], t["X"], *t["obs"], shared_intrinsics=True, zero_skew=True)


def pair_fs(cameras):
    n = len(cameras)
    return [((i, j), sv.fundamental_from_projections(cameras[i], cameras[j]))
            for i in range(n) for j in range(i + 1, n)]


def run_poselib(Fs):
    pp = np.array([W / 2, H / 2])
    fs = []
    for _, F in Fs:
        c1, c2 = poselib.focals_from_fundamental(F, pp, pp)
        fs += [c1.focal(), c2.focal()]
    fs = [f for f in fs if np.isfinite(f) and f > 0]
    return float(np.median(fs)) if fs else np.nan


def run_pytheia(Fs):
    T = np.array([[1, 0, W / 2], [0, 1, H / 2], [0, 0, 1.0]])
    fs = []
    for _, F in Fs:
        ok, f = pt.sfm.SharedFocalLengthsFromFundamentalMatrix(T.T @ F @ T)
        if ok and np.isfinite(f) and f > 0:
            fs.append(f)
    return float(np.median(fs)) if fs else np.nan


def run_pycolmap(Fs, t, workdir):
    path = pathlib.Path(workdir) / "view_graph.db"
    if path.exists():
        path.unlink()
    ci, pi, xy = t["obs"]
    n = len(t["P"])
    db = pycolmap.Database.open(str(path))
    cam = pycolmap.Camera.create_from_model_id(1, pycolmap.CameraModelId.SIMPLE_PINHOLE,
                                               1.2 * max(W, H), W, H)
    cid = db.write_camera(cam)
    ids = []
    for i in range(n):
        iid = db.write_image(pycolmap.Image(name=f"view{i}.png", camera_id=cid))
        ids.append(iid)
        db.write_keypoints(iid, xy[ci == i].astype(np.float32))  # point p is keypoint p
    m = len(t["X"])
    matches = np.c_[np.arange(m), np.arange(m)].astype(np.uint32)
    for (i, j), F in Fs:
        tvg = pycolmap.TwoViewGeometry()
        tvg.config = pycolmap.TwoViewGeometryConfiguration.UNCALIBRATED
        tvg.F = F
        tvg.inlier_matches = matches
        db.write_matches(ids[i], ids[j], matches)
        db.write_two_view_geometry(ids[i], ids[j], tvg)
    db.close()
    if not pycolmap.calibrate_view_graph(str(path), pycolmap.ViewGraphCalibrationOptions()):
        return np.nan
    db = pycolmap.Database.open(str(path))
    f = db.read_all_cameras()[0].params[0]
    db.close()
    return float(f)


def stats(v):
    v = np.asarray([x for x in v if np.isfinite(x)])
    if len(v) == 0:
        return "—", "—"
    return v, None


def fmt(values, scale=1.0, digits=3):
    v = np.asarray(values, float)
    ok = v[np.isfinite(v)]
    if len(ok) == 0:
        return "—"
    return f"{np.median(ok) * scale:.{digits}g} / {np.percentile(ok, 90) * scale:.{digits}g}"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--trials", type=int, default=50)
    ap.add_argument("--views", type=int, default=10)
    ap.add_argument("--points", type=int, default=200)
    ap.add_argument("--sigmas", type=float, nargs="+", default=[0.0, 0.5, 1.0, 2.0])
    ap.add_argument("--out", type=pathlib.Path, default=OUT)
    args = ap.parse_args(argv)
    if pycolmap is not None:
        pycolmap.logging.minloglevel = 2
    rows = []
    status_rows = []
    with tempfile.TemporaryDirectory() as work:
        for sigma in args.sigmas:
            m = {k: [] for k in ["sv_f", "sv_pp", "sv_rot", "or_f", "or_pp", "or_rot", "pl_f", "pt_f", "pc_f"]}
            times = {k: 0.0 for k in ["sv", "sv_proj", "sv_up", "or", "pl", "pt", "pc"]}
            status = {}
            for trial in range(args.trials):
                t = make_trial(1000 * int(10 * sigma) + trial, args.views, args.points, sigma)
                f = t["A"][0, 0]
                pp = t["A"][:2, 2]
                rec, res, t_proj, t_up = run_stratview(t)
                times["sv"] += t_proj + t_up
                times["sv_proj"] += t_proj
                times["sv_up"] += t_up
                status[res.status] = status.get(res.status, 0) + 1
                if res.status in ("ok", "near-critical"):
                    m["sv_f"].append(focal_err(res.A[0], f))
                    m["sv_pp"].append(np.linalg.norm(res.A[0][:2, 2] - pp))
                    m["sv_rot"].append(rotation_error_deg(rotations(res.cameras), t["R"]))
                else:
                    for k in ("sv_f", "sv_pp", "sv_rot"):
                        m[k].append(np.inf)  # a failure counts as an unbounded error
                t0 = time.perf_counter()
                o = run_oracle(t)
                times["or"] += time.perf_counter() - t0
                m["or_f"].append(focal_err(o.A[0], f))
                m["or_pp"].append(np.linalg.norm(o.A[0][:2, 2] - pp))
                m["or_rot"].append(rotation_error_deg(o.R, t["R"]))
                Fs = pair_fs(rec.cameras)
                if poselib is not None:
                    t0 = time.perf_counter()
                    m["pl_f"].append(abs(run_poselib(Fs) - f) / f)
                    times["pl"] += time.perf_counter() - t0
                if pt is not None:
                    t0 = time.perf_counter()
                    m["pt_f"].append(abs(run_pytheia(Fs) - f) / f)
                    times["pt"] += time.perf_counter() - t0
                if pycolmap is not None:
                    t0 = time.perf_counter()
                    m["pc_f"].append(abs(run_pycolmap(Fs, t, work) - f) / f)
                    times["pc"] += time.perf_counter() - t0
            n = args.trials
            ratio = (np.median([x for x in m["sv_f"] if np.isfinite(x)] or [np.nan]) /
                     max(np.median(m["or_f"]), 1e-300))
            rows.append([f"{sigma:g}", "stratview (ladder + metric BA)", fmt(m["sv_f"], 100),
                         fmt(m["sv_pp"]), fmt(m["sv_rot"]),
                         f"{1e3 * times['sv'] / n:.0f} ({1e3 * times['sv_proj'] / n:.0f} + "
                         f"{1e3 * times['sv_up'] / n:.0f})",
                         f"{ratio:.3g}" if sigma > 0 else "—"])
            rows.append([f"{sigma:g}", "oracle metric BA (from truth)", fmt(m["or_f"], 100),
                         fmt(m["or_pp"]), fmt(m["or_rot"]), f"{1e3 * times['or'] / n:.0f}", "1"])
            for key, name, tk in [("pl_f", "poselib focals_from_fundamental (pp given)", "pl"),
                                  ("pt_f", "pytheia SharedFocalLengthsFromF (pp given)", "pt"),
                                  ("pc_f", "pycolmap.calibrate_view_graph (pp given)", "pc")]:
                if m[key]:
                    r = (np.nanmedian(m[key]) / max(np.median(m["or_f"]), 1e-300)) if sigma > 0 else None
                    rows.append([f"{sigma:g}", name, fmt(m[key], 100), "—", "—",
                                 f"{1e3 * times[tk] / n:.1f}", f"{r:.3g}" if r is not None else "—"])
            status_rows.append(f"σ = {sigma:g}: stratview status counts {status} over {n} trials")
            print(status_rows[-1], file=sys.stderr)
    header = ("| σ (px) | method | focal error % (median / p90) | principal point error px "
              "(median / p90) | rotation error ° (median / p90) | ms / trial (stratview: projective + upgrade) | focal error ÷ oracle |")
    lines = [
        "# Self-calibration benchmark",
        "",
        f"{args.views} views, {args.points} points, {args.trials} trials per noise level, "
        f"{platform.processor() or platform.machine()}, Python {platform.python_version()}, "
        f"stratview {sv.__version__}. Generated by `benchmarks/self_calibration_benchmark.py`.",
        "",
        header,
        "|---|---|---|---|---|---|---|",
    ] + ["| " + " | ".join(r) + " |" for r in rows] + [""] + [f"- {s}" for s in status_rows] + [
        "",
        "Notes: stratview estimates the principal point; the peers are given it (the true one, "
        "the image centre). Failures of stratview count as infinite errors in its columns. "
        "Peer focal lengths are the median over the 45 pairs; they give no rotations. "
        "stratview's time is the projective reconstruction + the upgrade (self-calibration: "
        "projective BA, plane at infinity, calibration, metric BA of the hypotheses, camera-model "
        "ladder, focal 1σ).",
    ]
    text = "\n".join(lines) + "\n"
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(text)
    print(text)


if __name__ == "__main__":
    main()
