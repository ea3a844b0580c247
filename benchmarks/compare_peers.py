"""Two-view benchmark: stratview vs the peers that install here (pytheia, pycolmap, poselib).

Times each operation through its Python API (so every library pays the same binding overhead)
and measures its accuracy on seeded random scenes with known ground truth. Writes a Markdown
table to benchmarks/results/two_view_peers.md. Run: .venv/bin/python benchmarks/compare_peers.py
"""

from __future__ import annotations

import pathlib
import platform
import time

import numpy as np

import stratview as sv

try:
    import pytheia as pt
except ImportError:  # pragma: no cover
    pt = None
try:
    import pycolmap
except ImportError:  # pragma: no cover
    pycolmap = None

OUT = pathlib.Path(__file__).resolve().parent / "results" / "two_view_peers.md"
N = 2000  # instances per operation


def timed(fn, args_list):
    t0 = time.perf_counter()
    out = [fn(*a) for a in args_list]
    return (time.perf_counter() - t0) / len(args_list) * 1e6, out


def scenes(seed=0, n=N):
    rng = sv.Random(seed)
    g = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        A1, A2 = rng.intrinsics(), rng.intrinsics()
        P1, P2 = rng.camera_with_intrinsics(A1), rng.camera_with_intrinsics(A2)
        X = rng.point_near_origin()
        x1, x2 = P1 @ X, P2 @ X
        noise = g.normal(0, 0.5, size=(2, 2))
        out.append(dict(A1=A1, A2=A2, P1=P1, P2=P2, X=X, x1=x1 / x1[2], x2=x2 / x2[2],
                        x1n=x1[:2] / x1[2] + noise[0], x2n=x2[:2] / x2[2] + noise[1]))
    return out


def epipolar_err(F, s):
    F = F / np.linalg.norm(F)
    return abs(s["x2"] @ F @ s["x1"]) / (np.linalg.norm(s["x1"]) * np.linalg.norm(s["x2"]))


def main():
    S = scenes()
    rows = []

    # 1. F from two projection matrices.
    us_t, us = timed(sv.fundamental_from_projections, [(s["P1"], s["P2"]) for s in S])
    row = dict(op="F from (P1, P2)", us_t=us_t,
               us_e=np.median([epipolar_err(F, s) for F, s in zip(us, S)]), metric="median |x2ᵀFx1|")
    if pt is not None:
        t, th = timed(pt.sfm.FundamentalMatrixFromProjectionMatrices, [(s["P1"], s["P2"]) for s in S])
        row.update(peer="pytheia", peer_t=t, peer_e=np.median([epipolar_err(F, s) for F, s in zip(th, S)]))
    rows.append(row)

    # 2. Camera decomposition P → K (intrinsics error vs truth).
    us_t, us = timed(sv.decompose_camera, [(s["P1"],) for s in S])
    row = dict(op="decompose P → A", us_t=us_t, metric="median ‖A−A_true‖/‖A_true‖",
               us_e=np.median([np.linalg.norm(d.A - s["A1"]) / np.linalg.norm(s["A1"]) for d, s in zip(us, S)]))
    if pt is not None:
        t, th = timed(pt.sfm.DecomposeProjectionMatrix, [(s["P1"],) for s in S])
        errs = []
        for r, s in zip(th, S):
            K = np.asarray(r[1])
            K = K / K[2, 2]
            errs.append(np.linalg.norm(K - s["A1"]) / np.linalg.norm(s["A1"]))
        row.update(peer="pytheia", peer_t=t, peer_e=np.median(errs))
    rows.append(row)

    # 3. Two-view linear triangulation with 0.5 px noise (3D error vs truth, world units).
    def err3(Xh, s):
        Xh = np.asarray(Xh, float).ravel()
        Xe = Xh[:3] / Xh[3] if Xh.size == 4 else Xh
        return np.linalg.norm(Xe - s["X"][:3])

    us_t, us = timed(lambda P1, P2, a, b: sv.triangulate([P1, P2], np.array([a, b])),
                     [(s["P1"], s["P2"], s["x1n"], s["x2n"]) for s in S])
    row = dict(op="triangulate (DLT, 0.5 px)", us_t=us_t, metric="median 3D error",
               us_e=np.median([err3(X, s) for X, s in zip(us, S)]))
    if pt is not None:
        t, th = timed(lambda P1, P2, a, b: pt.sfm.TriangulateDLT(P1, P2, a, b)[1],
                      [(s["P1"], s["P2"], s["x1n"], s["x2n"]) for s in S])
        row.update(peer="pytheia", peer_t=t, peer_e=np.median([err3(X, s) for X, s in zip(th, S)]))
    rows.append(row)
    if pycolmap is not None:
        # COLMAP triangulates from cam_from_world and normalised image points.
        args = []
        for s in S:
            d1, d2 = sv.decompose_camera(s["P1"]), sv.decompose_camera(s["P2"])
            c1 = np.hstack([d1.R, d1.T[:, None]])
            c2 = np.hstack([d2.R, d2.T[:, None]])
            n1 = (np.linalg.inv(d1.A) @ np.append(s["x1n"], 1))[:2]
            n2 = (np.linalg.inv(d2.A) @ np.append(s["x2n"], 1))[:2]
            args.append((c1, c2, n1, n2))
        us_t2, us2 = timed(lambda c1, c2, a, b: sv.triangulate([c1, c2], np.array([a, b])), args)
        t, co = timed(pycolmap.triangulate_point, args)
        rows.append(dict(op="triangulate (normalised, 0.5 px)", us_t=us_t2, metric="median 3D error",
                         us_e=np.median([err3(X, s) for X, s in zip(us2, S)]), peer="pycolmap",
                         peer_t=t, peer_e=np.median([err3(X, s) for X, s in zip(co, S) if X is not None])))

    # 4. Realization of F as a camera pair.
    Fs = [sv.fundamental_from_projections(s["P1"], s["P2"]) for s in S]
    us_t, us = timed(sv.cameras_from_fundamental, [(F,) for F in Fs])
    row = dict(op="cameras from F", us_t=us_t, metric="median rel. error of F(P1, P2)",
               us_e=np.median([sv.relative_error_up_to_scale(sv.fundamental_from_projections(*p), F)
                               for p, F in zip(us, Fs)]))
    if pt is not None:
        t, th = timed(pt.sfm.ProjectionMatricesFromFundamentalMatrix, [(F,) for F in Fs])
        row.update(peer="pytheia", peer_t=t,
                   peer_e=np.median([sv.relative_error_up_to_scale(sv.fundamental_from_projections(*p), F)
                                     for p, F in zip(th, Fs)]))
    rows.append(row)

    lines = [
        "# Two-view operations: stratview vs peers",
        "",
        f"{N} seeded random instances per operation; times are per call through each library's "
        "Python bindings (µs); ratio = peer time / stratview time (> 1: stratview faster). "
        f"Machine: {platform.machine()}, {platform.python_version()}, numpy {np.__version__}.",
        "",
        "| operation | accuracy metric | stratview µs | stratview error | peer | peer µs | peer error | time ratio |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        if "peer" in r:
            lines.append(f"| {r['op']} | {r['metric']} | {r['us_t']:.2f} | {r['us_e']:.2e} | {r['peer']} | "
                         f"{r['peer_t']:.2f} | {r['peer_e']:.2e} | {r['peer_t'] / r['us_t']:.2f} |")
        else:
            lines.append(f"| {r['op']} | {r['metric']} | {r['us_t']:.2f} | {r['us_e']:.2e} | — | — | — | — |")
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
