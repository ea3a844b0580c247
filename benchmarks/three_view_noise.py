"""Three-view local → global recovery under image noise (issue 3 benchmark).

For σ = 0, 0.5, 1, 2 px: seeded synthetic triplets (100 points near the origin, random finite
cameras), F12, F23, F13 by the normalised 8-point algorithm from the noisy matches, the global
representation by three_view_from_fundamentals, then a projective bundle adjustment. Writes
benchmarks/results/three_view_noise.md.
"""

from __future__ import annotations

import pathlib
import time

import numpy as np

import stratview as sv

OUT = pathlib.Path(__file__).resolve().parent / "results" / "three_view_noise.md"
TRIALS, POINTS = 20, 100


def run(sigma: float, seed: int):
    r = sv.Random(seed)
    g = np.random.default_rng(seed)
    P = [r.camera() for _ in range(3)]
    X = np.array([r.point_near_origin() for _ in range(POINTS)])
    x = []
    for Pi in P:
        h = (Pi @ X.T).T
        x.append(h[:, :2] / h[:, 2:] + g.normal(0, sigma, (POINTS, 2)))
    F12 = sv.fundamental_eight_point(x[0], x[1])
    F23 = sv.fundamental_eight_point(x[1], x[2])
    F13 = sv.fundamental_eight_point(x[0], x[2])
    t0 = time.perf_counter()
    rec = sv.three_view_from_fundamentals(F12, F23, F13)
    t_rec = time.perf_counter() - t0
    cams = rec.cameras
    Xh = np.array([sv.triangulate(cams, np.array([x[0][i], x[1][i], x[2][i]])) for i in range(POINTS)])
    ci = np.repeat(np.arange(3), POINTS)
    pi = np.tile(np.arange(POINTS), 3)
    xy = np.vstack(x)
    t0 = time.perf_counter()
    ba = sv.bundle_adjust_projective(cams, Xh, ci, pi, xy)
    t_ba = time.perf_counter() - t0
    true_F23 = sv.fundamental_from_projections(P[1], P[2])
    return dict(tri=rec.trifocal_residual.max(), f23=rec.f23_residual,
                f23_true=sv.relative_error_up_to_scale(sv.fundamental_from_projections(rec.P2, rec.P3), true_F23),
                rms0=ba.initial_rms, rms=ba.final_rms, t_rec=t_rec * 1e3, t_ba=t_ba * 1e3)


def main():
    lines = [
        "# Three views from three 8-point F's under image noise",
        "",
        f"{TRIALS} seeded triplets per σ, {POINTS} points; medians. `F23 fit`: relative error of "
        "the recovered F(P2, P3) to the estimated F23 (the least-squares consistency of §5.4); "
        "`F23 vs truth`: to the noise-free F23; RMS: reprojection error (px) of the noisy "
        "observations with DLT points through the recovered cameras, before and after projective "
        "bundle adjustment (Ceres).",
        "",
        "| σ (px) | trifocal residual | F23 fit | F23 vs truth | RMS linear (px) | RMS after BA (px) | recovery (ms) | BA (ms) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for sigma in (0.0, 0.5, 1.0, 2.0):
        rows = [run(sigma, 1000 + k) for k in range(TRIALS)]
        med = {k: float(np.median([r[k] for r in rows])) for k in rows[0]}
        lines.append(f"| {sigma} | {med['tri']:.2e} | {med['f23']:.2e} | {med['f23_true']:.2e} | "
                     f"{med['rms0']:.3f} | {med['rms']:.3f} | {med['t_rec']:.2f} | {med['t_ba']:.1f} |")
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
