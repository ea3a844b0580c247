"""The stratview demo — the main job on an embedded default scene.

``python -m stratview.demo`` (or ``stratview-demo``): renders a textured synthetic scene from 10
cameras with a known K (stratview.render), runs real COLMAP feature extraction and matching on
the images (pycolmap, CPU), reconstructs from the COLMAP database alone with stratview
(projective → affine → metric, no intrinsics given), and compares the recovered K and poses with
the ground truth and with COLMAP's own incremental mapper (started at its default focal guess).
Writes the metric COLMAP model, a top-view figure (PNG) and the table to ``--output``.

``python -m stratview.demo --identities``: the foundation demo (seeded random cameras → F, S,
H∞, the canonical pairs at the three levels, with the error of every identity).
"""

from __future__ import annotations

import argparse

import numpy as np

import stratview as sv


def _rel(a, b) -> float:
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.linalg.norm(a - b) / max(np.linalg.norm(a), np.linalg.norm(b), 1e-300))


def _fmt(m) -> str:
    return np.array2string(np.asarray(m), precision=4, suppress_small=False, max_line_width=110)


def run(seed: int = 2026) -> list[tuple[str, str, float]]:
    rng = sv.Random(seed)
    P1, P2 = rng.camera(), rng.camera()
    X = np.array([rng.point_near_origin() for _ in range(8)])
    x1 = (P1 @ X.T).T
    x2 = (P2 @ X.T).T

    F = sv.fundamental_from_projections(P1, P2)
    e1, e2 = sv.epipoles(F)
    S = sv.epipolar_projection(F)
    H = sv.infinity_homography(P1, P2)
    rows: list[tuple[str, str, float]] = []
    epi = max(abs(b @ F @ a) / (np.linalg.norm(a) * np.linalg.norm(b) * np.linalg.norm(F))
              for a, b in zip(x1, x2))
    rows.append(("F (eq. 13)", "max |x2ᵀ F x1| (normalised)", epi))
    rows.append(("epipoles", "‖F e1‖ + ‖Fᵀ e2‖ (rel.)",
                 float((np.linalg.norm(F @ e1) + np.linalg.norm(F.T @ e2)) / np.linalg.norm(F))))
    rows.append(("S (eq. 11, 24)", "F = [e2]ₓ S, rel. error", _rel(sv.skew(e2) @ S, F)))
    rows.append(("H∞ (eq. 15)", "F = [e2]ₓ H∞ (scale-consistent e2)",
                 _rel(sv.skew(sv.second_epipole(P1, P2)) @ H, F)))
    for level in ("projective", "affine", "euclidean"):
        c = sv.canonical_two_view(P1, P2, level)
        err = max(_rel(c.first @ c.T, P1), _rel(c.second @ c.T, P2))
        n = c.parameters
        rows.append((f"canonical {level}", f"P = 𝓘𝒯 exactly ({n.invariant}+{n.transform}={n.total})",
                     err))
    f = sv.factorize_stratified(P1, P2)
    rows.append(("eq. (50)", "𝒯 = λ 𝒯_P 𝒯_A D Λ", _rel(f.product(), sv.canonical_projective(P1, P2).T)))
    Xt = sv.triangulate([P1, P2], np.array([x1[0], x2[0]]))
    rows.append(("triangulation", "DLT vs truth (up to scale)", sv.relative_error_up_to_scale(Xt, X[0])))

    d1 = sv.decompose_camera(P1)
    print("stratview demo — seeded random scene (seed %d)\n" % seed)
    print("Camera 1 intrinsics A (seed 000 eq. 6):\n" + _fmt(d1.A))
    print("Kruppa matrix K = A Aᵀ (eq. 7) → A round trip error: %.2e"
          % _rel(sv.intrinsics_from_kruppa(sv.kruppa_from_intrinsics(d1.A)), d1.A))
    print("Camera class (seed 001 §2): %s\n" % sv.classify_camera(P1))
    print("Fundamental matrix F (x2ᵀ F x1 = 0):\n" + _fmt(F / np.linalg.norm(F)))
    print("Epipolar projection S:\n" + _fmt(S / np.linalg.norm(S)))
    print("Infinity homography H∞:\n" + _fmt(H / np.linalg.norm(H)) + "\n")
    w = max(len(r[0]) for r in rows)
    v = max(len(r[1]) for r in rows)
    print(f"{'quantity':<{w}}  {'identity checked':<{v}}  error")
    print("-" * (w + v + 14))
    for name, what, err in rows:
        print(f"{name:<{w}}  {what:<{v}}  {err:.2e}")
    return rows


def _umeyama(src, dst):
    """Similarity (s, R, t) minimising Σ‖dst − (s R src + t)‖² (Umeyama 1991)."""
    mu_s, mu_d = src.mean(0), dst.mean(0)
    a, b = src - mu_s, dst - mu_d
    U, D, Vt = np.linalg.svd(b.T @ a / len(src))
    S = np.eye(3)
    if np.linalg.det(U) * np.linalg.det(Vt) < 0:
        S[2, 2] = -1
    R = U @ S @ Vt
    s = np.trace(np.diag(D) @ S) / (a ** 2).sum(1).mean()
    return s, R, mu_d - s * R @ mu_s


def _pose_errors(names, Ks, Rs, Cs, truth):
    by = {im["name"]: im for im in truth["images"]}
    tK = [np.array(by[n]["K"]) for n in names]
    tR = [np.array(by[n]["R"]) for n in names]
    tC = [-np.array(by[n]["R"]).T @ np.array(by[n]["t"]) for n in names]
    f_err = [abs(K[0, 0] - T[0, 0]) / T[0, 0] for K, T in zip(Ks, tK)]
    pp_err = [np.linalg.norm(K[:2, 2] - T[:2, 2]) for K, T in zip(Ks, tK)]
    rot = []
    for i in range(1, len(names)):
        D = (Rs[i] @ Rs[0].T) @ (tR[i] @ tR[0].T).T
        rot.append(np.degrees(np.arccos(np.clip((np.trace(D) - 1) / 2, -1, 1))))
    s, R, t = _umeyama(np.array(Cs), np.array(tC))
    pos = [np.linalg.norm(s * R @ c + t - tc) for c, tc in zip(Cs, tC)]
    return dict(f=max(f_err), pp=max(pp_err), rot=max(rot) if rot else 0.0, pos=max(pos),
                align=(s, R, t), truth_centres=np.array(tC))


def _model_cameras(model):
    cams = {c.camera_id: c for c in model.cameras}
    names, Ks, Rs, Cs = [], [], [], []
    for im in model.images:
        c = cams[im.camera_id]
        p = list(c.params)
        f = p[0]
        if c.model_name in ("SIMPLE_PINHOLE", "SIMPLE_RADIAL", "RADIAL"):
            K = np.array([[f, 0, p[1]], [0, f, p[2]], [0, 0, 1.0]])
        else:
            K = np.array([[p[0], 0, p[2]], [0, p[1], p[3]], [0, 0, 1.0]])
        R = im.rotation()
        names.append(im.name)
        Ks.append(K)
        Rs.append(R)
        Cs.append(-R.T @ np.asarray(im.tvec))
    return names, Ks, Rs, Cs


def _figure(path, ours, err, truth_points=None, size=800):
    """Top view (x–y): true cameras (green), ours aligned by a similarity (red), our points."""
    from PIL import Image, ImageDraw

    names, Ks, Rs, Cs, X = ours
    s, R, t = err["align"]
    C = np.array([s * R @ c + t for c in Cs])
    P = (s * (R @ X.T)).T + t if len(X) else np.zeros((0, 3))
    T = err["truth_centres"]
    allp = np.vstack([C, T] + ([np.percentile(P, [2, 98], axis=0)] if len(P) else []))
    lo, hi = allp[:, :2].min(0) - 1.0, allp[:, :2].max(0) + 1.0
    scale = (size - 40) / max(hi - lo)

    def px(q):
        return (20 + (q[0] - lo[0]) * scale, size - 20 - (q[1] - lo[1]) * scale)

    img = Image.new("RGB", (size, size), "white")
    d = ImageDraw.Draw(img)
    for q in P[:: max(1, len(P) // 4000)]:
        x, y = px(q)
        if 0 <= x < size and 0 <= y < size:
            d.ellipse((x - 1, y - 1, x + 1, y + 1), fill=(90, 120, 200))
    for c, c_true, Rm in zip(C, T, Rs):
        axis = R @ (Rm.T @ np.array([0, 0, 1.0]))
        for cc, col in ((c_true, (0, 150, 0)), (c, (220, 0, 0))):
            x, y = px(cc)
            d.ellipse((x - 5, y - 5, x + 5, y + 5), outline=col, width=2)
        x, y = px(c)
        x2, y2 = px(c + 0.6 * axis)
        d.line((x, y, x2, y2), fill=(220, 0, 0), width=2)
    d.text((10, 5), "top view: true cameras (green), stratview (red, aligned by a similarity), points (blue)",
           fill=(0, 0, 0))
    img.save(path)


def run_pipeline(output, n=10, seed=1, compare_colmap=True):
    import json
    import pathlib
    import time

    import pycolmap

    import stratview.colmap as svc
    import stratview.render as render

    out = pathlib.Path(output)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.time()
    print(f"[demo] rendering {n} views of a textured scene (known K) into {out / 'images'}")
    truth = render.render_dataset(out, "general", n, seed=seed)
    t1 = time.time()
    db = out / "database.db"
    if db.exists():
        db.unlink()
    print("[demo] COLMAP (pycolmap, CPU): SIFT extraction and exhaustive matching")
    svc.build_database(db, out / "images", camera_model="SIMPLE_PINHOLE")  # the same on every run
    t2 = time.time()
    print("[demo] stratview reconstruct from the database alone (no intrinsics)")
    r = svc.reconstruct(db)
    t3 = time.time()
    print(r.ladder.report())
    if r.status not in ("ok", "near-critical"):
        print(f"[demo] stratview failed: {r.status}: {r.ladder.reason}")
        return 1
    svc.write_model(r.model, out / "stratview_model")
    ours = _model_cameras(r.model)
    ours_err = _pose_errors(*ours, truth)
    rows = [("stratview (from the database alone)", ours, ours_err, t3 - t2)]
    if compare_colmap:
        print("[demo] COLMAP incremental mapper (its default focal guess), for comparison")
        mp = out / "colmap_mapper"
        mp.mkdir(exist_ok=True)
        t4 = time.time()
        recs = pycolmap.incremental_mapping(str(db), str(out / "images"), str(mp))
        t5 = time.time()
        if recs:
            best = max(recs.values(), key=lambda x: x.num_reg_images())
            cm = svc.from_pycolmap(best)
            cams = _model_cameras(cm)
            rows.append((f"COLMAP incremental mapper ({best.num_reg_images()} views)", cams,
                         _pose_errors(*cams, truth), t5 - t4))
    X = np.array([p.xyz for p in r.model.points3D])
    _figure(out / "top_view.png", ours + (X,), ours_err)
    f_true = truth["images"][0]["K"][0][0]
    lines = ["| method | f (true %.1f) | max focal error %% | max principal point error px | "
             "max rotation error ° | max centre error (after similarity) | time s |" % f_true,
             "|---|---|---|---|---|---|---|"]
    for name, cams, e, dt in rows:
        lines.append(f"| {name} | {cams[1][0][0, 0]:.2f} | {100 * e['f']:.3f} | {e['pp']:.2f} | "
                     f"{e['rot']:.3f} | {e['pos']:.4f} | {dt:.1f} |")
    table = "\n".join(lines)
    print("\n" + table)
    print(f"\nrendering {t1 - t0:.1f} s, COLMAP features+matching {t2 - t1:.1f} s; "
          f"{r.num_tracks} tracks, projective RMS {r.projective.rms:.3f} px, metric RMS {r.ladder.metric_rms:.3f} px")
    (out / "results.md").write_text(table + "\n")
    print(f"[demo] wrote {out / 'stratview_model'}, {out / 'top_view.png'}, {out / 'results.md'}")
    return 0


def quiet_colmap() -> None:
    """Silences pycolmap's glog INFO/WARNING lines (errors still print); stratview's own progress
    lines are unaffected."""
    try:
        import pycolmap
    except ImportError:
        return
    pycolmap.logging.minloglevel = 2


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--identities", action="store_true",
                        help="run the foundation demo (identities of the theory) instead")
    parser.add_argument("--seed", type=int, default=None)
    parser.add_argument("--output", default="stratview_demo", help="output folder")
    parser.add_argument("--views", type=int, default=10)
    parser.add_argument("--no-colmap-mapper", action="store_true", help="skip COLMAP's mapper")
    parser.add_argument("--verbose", action="store_true", help="keep COLMAP's own (glog) log lines")
    args = parser.parse_args(argv)
    if not args.verbose:
        quiet_colmap()
    if not args.identities:
        return run_pipeline(args.output, args.views, 1 if args.seed is None else args.seed,
                            not args.no_colmap_mapper)
    rows = run(2026 if args.seed is None else args.seed)
    worst = max(r[2] for r in rows)
    print("\nworst identity error: %.2e (%s)" % (worst, "OK" if worst < 1e-9 else "FAILED"))
    return 0 if worst < 1e-9 else 1


if __name__ == "__main__":
    raise SystemExit(main())
