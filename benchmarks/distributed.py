"""Beyond one machine (stratview.distributed) on this machine's LocalCluster.

1. Batch throughput: ``reconstruct_many`` over synthetic COLMAP databases (benchmarks/scale.py's
   generator: arcs of views, 0.5 px noise, 10 % outlier keypoints, 5 % wrong matches) with 1 and
   2 worker processes — databases per minute and the speed-up.
2. A sharded plane index (projective level, six-point groups) of random 25-point models of
   1000 × 1000 px (≥ 3·10⁷ codes by default), built with ``build_sharded_index`` over the workers:
   build time, codes and resident memory per worker, queries per second and rank-1 acceptance of
   perspective views (σ 0.5 px, 20 % occlusion, 30 % clutter), against one index over the same
   codes in one process where it fits (same queries, same answers expected).

Writes benchmarks/results/distributed.md.

    .venv/bin/python benchmarks/distributed.py                     # defaults: 8 databases, 3·10⁷ codes
    .venv/bin/python benchmarks/distributed.py --codes 1e6 --databases 4   # a quick run
"""

from __future__ import annotations

import argparse
import os
import pathlib
import resource
import sys
import tempfile
import time

import numpy as np

# This file's name is the package's (dask.distributed imports `distributed`): its folder must not
# be on the import path. scale.py (the database generator) is loaded from its path instead.
HERE = pathlib.Path(__file__).resolve().parent
sys.path[:] = [p for p in sys.path if pathlib.Path(p or ".").resolve() != HERE]


def _scale():
    import importlib.util

    spec = importlib.util.spec_from_file_location("stratview_scale_benchmark", HERE / "scale.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def rss_mb():
    import psutil

    return psutil.Process().memory_info().rss / 1e6


def make_model(seed, n=25):
    return np.random.default_rng(seed).uniform(0, 1000, (n, 2))


def perspective_view(g, model, sigma=0.5, clutter=0.3, occlusion=0.2):
    th, s = g.uniform(-0.5, 0.5), g.uniform(0.7, 1.3)
    H = np.array([[s * np.cos(th), -s * np.sin(th), 30], [s * np.sin(th), s * np.cos(th), -20],
                  [g.uniform(-2e-4, 2e-4), g.uniform(-2e-4, 2e-4), 1]])
    keep = g.uniform(size=len(model)) >= occlusion
    y = np.c_[model[keep], np.ones(keep.sum())] @ H.T
    q = y[:, :2] / y[:, 2:] + g.normal(0, sigma, (keep.sum(), 2))
    q = np.vstack([q, g.uniform(q.min(0), q.max(0), (int(clutter * len(model)), 2))])
    return g.permutation(q)


class _Lazy:
    """A model generated where its shard is built (no arrays shipped to the workers)."""

    def __init__(self, seed):
        self.seed = seed

    def __call__(self):
        return make_model(self.seed)


def batch_section(work, n_db, views):
    from dask.distributed import Client, LocalCluster

    import stratview.distributed as svd

    scale = _scale()

    dbs = {}
    for i in range(n_db):
        p = work / f"db{i}.db"
        scale.write_database(p, views, seed=100 + i)
        dbs[f"db{i}"] = p
    rows = []
    for workers in (1, 2):
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=":0")
        c = Client(cluster)
        c.run(lambda: __import__("stratview.colmap"))  # warm the workers' imports
        t = time.perf_counter()
        res = svd.reconstruct_many(dbs, work / f"out{workers}", client=c)
        dt = time.perf_counter() - t
        c.close()
        cluster.close()
        ok = sum(r.status in ("ok", "near-critical") for r in res)
        task = np.median([r.seconds for r in res])
        rows.append((workers, dt, ok, task))
        print(f"batch: {workers} worker(s): {dt:.1f} s, {ok}/{n_db} ok, median task {task:.1f} s", flush=True)
    return rows


def index_section(work, target_codes, n_queries, single):
    from dask.distributed import Client, LocalCluster

    import stratview as sv
    import stratview.distributed as svd

    # Codes per model, measured on a few models.
    probe = sv.InvariantIndex(kind="plane", level="projective", sigma=0.5, group=6)
    for s in range(20):
        probe.add_model(f"p{s}", points=make_model(10**9 + s))
    probe.build()
    per_model = probe.num_codes / 20
    n_models = int(np.ceil(target_codes / per_model))
    print(f"index: {per_model:.0f} codes per model → {n_models} models", flush=True)
    models = {f"m{s:07d}": _Lazy(s) for s in range(n_models)}
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0", memory_limit=0)
    c = Client(cluster)
    base = c.run(rss_mb)
    t = time.perf_counter()
    paths = svd.build_sharded_index(models, work / "shards", 2, kind="plane", level="projective", client=c, sigma=0.5,
                                    group=6)
    build_s = time.perf_counter() - t
    # Free the builders' memory before loading the shards (fresh worker processes).
    c.restart()
    g = np.random.default_rng(1)
    truth = [int(g.integers(n_models)) for _ in range(n_queries)]
    queries = [perspective_view(g, make_model(k)) for k in truth]
    sharded = svd.ShardedIndex(paths, client=c)
    loaded = c.run(rss_mb)
    sharded.query(points=queries[0])  # warm-up
    t = time.perf_counter()
    answers = [sharded.query(points=q, top_k=3) for q in queries]
    sharded_qps = n_queries / (time.perf_counter() - t)
    sharded_hit = np.mean([bool(a) and a[0].name == f"m{k:07d}" and a[0].accepted for a, k in zip(answers, truth)])
    info = dict(models=n_models, codes=sharded.num_codes, build_s=build_s, qps=sharded_qps, hit=sharded_hit,
                worker_mb={w: loaded[w] - base.get(w, 0) for w in loaded}, worker_rss=loaded,
                shard_mb=[s["memory_bytes"] / 1e6 for s in sharded.shards])
    sharded.close()
    c.close()
    cluster.close()
    print(f"sharded: {info}", flush=True)
    if single:
        r0 = rss_mb()
        t = time.perf_counter()
        one = sv.InvariantIndex(kind="plane", level="projective", sigma=0.5, group=6)
        for s in range(n_models):
            one.add_model(f"m{s:07d}", points=make_model(s))
        one.build()
        info["single_build_s"] = time.perf_counter() - t
        info["single_mb"] = rss_mb() - r0
        t = time.perf_counter()
        ones = [one.query(points=q, top_k=3) for q in queries]
        info["single_qps"] = n_queries / (time.perf_counter() - t)
        info["single_hit"] = np.mean([bool(a) and a[0].name == f"m{k:07d}" and a[0].accepted for a, k in zip(ones, truth)])
        info["same"] = sum([m.name for m in a] == [m.name for m in b] and
                           all(abs(x.score - y.score) <= 1e-9 * max(1, abs(x.score)) for x, y in zip(a, b))
                           for a, b in zip(ones, answers))
        print(f"single: {info}", flush=True)
    return info


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--databases", type=int, default=8)
    ap.add_argument("--views", type=int, default=10)
    ap.add_argument("--codes", type=float, default=3e7)
    ap.add_argument("--queries", type=int, default=50)
    ap.add_argument("--no-single", action="store_true", help="skip the single-process index")
    ap.add_argument("--skip-batch", action="store_true")
    ap.add_argument("--out", default=str(pathlib.Path(__file__).parent / "results"))
    args = ap.parse_args(argv)
    from stratview.demo import quiet_colmap

    quiet_colmap()
    work = pathlib.Path(tempfile.mkdtemp(prefix="stratview_distributed_"))
    batch = [] if args.skip_batch else batch_section(work, args.databases, args.views)
    idx = index_section(work, int(args.codes), args.queries, not args.no_single)
    lines = ["# Beyond one machine (benchmarks/distributed.py)", "",
             f"This machine: {os.cpu_count()} cores; dask.distributed LocalCluster, one single-threaded worker "
             "process per core. One run.", ""]
    if batch:
        t1 = batch[0][1]
        lines += [f"## reconstruct_many: {args.databases} synthetic databases of {args.views} views", "",
                  "| workers | wall s | databases / min | speed-up | metric models | median task s |",
                  "|---|---|---|---|---|---|"]
        for w, dt, ok, task in batch:
            lines.append(f"| {w} | {dt:.1f} | {60 * args.databases / dt:.1f} | {t1 / dt:.2f}× | {ok}/{args.databases} | "
                         f"{task:.1f} |")
        lines.append("")
    lines += [f"## Sharded index: {idx['codes']:.3g} codes ({idx['models']} models of 25 points, projective, six-point "
              "groups), 2 shards on 2 workers", "",
              f"Queries: {args.queries} perspective views of indexed models (σ 0.5 px, 20 % occlusion, 30 % clutter); "
              "rank 1 = the right model first and accepted.", "",
              "| index | build s | memory | queries / s | rank-1 accepted |", "|---|---|---|---|---|",
              f"| sharded (2 workers) | {idx['build_s']:.0f} | "
              + ", ".join(f"{m:.0f} MB" for m in idx['shard_mb']) + " per shard (worker RSS "
              + ", ".join(f"{m:.0f}" for m in idx['worker_rss'].values()) + f" MB) | {idx['qps']:.2f} | "
              f"{idx['hit']:.2f} |"]
    if "single_qps" in idx:
        lines.append(f"| one index, one process | {idx['single_build_s']:.0f} | {idx['single_mb']:.0f} MB (RSS growth) | "
                     f"{idx['single_qps']:.2f} | {idx['single_hit']:.2f} |")
        lines += ["", f"Same answers (names and scores) from the sharded and the single index: {idx['same']} of "
                  f"{args.queries} queries."]
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "distributed.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    print(f"peak RSS of this process {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MB")


if __name__ == "__main__":
    main()
