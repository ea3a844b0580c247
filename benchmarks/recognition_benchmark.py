"""Recognition benchmark (issue 7): recall@1, false alarms, throughput and memory on a generated
test set of planar models and of 3D structures; the VGG structures recognised from their images;
a scale run (10⁶ codes; 10⁷ with --large); and the index against a brute-force pose-based
recogniser as the number of models λ grows.

    .venv/bin/python benchmarks/recognition_benchmark.py [--large] [--only plane,images,space,vgg,sacre,scale,brute]
        [--out benchmarks/results/recognition.md]

Models: random dot patterns (40–60 points in a 640 × 480 frame). Queries: a model seen under a
random transformation of the index's level (perspective for projective), σ px noise, 20 %
clutter, 20 % occlusion; absent-model queries are clutter only. Single core throughout.
"""

import argparse
import itertools
import os
import pathlib
import tempfile
import time

import numpy as np

import stratview as sv


def pattern(g):
    return g.uniform(0, 1, (int(g.integers(40, 61)), 2)) * [640, 480]


def transform(g, level):
    th, s = g.uniform(-0.6, 0.6), g.uniform(0.7, 1.3)
    H = np.array([[s * np.cos(th), -s * np.sin(th), g.uniform(-60, 60)],
                  [s * np.sin(th), s * np.cos(th), g.uniform(-60, 60)], [0, 0, 1]])
    if level in ("affine", "projective"):
        H[:2, :2] = H[:2, :2] @ np.array([[1, g.uniform(-0.3, 0.3)], [0, g.uniform(0.8, 1.2)]])
    if level == "projective":
        H = np.array([[1, 0, 0], [0, 1, 0], [g.uniform(-4e-4, 4e-4), g.uniform(-4e-4, 4e-4), 1]]) @ H
    return H


def view(g, model, H, sigma, clutter=0.2, occlusion=0.2):
    keep = g.uniform(size=len(model)) >= occlusion
    y = (H @ np.c_[model[keep], np.ones(keep.sum())].T).T
    q = y[:, :2] / y[:, 2:] + g.normal(0, sigma, (keep.sum(), 2))
    lo, hi = q.min(0), q.max(0)
    return g.permutation(np.vstack([q, g.uniform(lo, hi, (int(clutter * len(model)), 2))]))


def recognition_table(rows, g):
    out = ["## Recognition (120 planar models, 20 % clutter, 20 % occlusion, 60 present + 60 absent queries per cell)\n",
           "Projective level: codes `local affine` (the default: affine codes of the groups, tolerances widened by "
           "the view's deviation from an affinity) or `projective` (the groups' projective invariants).\n",
           "| level | codes | points per group | σ px | structure | codes stored | memory MB | recall@1 | "
           "false alarms (absent) | wrong accepted (present) | queries/s |",
           "|---|---|---|---|---|---|---|---|---|---|---|"]
    models = [pattern(g) for _ in range(120)]
    for level, group, local in (("affine", 5, False), ("similarity", 5, False), ("projective", 6, True),
                                ("projective", 5, True), ("projective", 6, False), ("projective", 5, False)):
        for structure in ("kdtree", "hash"):
            for sigma in (0.5, 1.0, 2.0):
                if structure == "hash" and (sigma != 0.5 or (level == "projective" and not local)):
                    continue
                if level == "projective" and not local and group == 5 and sigma != 0.5:
                    continue  # ≈ 0.2 queries/s and recall ≈ 0: not informative
                idx = sv.InvariantIndex(level=level, sigma=sigma, structure=structure, group=group, local_affine=local)
                for i, m in enumerate(models):
                    idx.add_model(f"m{i}", points=m)
                idx.build()
                hit = wrong = fa = 0
                t0 = time.perf_counter()
                for _ in range(60):
                    k = int(g.integers(len(models)))
                    res = idx.query(points=view(g, models[k], transform(g, level), sigma))
                    acc = [r for r in res if r.accepted]
                    hit += bool(acc) and acc[0].name == f"m{k}"
                    wrong += any(r.name != f"m{k}" for r in acc)
                for _ in range(60):
                    res = idx.query(points=pattern(g))
                    fa += any(r.accepted for r in res)
                dt = time.perf_counter() - t0
                codes = "—" if level != "projective" else "local affine" if local else "projective"
                out.append(f"| {level} | {codes} | {group} | {sigma} | {structure} | {idx.num_codes} | "
                           f"{idx.memory_bytes / 1e6:.1f} | "
                           f"{hit / 60:.2f} | {fa / 60:.2f} | {wrong / 60:.2f} | {120 / dt:.1f} |")
                print(out[-1], flush=True)
    return out


def small_objects_table(g, n_models=30, n_present=100, n_absent=1000, accept_log_lrs=(None, 20.0)):
    """Issue 21: small objects. 25-point models spread over E × E pixels (E = 100: a small object in
    a photo; 1000: the same at ten times the size), each queried by a view of the level (a
    perspective one for projective) with σ 0.5 px, 20 of its 25 points and 8 clutter points (≈ 30 %)
    in their bounding box; absent queries are such views of models not in the index."""
    out = [f"## Small objects ({n_models} models of 25 points over E × E px; views with σ 0.5 px, 20 % "
           f"occlusion, 8 clutter points; {n_present} present + {n_absent} absent-model queries per cell)\n",
           "Absent-model queries show a model of the same kind that is not in the index; a false acceptance is any "
           "accepted match for one. `accept_log_lr` default: the library's.\n",
           "| level | codes | E px | accept_log_lr | rank 1 | rank 1 and accepted | false acceptances (absent) | "
           "absent max score (p99 / max) | present score p10 | queries/s |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    default = sv.query_options().accept_log_lr
    for level, local in (("affine", False), ("projective", True), ("projective", False)):
        for E in (100.0, 1000.0):
            models = [g.uniform(0, E, (25, 2)) for _ in range(n_models + n_absent)]
            idx = sv.InvariantIndex(level=level, sigma=0.5, local_affine=local)
            for i, m in enumerate(models[:n_models]):
                idx.add_model(f"m{i}", points=m)
            idx.build()

            def small_view(m):
                th, sc = g.uniform(-0.5, 0.5), g.uniform(0.8, 1.2)
                H = np.array([[sc * np.cos(th), -sc * np.sin(th) + 0.2, 0], [sc * np.sin(th), sc * np.cos(th), 0],
                              [0, 0, 1]])
                if level == "projective":  # w varies by up to ±30 % over the object
                    H = np.array([[1, 0, 0], [0, 1, 0], [g.uniform(-0.3, 0.3) / E, g.uniform(-0.3, 0.3) / E, 1]]) @ H
                keep = g.permutation(25)[:20]
                y = (H @ np.c_[m[keep], np.ones(20)].T).T
                q = y[:, :2] / y[:, 2:] + g.normal(0, 0.5, (20, 2))
                lo, hi = q.min(0), q.max(0)
                return g.permutation(np.vstack([q, g.uniform(lo, hi, (8, 2))]))

            present = [(k, small_view(models[k])) for k in (int(g.integers(n_models)) for _ in range(n_present))]
            absent = [small_view(models[n_models + k]) for k in range(n_absent)]
            codes = "—" if level != "projective" else "local affine" if local else "projective"
            for a in (accept_log_lrs if local or level != "projective" else accept_log_lrs[:1]):
                opts = {} if a is None else {"accept_log_lr": a}
                t0 = time.perf_counter()
                r1 = acc = fa = 0
                scores, worst = [], []
                for k, q in present:
                    res = idx.query(points=q, **opts)
                    top = bool(res) and res[0].name == f"m{k}"
                    r1 += top
                    acc += top and res[0].accepted
                    scores.append(next((r.score for r in res if r.name == f"m{k}"), 0.0))
                for q in absent:
                    res = idx.query(points=q, **opts)
                    fa += any(r.accepted for r in res)
                    worst.append(max([r.score for r in res] + [0.0]))
                dt = time.perf_counter() - t0
                out.append(f"| {level} | {codes} | {E:g} | {default if a is None else a:g}{' (default)' if a is None else ''} | "
                           f"{r1}/{n_present} | {acc}/{n_present} | {fa}/{n_absent} | "
                           f"{np.percentile(worst, 99):.1f} / {max(worst):.1f} | {np.percentile(scores, 10):.1f} | "
                           f"{(n_present + n_absent) / dt:.1f} |")
                print(out[-1], flush=True)
    return out


def images_table(g, n_models=100, n_queries=40):
    """Planar models from images: patterns of 8 polygons and 5 ellipses (render.random_shapes),
    indexed by their detected features; queries: perspective views rendered by render.py (the
    renderer of the COLMAP pipeline) with 3 clutter shapes added to the pattern, a grey occluder
    over ≈ 15 % of it and Gaussian pixel noise; absent queries show patterns not in the index."""
    from stratview import render

    out = ["## Planar models from images (rendered views; features detected by stratview::vision)\n",
           f"{n_models} models (8 polygons + 5 ellipses each, 640 × 480 images); {n_queries} present + {n_queries} "
           "absent queries: render.py views (f = 900 px, 9–12 units from a 6.4 × 4.8 pattern, up to 0.5 rad off its "
           "normal, random roll), 3 clutter shapes, a grey occluder covering ≈ 15 % of the pattern, N(0, 4²) grey-level "
           "pixel noise. Point error: median distance from the model's features mapped by the true homography to the "
           "nearest detected query feature. Pose error: median over the model's polygon vertices of |T x − H x| for "
           "the accepted match (T the reported homography).\n",
           "| level | codes | points per group | image features | model points (mean) | recall@1 | "
           "false alarms (absent) | wrong accepted | median pose error px | queries/s |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    patterns = [render.random_shapes(g) for _ in range(n_models)]
    textures = [render.shape_image(*p) for p in patterns]
    views = []  # (image, model index or None, H, vertices)
    t0 = time.perf_counter()
    for q in range(2 * n_queries):
        present = q < n_queries
        if present:
            k = int(g.integers(n_models))
            polys, ellipses = patterns[k]
        else:
            k = None
            polys, ellipses = render.random_shapes(g)
        # Clutter: three more shapes in free places of the pattern.
        extra_p, extra_e = render.random_shapes(g, 2, 1, min_gap=0)
        centres = np.array([P.mean(0) for P in polys] + [c for c, *_ in ellipses])
        keep_p = [P for P in extra_p if np.min(np.linalg.norm(centres - P.mean(0), axis=1)) > 70]
        keep_e = [e for e in extra_e if np.min(np.linalg.norm(centres - e[0], axis=1)) > 70]
        tex = render.shape_image(list(polys) + keep_p, list(ellipses) + keep_e)
        # Occluder: a grey rectangle over ≈ 15 % of the pattern.
        h, w = tex.shape
        ow, oh = int(w * g.uniform(0.3, 0.5)), int(h * g.uniform(0.3, 0.45))
        ox, oy = int(g.integers(0, w - ow)), int(g.integers(0, h - oh))
        tex = tex.copy()
        tex[oy:oy + oh, ox:ox + ow] = 160
        K, R, t = render.plane_view(g, tilt=0.5)
        H = render.plane_homography(K, R, t, tex.shape)
        img = render.render(render.plane_scene(tex), K, R, t, 640, 480, supersample=3).mean(axis=2)
        img = np.clip(img + g.normal(0, 4, img.shape), 0, 255).astype(np.uint8)
        views.append((img, k, H, np.vstack(polys)))
    print(f"rendered {len(views)} query views in {time.perf_counter() - t0:.0f} s", flush=True)
    for level, features, group, local in (("affine", "all", 5, False), ("affine", "corners", 5, False),
                                          ("similarity", "all", 5, False), ("projective", "all", 6, True),
                                          ("projective", "all", 5, True), ("projective", "all", 6, False),
                                          ("projective", "all", 5, False), ("projective", "regions", 6, True),
                                          ("affine", "regions", 5, False)):
        idx = sv.InvariantIndex(level=level, sigma=1.0, group=group, local_affine=local)
        npts = []
        for i, tex in enumerate(textures):
            pts = sv.image_feature_points(tex, level, features)
            npts.append(len(pts))
            idx.add_model(f"p{i}", points=pts)
        idx.build()
        hit = wrong = fa = 0
        pose = []
        t0 = time.perf_counter()
        for img, k, H, vertices in views:
            res = idx.query(image=img, image_features=features)
            acc = [r for r in res if r.accepted]
            if k is None:
                fa += bool(acc)
                continue
            ok = bool(acc) and acc[0].name == f"p{k}"
            hit += ok
            wrong += any(r.name != f"p{k}" for r in acc)
            if ok:
                a = np.c_[vertices, np.ones(len(vertices))] @ acc[0].transform.T
                b = np.c_[vertices, np.ones(len(vertices))] @ H.T
                pose.append(np.median(np.linalg.norm(a[:, :2] / a[:, 2:] - b[:, :2] / b[:, 2:], axis=1)))
        dt = time.perf_counter() - t0
        codes = "—" if level != "projective" else "local affine" if local else "projective"
        out.append(f"| {level} | {codes} | {group} | {features} | {np.mean(npts):.0f} | {hit / n_queries:.2f} | {fa / n_queries:.2f} | "
                   f"{wrong / n_queries:.2f} | {np.median(pose) if pose else float('nan'):.2f} | {len(views) / dt:.1f} |")
        print(out[-1], flush=True)
    # Detection accuracy of the query features (all features, affine level).
    errs = []
    for img, k, H, _ in views[:n_queries]:
        mp = sv.image_feature_points(textures[k], "affine")
        qp = sv.image_feature_points(img, "affine")
        y = np.c_[mp, np.ones(len(mp))] @ H.T
        y = y[:, :2] / y[:, 2:]
        d = np.linalg.norm(y[:, None] - qp[None], axis=2).min(axis=1)
        errs.append(np.median(d))
    out.append(f"\nPoint error of the detected query features (affine, all kinds): median {np.median(errs):.2f} px over the "
               f"{n_queries} present views (per view: median over the model's features; occluded features count with "
               "their distance to the nearest detection).\n")
    return out


def opencv_doc_data():
    """The opencv-doc example images (graf1/graf3 with their homography, leuvenA/B): the installed
    package's folder, else the package fetched with `apt-get download` into ~/.cache/stratview and
    unpacked there (DATA.md); None if neither works."""
    import shutil
    import subprocess

    for d in (pathlib.Path("/usr/share/doc/opencv-doc/examples/data"),
              pathlib.Path.home() / ".cache/stratview/opencv-doc/usr/share/doc/opencv-doc/examples/data"):
        if (d / "graf1.png").is_file():
            return d
    cache = pathlib.Path.home() / ".cache/stratview/opencv-doc"
    cache.mkdir(parents=True, exist_ok=True)
    try:
        subprocess.run(["apt-get", "download", "opencv-doc"], cwd=cache, check=True, capture_output=True)
        deb = next(cache.glob("opencv-doc_*.deb"))
        subprocess.run(["dpkg-deb", "-x", str(deb), str(cache)], check=True, capture_output=True)
        deb.unlink()
    except (OSError, subprocess.CalledProcessError, StopIteration):
        shutil.rmtree(cache, ignore_errors=True)
        return None
    d = cache / "usr/share/doc/opencv-doc/examples/data"
    return d if (d / "graf1.png").is_file() else None


def real_planar_table(g, n_distractors=6):
    """Issue 21: real planar recognition from images. Models: graf1, leuvenA and Merton College I
    image 001 (their features, `image=`), with photos of Sacre Coeur as distractors; queries: the
    other views (graf3, leuvenB, Merton 002 and 003). Homography error: graf only (the dataset's
    H1to3p): median over the model's feature points inside the query of |T x − H x|. Repeatability:
    the share of the model's features that the true homography puts within 2 px of a query feature."""
    d = opencv_doc_data()
    root = pathlib.Path(os.environ.get("STRATVIEW_SHARED_DATA", pathlib.Path(__file__).resolve().parents[2] / "shared" / "data"))
    merton = root / "vgg/Merton-College-I/images"
    if d is None or not merton.is_dir():
        return ["## Real planar images\n", "_not run: opencv-doc images or the VGG Merton images unavailable_\n"]
    H13 = np.array([[7.6285898e-01, -2.9922929e-01, 2.2567123e+02], [3.3443473e-01, 1.0143901e+00, -7.6999973e+01],
                    [3.4663091e-04, -1.4364524e-05, 1.0]])  # H1to3p.xml
    models = {"graf1": d / "graf1.png", "leuvenA": d / "leuvenA.jpg", "merton-001": sorted(merton.glob("*"))[0]}
    queries = [("graf1", d / "graf3.png", H13), ("leuvenA", d / "leuvenB.jpg", None),
               ("merton-001", sorted(merton.glob("*"))[1], None), ("merton-001", sorted(merton.glob("*"))[2], None)]
    distractors = sorted((root / "sacre_coeur/images").glob("*.jpg"))[:n_distractors]
    out = ["## Real planar images (opencv-doc pairs, VGG Merton College I)\n",
           f"Models: graf1, leuvenA, Merton I image {models['merton-001'].name} and {len(distractors)} Sacre Coeur photos "
           "(distractors), each indexed by its detected features (`all`: corners ≤ 300, segment crossings, ellipse "
           "centres at the affine and similarity levels; `regions`: MSER centres); queries: the other views. Repeatability (graf): the share of graf1's features the true homography puts within 2 px of a "
           "graf3 feature.\n",
           "| image features | level | σ px | query | true model | rank | score | accepted | inliers | best other (score) | "
           "homography error px | s/query |", "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    reps = []
    for features, level, sigma in (("all", "projective", 1.0), ("all", "affine", 1.0), ("all", "similarity", 1.0),
                                   ("regions", "projective", 1.0), ("regions", "projective", 0.5),
                                   ("regions", "affine", 0.5), ("regions", "similarity", 0.5)):
        a = sv.image_feature_points(str(d / "graf1.png"), level, features)
        b = sv.image_feature_points(str(d / "graf3.png"), level, features)
        y = np.c_[a, np.ones(len(a))] @ H13.T
        y = y[:, :2] / y[:, 2:]
        inside = (y[:, 0] >= 0) & (y[:, 0] < 800) & (y[:, 1] >= 0) & (y[:, 1] < 640)
        if level == "projective":
            reps.append((features, sigma, np.mean(np.linalg.norm(y[inside][:, None] - b[None], axis=2).min(1) < 2),
                         inside.sum()))
        idx = sv.InvariantIndex(level=level, sigma=sigma)
        for name, path in models.items():
            idx.add_model(name, image=str(path), image_features=features)
        for path in distractors:
            idx.add_model(path.stem, image=str(path), image_features=features)
        idx.build()
        for true, path, H in queries:
            t0 = time.perf_counter()
            res = idx.query(image=str(path), image_features=features)
            dt = time.perf_counter() - t0
            names = [r.name for r in res]
            rank = names.index(true) + 1 if true in names else None
            r = res[rank - 1] if rank else None
            other = next((x for x in res if x.name != true), None)
            err = "—"
            if r is not None and r.accepted and H is not None:
                z = np.c_[a[inside], np.ones(inside.sum())] @ r.transform.T
                err = f"{np.median(np.linalg.norm(z[:, :2] / z[:, 2:] - y[inside], axis=1)):.1f}"
            out.append(f"| {features} | {level} | {sigma:g} | {path.name} | {true} | {rank or '—'} | {f'{r.score:.1f}' if r else '—'} | "
                       f"{r.accepted if r else '—'} | {r.inliers if r else '—'} | "
                       f"{f'{other.name} ({other.score:.1f})' if other else '—'} | {err} | {dt:.1f} |")
            print(out[-1], flush=True)
    out.append("\nRepeatability of the detected features, graf1 → graf3 (within 2 px of a graf3 feature): " +
               "; ".join(f"{f} {r:.2f} of {n} graf1 features inside graf3" for f, s, r, n in reps if s == 1.0) + ".\n")
    return out


def structure(g):
    return g.uniform(-1, 1, (int(g.integers(40, 61)), 3)) * g.uniform(0.5, 1.0, 3)


def look_at(K, c):
    z = -c / np.linalg.norm(c)
    x = np.cross([0, 1, 0], z)
    x /= np.linalg.norm(x)
    R = np.array([x, np.cross(z, x), z])
    return K @ np.hstack([R, (-R @ c)[:, None]])


def space_query(g, model, level, sigma, clutter=0.2, occlusion=0.2):
    """Two views (f = 1000 px, 6 m away, 2–3.5 m baseline) of the structure with occlusion and
    clutter points around it; projective: the matched image points only (views=); affine /
    similarity: the triangulated reconstruction moved by a random map of the level, with its cameras."""
    keep = g.uniform(size=len(model)) >= occlusion
    lo, hi = model.min(0), model.max(0)
    X = np.vstack([model[keep], g.uniform(lo - 0.2, hi + 0.2, (int(clutter * len(model)), 3))])
    K = np.array([[1000, 0, 320], [0, 1000, 240], [0, 0, 1.0]])
    cams = [look_at(K, np.array([g.uniform(-1, 1), g.uniform(-0.5, 0.5), -6.0])),
            look_at(K, np.array([g.uniform(2, 3.5), g.uniform(-0.5, 0.5), -5.5]))]
    obs = []
    for P in cams:
        y = np.c_[X, np.ones(len(X))] @ P.T
        obs.append(y[:, :2] / y[:, 2:] + g.normal(0, sigma, (len(X), 2)))
    if level == "projective":
        return dict(views=(obs[0], obs[1]))
    Xr = np.array([sv.triangulate(cams, [np.r_[u, 1], np.r_[v, 1]], refine=True) for u, v in zip(*obs)]).reshape(-1, 4)
    T = np.eye(4)
    T[:3, :3] = g.normal(size=(3, 3)) if level == "affine" else g.uniform(0.2, 5) * np.linalg.qr(g.normal(size=(3, 3)))[0]
    T[:3, 3] = g.normal(size=3)
    Ti = np.linalg.inv(T)
    return dict(points=Xr @ T.T, cameras=[P @ Ti for P in cams], observations=obs)


def space_table(g):
    n_models, n_q = 24, 20
    out = [f"\n## Space models ({n_models} 3D point structures of 40–60 points; two-view queries, 20 % clutter, "
           f"20 % occlusion, {n_q} present + {n_q} absent queries per cell)\n",
           "Projective: only the matched image points of the two views are given (F by the normalised eight-point "
           "algorithm, P1 = [I | 0]); affine / similarity: the reconstruction known up to a random map of the level, "
           "with its cameras. Absent queries show a structure that is not in the index.\n",
           "Projective codes: local affine (the default: the models' affine codes, the query's in the frame that "
           "sends its first camera's principal plane to infinity) or the projective six-point codes "
           "(`local_affine=False`).\n",
           "| level | codes | σ px | codes stored | memory MB | recall@1 | false alarms (absent) | wrong accepted (present) | queries/s |",
           "|---|---|---|---|---|---|---|---|---|"]
    models = [structure(g) for _ in range(n_models)]
    for level, local in (("similarity", None), ("affine", None), ("projective", True), ("projective", False)):
        idx = None
        for sigma in (0.05, 0.5, 1.0):
            idx = sv.InvariantIndex(kind="space", level=level, sigma=sigma, local_affine=local)
            for i, m in enumerate(models):
                idx.add_model(f"s{i}", points=m)
            idx.build()
            hit = wrong = fa = 0
            t0 = time.perf_counter()
            for _ in range(n_q):
                k = int(g.integers(n_models))
                res = idx.query(**space_query(g, models[k], level, sigma))
                acc = [r for r in res if r.accepted]
                hit += bool(acc) and acc[0].name == f"s{k}"
                wrong += any(r.name != f"s{k}" for r in acc)
            for _ in range(n_q):
                res = idx.query(**space_query(g, structure(g), level, sigma))
                fa += any(r.accepted for r in res)
            dt = time.perf_counter() - t0
            codes = "—" if local is None else "local affine" if local else "projective"
            out.append(f"| {level} | {codes} | {sigma} | {idx.num_codes} | {idx.memory_bytes / 1e6:.1f} | {hit / n_q:.2f} | "
                       f"{fa / n_q:.2f} | {wrong / n_q:.2f} | {2 * n_q / dt:.2f} |")
            print(out[-1], flush=True)
    return out


def load_vgg(names):
    """The named VGG sets from STRATVIEW_SHARED_DATA (default ../shared/data), or None."""
    root = pathlib.Path(os.environ.get("STRATVIEW_SHARED_DATA", pathlib.Path(__file__).resolve().parents[2] / "shared" / "data")) / "vgg"
    if not root.is_dir():
        return None
    return {n: sv.load_vgg_dataset(str(root / n)) for n in names}


def vgg_matches(d, a, b):
    """The corners of views a and b matched by the VGG point tracks: (x1, x2), each (N, 2)."""
    both = [p for p, t in enumerate(d.tracks) if t[a] >= 0 and t[b] >= 0]
    return (np.array([d.corners[a][d.tracks[p][a]] for p in both]), np.array([d.corners[b][d.tracks[p][b]] for p in both]))


VGG_NAMES = ["Merton-College-I", "Merton-College-II", "Corridor"]


def vgg_point_index(ds, g, level, sigma):
    """A space index of the VGG p3d structures plus 20 random distractor structures of the same
    extent (half as many points each)."""
    idx = sv.InvariantIndex(kind="space", level=level, sigma=sigma)
    for n, d in ds.items():
        idx.add_model(n, points=d.points)
    for k in range(20):
        d = ds[VGG_NAMES[k % 3]]
        idx.add_model(f"distractor{k}", points=d.points.mean(0) + d.points.std(0) * g.uniform(-1.7, 1.7, (len(d.points) // 2, 3)))
    idx.build()
    return idx


def vgg_lines_table(g):
    """The VGG 3D line sets (l3d) as space models through their junctions (space_feature_points);
    queries: the segments of two views matched by the VGG line tracks, triangulated with the VGG
    cameras (triangulate_segment) — alone, or with the two-view points."""
    names = VGG_NAMES
    ds = load_vgg(names)
    if ds is None:
        return ["\n## VGG lines: skipped (the shared VGG data was not found)"]
    out = ["\n## Real data: VGG 3D lines (l3d) through their junctions\n",
           "Models: junctions of the l3d segments (`space_feature_points`: a segment's line with its 6 nearest that "
           "meet it within 10 % of the shorter length), alone or with the p3d points, plus 6 distractors (random "
           "axis-aligned segments, and points, of the same extent). Queries: views (a, b)'s segments matched by the VGG "
           "line tracks, triangulated with the VGG cameras; with the points: also the corner matches. Similarity, "
           "σ = 1 px. Query→model junction distance: median over the query's junctions of the distance to the nearest "
           "model junction (in VGG units; p3d neighbour spacing ≈ 0.2–0.35).\n",
           "| features | structure | views | model junctions | query junctions | query→model junction distance | rank | "
           "score | accepted | inliers |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    for mode in ("lines", "points+lines"):
        idx = sv.InvariantIndex(kind="space", level="similarity", sigma=1.0)
        junctions = {}
        for n, d in ds.items():
            junctions[n] = sv.space_feature_points(lines=d.segments3d)
            if mode == "lines":
                idx.add_model(n, lines=d.segments3d)
            else:
                idx.add_model(n, points=d.points, lines=d.segments3d)
        for k in range(6):
            d = ds[names[k % 3]]
            flat = d.segments3d.reshape(-1, 3)
            c, sd = flat.mean(0), flat.std(0)
            segs = []
            while len(segs) < len(d.segments3d) or len(sv.space_feature_points(lines=np.array(segs))) < 12:
                a = c + sd * g.uniform(-1.7, 1.7, 3)
                e = a.copy()
                ax = int(g.integers(3))
                e[ax] += g.uniform(0.3, 1.5) * sd[ax]
                segs.append(np.r_[a, e])
            pts = None if mode == "lines" else c + sd * g.uniform(-1.7, 1.7, (300, 3))
            idx.add_model(f"distractor{k}", points=pts, lines=np.array(segs))
        idx.build()
        for n, (a, b) in [("Merton-College-I", (0, 1)), ("Merton-College-II", (0, 1)), ("Corridor", (0, 4))]:
            d = ds[n]
            P = [d.cameras[a], d.cameras[b]]
            lt = d.line_tracks
            segs = []
            for i in range(len(lt)):
                if lt[i, a] >= 0 and lt[i, b] >= 0:
                    try:
                        segs.append(sv.triangulate_segment(P[0], d.lines[a][lt[i, a]], P[1], d.lines[b][lt[i, b]]))
                    except ValueError:
                        pass
            segs = np.array(segs)
            jq = sv.space_feature_points(lines=segs)
            dist = np.median(np.linalg.norm(jq[:, None] - junctions[n][None], axis=2).min(axis=1)) if len(jq) else float("nan")
            if mode == "lines":
                res = idx.query(lines=segs, cameras=P, query_neighbours=6)
            else:
                x1, x2 = vgg_matches(d, a, b)
                X = np.array([sv.triangulate(P, [np.r_[u, 1], np.r_[v, 1]]) for u, v in zip(x1, x2)]).reshape(-1, 4)
                res = idx.query(points=X, lines=segs, cameras=P, observations=[x1, x2], query_neighbours=6)
            names_r = [r.name for r in res]
            me = res[names_r.index(n)] if n in names_r else None
            cells = (f"{names_r.index(n) + 1} | {me.score:.1f} | {me.accepted} | {me.inliers}" if me else "— | — | — | —")
            out.append(f"| {mode} | {n} | {a},{b} | {len(junctions[n])} | {len(jq)} | {dist:.2f} | {cells} |")
            print(out[-1], flush=True)
    return out


def vgg_table(g):
    names = VGG_NAMES
    ds = load_vgg(names)
    if ds is None:
        return ["\n## VGG structures: skipped (the shared VGG data was not found)"]
    out = ["\n## Real data: the VGG structures recognised from two of their images\n",
           "Models: the three VGG 3D point sets (p3d) plus 20 random distractor structures of the same extent. "
           "Queries: the corners matched between two views (VGG tracks); similarity — the metric two-view "
           "reconstruction with the VGG cameras, each point triangulated by least squares on its reprojection error; "
           "projective — the matches only (F by the eight-point algorithm). σ = 1 px, and σ = 0.35 px (the corners' "
           "own error: the p3d points reprojected, median 0.28–0.42 px); `query_neighbours = 6`.\n",
           "| level | σ px | structure | views | matched points | codes looked up | uninformative (skipped) | rank | score (log LR) | accepted | inliers | best other (score) | s/query |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for level, sigma in (("similarity", 1.0), ("projective", 1.0), ("similarity", 0.35), ("projective", 0.35)):
        idx = vgg_point_index(ds, g, level, sigma)
        for n, pairs in [("Merton-College-I", [(0, 1), (0, 2)]), ("Merton-College-II", [(0, 1), (0, 2)]), ("Corridor", [(0, 4), (0, 8), (0, 10)])]:
            d = ds[n]
            for a, b in pairs:
                x1, x2 = vgg_matches(d, a, b)
                t0 = time.perf_counter()
                if level == "projective":
                    res = idx.query(views=(x1, x2), query_neighbours=6)
                else:
                    P = [d.cameras[a], d.cameras[b]]
                    X = np.array([sv.triangulate(P, [np.r_[u, 1], np.r_[v, 1]], refine=True) for u, v in zip(x1, x2)]).reshape(-1, 4)
                    res = idx.query(points=X, cameras=P, observations=[x1, x2], query_neighbours=6)
                dt = time.perf_counter() - t0
                names_r = [r.name for r in res]
                rank = names_r.index(n) + 1 if n in names_r else "—"
                me = res[names_r.index(n)] if n in names_r else None
                other = next((r for r in res if r.name != n), None)
                head = f"| {level} | {sigma:g} | {n} | {a},{b} | {len(x1)} | {idx.last_query_codes} | {idx.last_uninformative_codes} | "
                out.append(head + (f"{rank} | {me.score:.1f} | {me.accepted} | {me.inliers} | " if me else "— | — | — | — | "))
                out[-1] += (f"{other.name} ({other.score:.1f}) | {dt:.1f} |" if other else f"— | {dt:.1f} |")
                print(out[-1], flush=True)
    return out


def vgg_conditioning_table(g):
    """Why a two-view VGG query can fail: how well its two views fix the points (the spread of the
    triangulated points under N(0, 1²) px image noise, against the model's nearest-neighbour
    spacing), and the same query with noise-free observations (the p3d points projected by the
    VGG cameras) in an index of σ = 0.01 px — the grouping and voting alone."""
    names = VGG_NAMES
    ds = load_vgg(names)
    if ds is None:
        return ["\n## VGG conditioning: skipped (the shared VGG data was not found)"]
    out = ["\n## Real data: how well two VGG views fix the structure (similarity level)\n",
           "Spread: per matched point, the RMS (over 10 draws of N(0, 1²) px noise on both views' corners) of "
           "its distance from the mean triangulated position (VGG cameras), quantiles over the points; spacing: "
           "the median nearest-neighbour distance of the p3d points. Noise-free query: the pair's p3d points "
           "projected by its cameras, queried in an index of the same models (and 20 distractors) built with "
           "σ = 0.01 px, `query_neighbours = 6`.\n",
           "| structure | views | matched points | spacing | spread p10 / p50 / p90 | spread p50 / spacing | "
           "noise-free: codes | uninformative | rank | score | accepted |",
           "|---|---|---|---|---|---|---|---|---|---|---|"]
    idx = vgg_point_index(ds, g, "similarity", 0.01)
    pairs = {"Merton-College-I": [(0, 1), (0, 2)], "Merton-College-II": [(0, 1), (0, 2)], "Corridor": [(0, 4), (0, 8), (0, 10)]}
    for n, d in ds.items():
        dist = np.linalg.norm(d.points[:, None] - d.points[None], axis=2)
        np.fill_diagonal(dist, np.inf)
        spacing = float(np.median(dist.min(axis=1)))
        for a, b in pairs[n]:
            both = [p for p, t in enumerate(d.tracks) if t[a] >= 0 and t[b] >= 0]
            x1, x2 = vgg_matches(d, a, b)
            P = [d.cameras[a], d.cameras[b]]
            draws = []
            for _ in range(10):
                y1, y2 = x1 + g.normal(0, 1, x1.shape), x2 + g.normal(0, 1, x2.shape)
                X = np.array([sv.triangulate(P, [np.r_[u, 1], np.r_[v, 1]]) for u, v in zip(y1, y2)]).reshape(-1, 4)
                draws.append(X[:, :3] / X[:, 3:])
            draws = np.array(draws)
            spread = np.sqrt(((draws - draws.mean(0)) ** 2).sum(axis=2).mean(axis=0))
            q = np.percentile(spread, [10, 50, 90])
            Xp = np.c_[d.points[both], np.ones(len(both))]
            obs = []
            for Pv in P:
                h = (Pv @ Xp.T).T
                obs.append(h[:, :2] / h[:, 2:])
            res = idx.query(points=Xp, cameras=P, observations=obs, query_neighbours=6)
            names_r = [r.name for r in res]
            me = res[names_r.index(n)] if n in names_r else None
            cells = f"{names_r.index(n) + 1} | {me.score:.1f} | {me.accepted}" if me else "— | — | —"
            out.append(f"| {n} | {a},{b} | {len(both)} | {spacing:.2f} | {q[0]:.2f} / {q[1]:.2f} / {q[2]:.2f} | "
                       f"{q[1] / spacing:.1f} | {idx.last_query_codes} | {idx.last_uninformative_codes} | {cells} |")
            print(out[-1], flush=True)
    return out


def vgg_pairs_table(g, sigma=0.35):
    """The Corridor (forward motion along it) queried from every pair of its 11 views with ≥ 30
    matched corners, at each level: projective from the matches alone (F by the eight-point
    algorithm), projective with the VGG cameras given (the points triangulated with them: the
    projective query without the error of its own two-view reconstruction), affine and
    similarity (VGG cameras; each level's own index of the three p3d structures and 20
    distractors)."""
    ds = load_vgg(VGG_NAMES)
    if ds is None:
        return ["\n## VGG Corridor pairs: skipped (the shared VGG data was not found)"]
    d = ds["Corridor"]
    levels = [("projective", "views"), ("projective", "cameras"), ("affine", "cameras"), ("similarity", "cameras")]
    indexes = {lv: vgg_point_index(ds, g, lv, sigma) for lv in ("projective", "affine", "similarity")}
    out = [f"\n## Real data: the Corridor from every pair of its views (σ = {sigma:g} px)\n",
           "Each cell: the Corridor's rank, log LR and whether accepted (— : not among the answers); "
           "`query_neighbours = 6`. Projective (matches): only the matched corners; projective (cameras): "
           "the points triangulated with the VGG cameras and those cameras given (a projective frame that "
           "happens to be metric — the codes are still local affine); affine / similarity: the same points and "
           "cameras in those levels' indexes.\n",
           "| views | matched points | " + " | ".join(f"{lv} ({how})" for lv, how in levels) + " |",
           "|---|---|" + "---|" * len(levels)]
    found = {k: [] for k in levels}
    pairs = [(a, b) for a, b in itertools.combinations(range(len(d.cameras)), 2) if len(vgg_matches(d, a, b)[0]) >= 30]
    for a, b in pairs:
        x1, x2 = vgg_matches(d, a, b)
        P = [d.cameras[a], d.cameras[b]]
        X = np.array([sv.triangulate(P, [np.r_[u, 1], np.r_[v, 1]], refine=True) for u, v in zip(x1, x2)]).reshape(-1, 4)
        cells = []
        for lv, how in levels:
            idx = indexes[lv]
            if how == "views":
                res = idx.query(views=(x1, x2), query_neighbours=6)
            else:
                res = idx.query(points=X, cameras=P, observations=[x1, x2], query_neighbours=6)
            names_r = [r.name for r in res]
            if "Corridor" in names_r:
                me = res[names_r.index("Corridor")]
                rank = names_r.index("Corridor") + 1
                cells.append(f"{rank} / {me.score:.1f} / {'accepted' if me.accepted else 'no'}")
                if rank == 1 and me.accepted:
                    found[(lv, how)].append(f"{a},{b}")
            else:
                cells.append("—")
        out.append(f"| {a},{b} | {len(x1)} | " + " | ".join(cells) + " |")
        print(out[-1], flush=True)
    out.append("")
    for (lv, how), hits in found.items():
        out.append(f"- {lv} ({how}): found at rank 1 and accepted from {len(hits)} of {len(pairs)} pairs"
                   + (f" ({'; '.join(hits)})" if hits else ""))
    return out


def sacre_coeur_table(g):
    """COLMAP (pycolmap 4.2.1, CPU) on ../shared/data/sacre_coeur: the reconstruction of all 10
    photos is the model (among distractors); queries: (a) separate COLMAP reconstructions of
    photo subsets (their own SIFT, matching, mapping, frame), (b) metric two-view reconstructions
    from pairs of the model's images (their keypoints and cameras)."""
    root = pathlib.Path(os.environ.get("STRATVIEW_SHARED_DATA", pathlib.Path(__file__).resolve().parents[2] / "shared" / "data")) / "sacre_coeur" / "images"
    try:
        import pycolmap
    except ImportError:
        return ["\n## Sacre Coeur: skipped (pycolmap not installed)"]
    if not root.is_dir():
        return [f"\n## Sacre Coeur: skipped ({root} not found)"]
    import shutil

    import stratview.colmap as svc

    names = sorted(p.name for p in root.iterdir())
    models = {}
    with tempfile.TemporaryDirectory() as tmp:
        for tag, subset in (("all 10", names), ("photos 1–6", names[:6]), ("photos 5–10", names[4:])):
            d = pathlib.Path(tmp) / tag.replace(" ", "_")
            (d / "images").mkdir(parents=True)
            for n in subset:
                shutil.copy(root / n, d / "images" / n)
            db = d / "database.db"
            svc.build_database(db, d / "images", single_camera=False)
            (d / "sparse").mkdir()
            recs = pycolmap.incremental_mapping(str(db), str(d / "images"), str(d / "sparse"))
            if not recs:  # COLMAP's registrations vary between runs; none is a result too
                models[tag] = None
                continue
            best = max(recs.values(), key=lambda r: r.num_points3D())
            (d / "model").mkdir()
            best.write(str(d / "model"))
            models[tag] = svc.read_model(d / "model")
    full = models["all 10"]
    if full is None:
        return ["\n## Sacre Coeur: COLMAP built no model of the 10 photos in this run"]
    X = svc.to_projective(full).points[:, :3]
    out = ["\n## Real data: Sacre Coeur (COLMAP reconstruction of the 10 photos as the model)\n",
           f"Model: {len(X)} points of {len(full.images)} registered photos, among 10 random distractor structures of "
           "the same extent; similarity level, σ = 1 px.\n",
           "| query | images | points | codes looked up | rank | score (log LR) | accepted | inliers | best other (score) | s/query |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    idx = sv.InvariantIndex(kind="space", level="similarity", sigma=1.0)
    idx.add_model("sacre_coeur", model=full)
    for k in range(10):
        idx.add_model(f"distractor{k}", points=X.mean(0) + X.std(0) * g.uniform(-1.7, 1.7, (len(X) // 2, 3)))
    idx.build()
    queries = []
    failed = []
    for tag in ("photos 1–6", "photos 5–10"):
        m = models[tag]
        if m is None:
            failed.append(f"| separate COLMAP run, {tag} | 0 | 0 | — | — | — | — | — | (COLMAP built no model) | — |")
            continue
        queries.append((f"separate COLMAP run, {tag}", len(m.images), dict(model=m)))
    out += failed
    Xf, cams, obs = sv.colmap_space_query(full)
    seen = np.array([np.isfinite(o[:, 0]) for o in obs])
    pairs = sorted(((int((seen[i] & seen[j]).sum()), i, j) for i in range(len(cams)) for j in range(i + 1, len(cams))), reverse=True)[:3]
    for n_common, i, j in pairs:
        both = seen[i] & seen[j]
        queries.append((f"two-view, images {i},{j} of the model", 2,
                        dict(points=Xf[both], cameras=[cams[i], cams[j]], observations=[obs[i][both], obs[j][both]])))
    for label, n_img, q in queries:
        t0 = time.perf_counter()
        res = idx.query(**q, query_neighbours=6)
        dt = time.perf_counter() - t0
        names_r = [r.name for r in res]
        me = res[names_r.index("sacre_coeur")] if "sacre_coeur" in names_r else None
        other = next((r for r in res if r.name != "sacre_coeur"), None)
        npts = len(q["points"]) if "points" in q else len(q["model"].points3D)
        row = f"| {label} | {n_img} | {npts} | {idx.last_query_codes} | "
        row += (f"{names_r.index('sacre_coeur') + 1} | {me.score:.1f} | {me.accepted} | {me.inliers} | " if me else "— | — | — | — | ")
        row += (f"{other.name} ({other.score:.1f}) | " if other else "— | ") + f"{dt:.1f} |"
        out.append(row)
        print(row, flush=True)
    return out


def scale_table(g, sizes):
    out = ["\n## Scale (affine level, σ = 0.5 px, k-d tree; synthetic models of 50 points)\n",
           "| codes | models | build s | file MB | load s | query codes/s (look-ups) | queries/s | recall@1 (40 queries) |",
           "|---|---|---|---|---|---|---|---|"]
    for target in sizes:
        models = []
        idx = sv.InvariantIndex(level="affine", sigma=0.5)
        n = 0
        t0 = time.perf_counter()
        while n < target:
            m = g.uniform(0, 1, (50, 2)) * [640, 480]
            idx.add_model(f"m{len(models)}", points=m)
            models.append(m)
            n += 50 * 15  # 15 groups per point (a few degenerate ones are dropped)
        idx.build()
        build = time.perf_counter() - t0
        with tempfile.TemporaryDirectory() as d:
            path = pathlib.Path(d) / "index.svx"
            idx.save(path)
            size = path.stat().st_size
            t0 = time.perf_counter()
            back = sv.InvariantIndex.load(path)
            load = time.perf_counter() - t0
        del idx
        hit, codes = 0, 0
        t0 = time.perf_counter()
        for _ in range(40):
            k = int(g.integers(len(models)))
            res = back.query(points=view(g, models[k], transform(g, "affine"), 0.5, clutter=0.0, occlusion=0.0))
            codes += back.last_query_codes
            hit += bool(res) and res[0].accepted and res[0].name == f"m{k}"
        dt = time.perf_counter() - t0
        out.append(f"| {back.num_codes:.2e} | {len(models)} | {build:.1f} | {size / 1e6:.0f} | {load:.2f} | "
                   f"{codes / dt:.3g} | {40 / dt:.2f} | {hit / 40:.2f} |")
        print(out[-1], flush=True)
        del back
    return out


def brute_force_table(g):
    """Pose-based recognition without an index: for every model, every (model group, query group)
    alignment is a hypothesis (O(λ · G_m · G_q)); the index only verifies what its codes select."""
    out = ["\n## Index vs brute-force alignment (affine, σ = 0.5 px, no clutter; 30 query groups × all model groups)\n",
           "| models λ | brute-force hypotheses | brute-force s/query | index hypotheses (bound: ≤ min(λ, 64) models × 100) | index s/query |",
           "|---|---|---|---|---|"]
    for lam in (1, 2, 4, 8, 16):
        models = [g.uniform(0, 1, (40, 2)) * [640, 480] for _ in range(lam)]
        idx = sv.InvariantIndex(level="affine", sigma=0.5)
        for i, m in enumerate(models):
            idx.add_model(f"m{i}", points=m)
        idx.build()
        q = view(g, models[0], transform(g, "affine"), 0.5, clutter=0.0, occlusion=0.0)
        qg = sv.InvariantIndex  # noqa: F841  (groups below mirror the C++ rule)
        t0 = time.perf_counter()
        idx.query(points=q)
        t_index = time.perf_counter() - t0
        # Brute force: query groups (first 30) against all model groups, affine fit on 5 points + verification.
        def groups(p):
            d = np.linalg.norm(p[:, None] - p[None], axis=2)
            np.fill_diagonal(d, np.inf)
            nn = np.argsort(d, axis=1)[:, :6]
            out_g = []
            from itertools import combinations
            for i in range(len(p)):
                for c in combinations(nn[i], 4):
                    out_g.append((i,) + c)
            return out_g
        qgroups = groups(q)[:30]
        hyp = 0
        t0 = time.perf_counter()
        best = 0
        for m in models:
            mh = np.c_[m, np.ones(len(m))]
            for mg in groups(m):
                a = m[list(mg)]
                for qgr in qgroups:
                    b = q[list(qgr)]
                    A, *_ = np.linalg.lstsq(np.c_[a, np.ones(5)], b, rcond=None)
                    hyp += 1
                    proj = mh @ A
                    dmin = np.min(np.linalg.norm(proj[:, None] - q[None], axis=2), axis=1)
                    best = max(best, int((dmin < 2.5).sum()))
        t_brute = time.perf_counter() - t0
        out.append(f"| {lam} | {hyp} | {t_brute:.2f} | {min(lam, 64) * 100} | {t_index:.3f} |")
        print(out[-1], flush=True)
    out.append("\n(The brute force is numpy; its hypothesis count is the like-for-like measure: it grows as "
               "λ·G_m·G_q while the index's verification work stays bounded by the models its codes vote for.)")
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--large", action="store_true", help="also run 10⁷ codes (≈ 2 GB RAM, minutes)")
    ap.add_argument("--out", default=str(pathlib.Path(__file__).parent / "results" / "recognition.md"))
    ap.add_argument("--only", default="plane,small,images,realplane,space,vgg,sacre,scale,brute", help="comma-separated sections to run (also: conditioning, pairs)")
    args = ap.parse_args()
    only = set(args.only.split(","))
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    g = np.random.default_rng(2026)
    lines = ["# Recognition benchmark (benchmarks/recognition_benchmark.py)\n",
             f"stratview {sv.__version__}; single core; {time.strftime('%Y-%m-%d')}.\n"]
    if "plane" in only:
        lines += recognition_table([], g)
    if "small" in only:
        lines += small_objects_table(g)
    if "images" in only:
        lines += images_table(g)
    if "realplane" in only:
        lines += real_planar_table(g)
    if "space" in only:
        lines += space_table(g)
    if "vgg" in only:
        lines += vgg_table(g)
        lines += vgg_lines_table(g)
    if "conditioning" in only:
        lines += vgg_conditioning_table(g)
    if "pairs" in only:
        lines += vgg_pairs_table(g)
    if "sacre" in only:
        lines += sacre_coeur_table(g)
    if "scale" in only:
        lines += scale_table(g, [1e5, 1e6] + ([1e7] if args.large else []))
    if "brute" in only:
        lines += brute_force_table(g)
    pathlib.Path(args.out).write_text("\n".join(lines) + "\n")
    print("wrote", args.out)


if __name__ == "__main__":
    main()
