"""Raw code look-ups: stratview's index against faiss-cpu on the same codes (issue 21).

Codes: similarity-level codes of random 50-point models (640 × 480 px, five-point groups, 6
neighbours: the codes of `stratview_benchmarks --benchmark_filter=Lookup`), 10⁵ / 10⁶ / 10⁷ of
them. Queries: 2000 stored groups (a point and 4 of its 6 nearest neighbours) whose five points
are perturbed by N(0, 0.5²) px. The task is the same for every method — return the stored code of
the unperturbed group — and recall is the share of queries whose answer holds it (a code equal
to it in float32):

  stratview   candidates_in_box with the box the query casts (group_code_box, ±3.5σ), its
              closest 200, none when the box holds more than 2000 (the query path's defaults);
              one Python call per query (the per-call overhead is included and measured apart).
  faiss Flat  IndexFlatL2, exact k nearest neighbours (k = 10) — the brute-force reference.
  faiss IVF   IndexIVFFlat (nlist = 4·√n, trained on 2·10⁵ codes), k = 10, nprobe the least of
              1, 2, 4, … reaching recall ≥ 0.99 (else the largest tried).
  faiss HNSW  IndexHNSWFlat (M = 32, efConstruction 80; only up to 10⁶ codes: building it for 10⁷
              takes longer than this benchmark), efSearch the least of 16, 32, … reaching 0.99.

faiss searches the batch of 2000 queries at once (its fastest mode) and one by one (as stratview
is called here); one thread (faiss.omp_set_num_threads(1)). Codes are float32 for both.

Run: .venv/bin/python benchmarks/lookup_peers.py [--sizes 1e5 1e6 1e7]
Writes benchmarks/results/lookup_peers.md (and prints it).
"""

from __future__ import annotations

import argparse
import pathlib
import platform
import time

import numpy as np

import stratview as sv

OUT = pathlib.Path(__file__).resolve().parent / "results" / "lookup_peers.md"
SIGMA, SIGMAS, K = 0.5, 3.5, 10


def build(n_codes, g):
    idx = sv.InvariantIndex(level="similarity", sigma=SIGMA)
    models = []
    while len(models) * 50 * 15 < n_codes:
        p = np.c_[g.uniform(0, 640, 50), g.uniform(0, 480, 50)]
        idx.add_model(f"m{len(models)}", points=p)
        models.append(p)
    t0 = time.perf_counter()
    idx.build()
    return idx, models, time.perf_counter() - t0


def queries(models, g, n=2000):
    out = []
    while len(out) < n:
        p = models[int(g.integers(len(models)))]
        i = int(g.integers(len(p)))
        nn = np.argsort(np.linalg.norm(p - p[i], axis=1))[1:7]
        five = np.vstack([p[i], p[g.permutation(nn)[:4]]])
        truth = np.float32(sv.group_code(five, "similarity")[0])
        code, lo, hi = sv.group_code_box(five + g.normal(0, SIGMA, five.shape), "similarity", SIGMA, SIGMAS)
        out.append((truth, np.asarray(code), np.asarray(lo), np.asarray(hi)))
    return out


def holds(found, truth):
    return bool(len(found)) and bool(np.any(np.max(np.abs(found - truth), axis=1) <= 1e-6))


def run_stratview(idx, codes, qs):
    t0 = time.perf_counter()
    answers = [idx.candidates_in_box(c, lo, hi, 200, 2000) for _, c, lo, hi in qs]
    dt = time.perf_counter() - t0
    # The per-call cost of the binding alone: a box around a point far from every code.
    far = np.full(len(qs[0][1]), 10.0)
    t1 = time.perf_counter()
    for _ in qs:
        idx.candidates_in_box(far, far - 1e-3, far + 1e-3, 200, 2000)
    overhead = time.perf_counter() - t1
    recall = np.mean([holds(codes[a], t) for a, (t, _, _, _) in zip(answers, qs)])
    returned = np.mean([len(a) for a in answers])
    return dt / len(qs), overhead / len(qs), recall, returned


def run_faiss(index, codes, qs, set_param=None, values=(None,)):
    X = np.array([c for _, c, _, _ in qs], dtype=np.float32)
    truth = [t for t, _, _, _ in qs]
    best = None
    for v in values:
        if set_param is not None:
            set_param(index, v)
        t0 = time.perf_counter()
        _, I = index.search(X, K)
        batch = (time.perf_counter() - t0) / len(qs)
        recall = np.mean([holds(codes[i[i >= 0]], t) for i, t in zip(I, truth)])
        best = (v, batch, recall)
        if recall >= 0.99:
            break
    v, batch, recall = best
    t0 = time.perf_counter()
    for x in X[:500]:
        index.search(x[None], K)
    single = (time.perf_counter() - t0) / 500
    return v, batch, single, recall


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", nargs="*", type=float, default=[1e5, 1e6, 1e7])
    ap.add_argument("--out", type=pathlib.Path, default=OUT)
    args = ap.parse_args(argv)
    import faiss

    faiss.omp_set_num_threads(1)
    g = np.random.default_rng(2026)
    rows = []
    for n in (int(s) for s in args.sizes):
        idx, models, t_build = build(n, g)
        codes = np.array([idx.stored_code(i) for i in range(idx.num_codes)], dtype=np.float32)
        qs = queries(models, g)
        d = codes.shape[1]
        per, overhead, recall, returned = run_stratview(idx, codes, qs)
        rows.append((f"{idx.num_codes:.1e}", "stratview k-d tree (box ±3.5σ, closest 200)", f"{t_build:.1f}", "—",
                     per, overhead, None, recall, f"{returned:.1f} codes"))
        print(rows[-1], flush=True)
        flat = faiss.IndexFlatL2(d)
        flat.add(codes)
        _, batch, single, r = run_faiss(flat, codes, qs)
        rows.append((f"{idx.num_codes:.1e}", "faiss IndexFlatL2 (exact)", "0.0", "—", single, None, batch, r, f"k = {K}"))
        print(rows[-1], flush=True)
        del flat
        nlist = int(4 * np.sqrt(len(codes)))
        ivf = faiss.IndexIVFFlat(faiss.IndexFlatL2(d), d, nlist)
        t0 = time.perf_counter()
        ivf.train(codes[g.permutation(len(codes))[: min(len(codes), 200_000)]])
        ivf.add(codes)
        t_ivf = time.perf_counter() - t0

        def nprobe(ix, v):
            ix.nprobe = v

        v, batch, single, r = run_faiss(ivf, codes, qs, nprobe, (1, 2, 4, 8, 16, 32, 64, 128))
        rows.append((f"{idx.num_codes:.1e}", f"faiss IndexIVFFlat (nlist {nlist})", f"{t_ivf:.1f}", f"nprobe {v}",
                     single, None, batch, r, f"k = {K}"))
        print(rows[-1], flush=True)
        del ivf
        if len(codes) <= 2_000_000:
            hnsw = faiss.IndexHNSWFlat(d, 32)
            hnsw.hnsw.efConstruction = 80
            t0 = time.perf_counter()
            hnsw.add(codes)
            t_h = time.perf_counter() - t0

            def ef(ix, v):
                ix.hnsw.efSearch = v

            v, batch, single, r = run_faiss(hnsw, codes, qs, ef, (16, 32, 64, 128, 256))
            rows.append((f"{idx.num_codes:.1e}", "faiss IndexHNSWFlat (M 32)", f"{t_h:.1f}", f"efSearch {v}",
                         single, None, batch, r, f"k = {K}"))
            print(rows[-1], flush=True)
            del hnsw
        del idx, codes
    us = lambda x: "—" if x is None else f"{1e6 * x:.2f}"
    lines = ["# Raw code look-ups: stratview vs faiss-cpu (benchmarks/lookup_peers.py)", "",
             f"{platform.machine()}, Python {platform.python_version()}, faiss {faiss.__version__}, one thread. "
             "Similarity codes (6 dof) of random 50-point models; 2000 queries: stored groups perturbed by "
             "N(0, 0.5²) px. Recall: the answer holds the group's stored code. µs per look-up; look-ups/s from the "
             "one-by-one time (stratview's includes the Python call, whose cost alone is the next column; faiss's "
             "batch column searches all 2000 at once).", "",
             "| codes | method | build s | setting | µs / look-up (one by one) | of which the Python call | "
             "µs / look-up (batch of 2000) | look-ups/s (one by one) | recall | answer |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for n, m, b, s, single, ov, batch, r, ans in rows:
        lines.append(f"| {n} | {m} | {b} | {s} | {us(single)} | {us(ov)} | {us(batch)} | {1 / single:.2e} | "
                     f"{r:.3f} | {ans} |")
    text = "\n".join(lines) + "\n"
    args.out.write_text(text)
    print(text)


if __name__ == "__main__":
    main()
