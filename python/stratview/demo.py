"""The stratview demo: random cameras → F, S, H∞, canonical pairs at the three levels.

Run with ``python -m stratview.demo`` (or ``stratview-demo``). Every number printed is computed
here from a seeded random scene; the last column checks the identity it relies on.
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


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=2026)
    args = parser.parse_args(argv)
    rows = run(args.seed)
    worst = max(r[2] for r in rows)
    print("\nworst identity error: %.2e (%s)" % (worst, "OK" if worst < 1e-9 else "FAILED"))
    return 0 if worst < 1e-9 else 1


if __name__ == "__main__":
    raise SystemExit(main())
