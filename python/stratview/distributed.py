"""Beyond one machine: batch reconstruction and a sharded invariant index on Dask.

Everything here runs on a ``dask.distributed`` cluster (``pip install .[distributed]``; set up by
``scripts/setup.sh``): a :class:`~dask.distributed.LocalCluster` on this machine (``client=None``:
one single-threaded worker process per core, started and closed by the call) or any cluster a
``Client`` reaches (``client=`` a Client, or ``scheduler="tcp://host:8786"``) — SSH, Slurm,
Kubernetes; see docs/distributed.md.

- :func:`reconstruct_many` / :func:`upgrade_many`: one task per COLMAP database / model, each
  writing its metric model to ``output_dir/<name>/`` (COLMAP binary, plus ``stratview.json``
  with the status and the stage report). One bad input never stops the batch (its result has
  ``status="error"`` and the message); a task on a worker that dies is run again on another
  (Dask reschedules it; ``retries`` more attempts for other failures); a rerun skips inputs
  whose output is complete (``stratview.json`` is written last, and the folder appears by one
  rename).
- :func:`build_sharded_index` / :class:`ShardedIndex`: models spread over ``n_shards`` index
  files by a stable hash of their names, one build task per shard; queries fan out to Dask
  actors that keep their shard loaded and are merged so that the answer is the one a single
  :class:`~stratview.InvariantIndex` over all the models gives (see :meth:`ShardedIndex.query`).

The command line ``stratview batch …`` and ``stratview index build --shards N`` / ``query`` on a
shard folder run :func:`main` (``python -m stratview.distributed``).
"""

from __future__ import annotations

import contextlib
import dataclasses
import hashlib
import json
import math
import os
import pathlib
import shutil
import time
import uuid

import numpy as np

__all__ = [
    "BatchResult", "reconstruct_many", "upgrade_many", "build_sharded_index", "ShardedIndex", "shard_of",
    "load_model_points", "main",
]

MARKER = "stratview.json"  # written last: its presence marks a complete output folder
MANIFEST = "index.json"    # a sharded index folder's description


@dataclasses.dataclass
class BatchResult:
    """The outcome of one input of a batch: ``status`` is the ladder's (``ok``, ``near-critical``,
    ``critical``, ``failed``) or ``"error"`` (the input could not be processed: ``message`` says
    why); ``model_path`` the folder of the metric model (None without one); ``resumed`` True when
    a complete earlier output was found and the input was not run again."""

    name: str
    database: str | None
    model: str | None
    status: str
    model_path: str | None
    message: str
    seconds: float = 0.0
    resumed: bool = False


# ---------------------------------------------------------------- clients


@contextlib.contextmanager
def _client(client=None, scheduler=None, n_workers=None):
    """The Client to use: the given one, one connected to ``scheduler``, or a LocalCluster of
    ``n_workers`` single-threaded worker processes (default: one per core) closed afterwards."""
    if client is not None:
        if scheduler is not None:
            raise ValueError("give either client or scheduler, not both")
        yield client
        return
    from dask.distributed import Client, LocalCluster

    if scheduler is not None:
        c = Client(scheduler)
        try:
            yield c
        finally:
            c.close()
        return
    cluster = LocalCluster(n_workers=n_workers or os.cpu_count() or 1, threads_per_worker=1, processes=True,
                           dashboard_address=":0")
    c = Client(cluster)
    try:
        yield c
    finally:
        c.close()
        cluster.close()


def _names(inputs, what):
    """(name, path) pairs of a dict name → path or a sequence of paths (named after the file stem
    or the folder; the parent folder joins the name where two would collide)."""
    if isinstance(inputs, (str, os.PathLike)):
        raise ValueError(f"{what} must be a sequence of paths or a dict name → path, not one path")
    if isinstance(inputs, dict):
        pairs = [(str(k), os.fspath(v)) for k, v in inputs.items()]
    else:
        paths = [os.fspath(p) for p in inputs]

        def stem(p, parents):
            q = pathlib.Path(p).resolve()
            parts = [q.stem if q.is_file() or q.suffix == ".db" else q.name]
            for parent in list(q.parents)[:parents]:
                parts.insert(0, parent.name)
            return "_".join(x for x in parts if x)

        for parents in range(0, 4):
            names = [stem(p, parents) for p in paths]
            if len(set(names)) == len(names):
                break
        pairs = list(zip(names, paths))
    names = [n for n, _ in pairs]
    if len(set(names)) != len(names):
        raise ValueError(f"{what}: two inputs have the same name")
    for n in names:
        if not n or n.startswith(".") or os.sep in n or "/" in n:
            raise ValueError(f"{what}: {n!r} is not a usable folder name")
    return pairs


def _complete(folder):
    try:
        with open(os.path.join(folder, MARKER)) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def _write_atomically(target, write):
    """Runs ``write(tmp)`` in a fresh sibling folder, writes nothing else, then renames it to
    ``target`` (replacing an incomplete one): a reader sees either no folder or a complete one."""
    parent = os.path.dirname(os.path.abspath(target))
    os.makedirs(parent, exist_ok=True)
    tmp = os.path.join(parent, f".{os.path.basename(target)}.{uuid.uuid4().hex}.partial")
    os.makedirs(tmp)
    try:
        write(tmp)
        if os.path.exists(target):
            shutil.rmtree(target)
        os.replace(tmp, target)
    finally:
        if os.path.exists(tmp):
            shutil.rmtree(tmp, ignore_errors=True)


def _write_projective(result, db, folder):
    """The projective reconstruction of a failed ladder, as ``stratview reconstruct`` writes it."""
    names = {im.image_id: im.name for im in db.images}
    os.makedirs(folder, exist_ok=True)
    pr = result.projective
    with open(os.path.join(folder, "cameras.txt"), "w") as f:
        f.write("# NAME P00 P01 P02 P03 P10 … P23 (x ∼ P X, pixels; a projective reconstruction)\n")
        for v, iid in enumerate(result.image_ids):
            if pr.registered[v]:
                f.write(names.get(iid, str(iid)) + " " + " ".join(repr(float(x)) for x in np.ravel(pr.cameras[v])) + "\n")
    X = np.array([p for p, t in zip(pr.points, pr.triangulated) if t], float).reshape(-1, 4)
    np.savetxt(os.path.join(folder, "points.txt"), X, header="X Y Z W (homogeneous, the frame of cameras.txt)",
               fmt="%.17g")


# ---------------------------------------------------------------- tasks (run on the workers)


def _reconstruct_task(name, database, target, assume, settings):
    import stratview.colmap as svc

    t0 = time.perf_counter()
    try:
        r = svc.reconstruct(database, assume=assume, **settings)
    except ValueError as exc:  # a bad input: reported, not retried
        return dict(status="error", message=str(exc), model_path=None, seconds=time.perf_counter() - t0)
    has_model = r.status in ("ok", "near-critical")
    message = r.ladder.reason if not has_model else f"{len(r.model.images)} images, {len(r.model.points3D)} points"
    info = dict(name=name, database=os.path.abspath(database), status=r.status, message=message,
                model_path=target if has_model else None, report=r.ladder.report(),
                seconds=time.perf_counter() - t0)

    def write(tmp):
        if has_model:
            svc.write_model(r.model, tmp)
        elif len(r.projective.cameras):
            _write_projective(r, svc.read_database(database), os.path.join(tmp, "projective"))  # for the names
        with open(os.path.join(tmp, MARKER), "w") as f:
            json.dump(info, f, indent=1)

    _write_atomically(target, write)
    return {k: info[k] for k in ("status", "message", "model_path", "seconds")}


def _upgrade_task(name, model_path, target, assume, settings):
    import stratview.colmap as svc

    t0 = time.perf_counter()
    try:
        model = svc.read_model(model_path)
        metric, res, _ = svc.upgrade(model, assume=assume, **settings)
    except ValueError as exc:
        return dict(status="error", message=str(exc), model_path=None, seconds=time.perf_counter() - t0)
    has_model = metric is not None
    message = res.reason if not has_model else f"{len(metric.images)} images, {len(metric.points3D)} points"
    info = dict(name=name, model=os.path.abspath(model_path), status=res.status, message=message,
                model_path=target if has_model else None, report=res.report(), seconds=time.perf_counter() - t0)

    def write(tmp):
        if has_model:
            svc.write_model(metric, tmp)
        with open(os.path.join(tmp, MARKER), "w") as f:
            json.dump(info, f, indent=1)

    _write_atomically(target, write)
    return {k: info[k] for k in ("status", "message", "model_path", "seconds")}


def _batch(task, kind, inputs, output_dir, client, scheduler, n_workers, retries, resume, progress, assume, settings):
    pairs = _names(inputs, kind + "s")
    output_dir = os.path.abspath(os.fspath(output_dir))
    os.makedirs(output_dir, exist_ok=True)
    results = {}
    todo = []
    for name, path in pairs:
        target = os.path.join(output_dir, name)
        done = _complete(target) if resume else None
        if done is not None:
            results[name] = BatchResult(name, path if kind == "database" else None, path if kind == "model" else None,
                                        done.get("status", "error"), done.get("model_path"), done.get("message", ""),
                                        float(done.get("seconds", 0.0)), True)
        elif kind == "database" and not os.path.isfile(path):
            results[name] = BatchResult(name, path, None, "error", None, f"no such database: {path}")
        elif kind == "model" and not os.path.isdir(path):
            results[name] = BatchResult(name, None, path, "error", None, f"no such model folder: {path}")
        else:
            todo.append((name, path, target))
    if todo:
        from dask.distributed import as_completed

        with _client(client, scheduler, n_workers) as c:
            futures = {}
            for name, path, target in todo:
                f = c.submit(task, name, os.path.abspath(path), target, assume, settings, retries=retries,
                             key=f"stratview-{kind}-{name}-{uuid.uuid4().hex[:8]}", pure=False)
                futures[f] = (name, path)
            bar = _bar(progress, len(futures), f"{kind}s")
            try:
                for f in as_completed(futures):
                    name, path = futures[f]
                    try:
                        out = f.result()
                    except Exception as exc:  # the task failed on every attempt (or its workers died)
                        out = dict(status="error", message=f"{type(exc).__name__}: {exc}", model_path=None, seconds=0.0)
                    results[name] = BatchResult(name, path if kind == "database" else None,
                                                path if kind == "model" else None, out["status"], out["model_path"],
                                                out["message"], float(out["seconds"]))
                    if bar is not None:
                        bar.update(1)
                        bar.set_postfix_str(f"{name}: {out['status']}", refresh=False)
            finally:
                if bar is not None:
                    bar.close()
    return [results[name] for name, _ in pairs]


def _bar(progress, total, unit):
    if not progress:
        return None
    from tqdm import tqdm

    return tqdm(total=total, unit=unit.rstrip("s"), desc=f"stratview batch ({unit})")


def reconstruct_many(databases, output_dir, client=None, scheduler=None, n_workers=None, assume="constant",
                     retries=2, resume=True, progress=False, **settings):
    """Reconstructs every COLMAP database (read-only) — one Dask task each — and writes the
    metric model of each to ``output_dir/<name>/`` (COLMAP binary; a failed ladder writes its
    projective reconstruction to ``output_dir/<name>/projective/``), with ``stratview.json``
    (status, message, stage report). ``databases``: paths (named after the file stem) or a dict
    name → path; ``assume`` and ``settings`` as in :func:`stratview.colmap.reconstruct`.
    Returns one :class:`BatchResult` per input, in input order."""
    return _batch(_reconstruct_task, "database", databases, output_dir, client, scheduler, n_workers, retries, resume,
                  progress, assume, settings)


def upgrade_many(models, output_dir, client=None, scheduler=None, n_workers=None, assume="constant", retries=2,
                 resume=True, progress=False, **settings):
    """Upgrades every COLMAP model folder (its metric frame discarded, as
    :func:`stratview.colmap.upgrade` does) — one Dask task each — writing the metric model to
    ``output_dir/<name>/``; otherwise as :func:`reconstruct_many`."""
    return _batch(_upgrade_task, "model", models, output_dir, client, scheduler, n_workers, retries, resume, progress,
                  assume, settings)


# ---------------------------------------------------------------- sharded index


def shard_of(name, n_shards):
    """The shard of a model: a stable hash of its name (BLAKE2b), the same on every machine."""
    if n_shards < 1:
        raise ValueError(f"n_shards must be ≥ 1, got {n_shards}")
    return int.from_bytes(hashlib.blake2b(str(name).encode(), digest_size=8).digest(), "little") % n_shards


def load_model_points(source, kind="plane", level="projective", max_corners=300, image_features="all"):
    """The points of one model: an array as is; a callable's result (called where the shard is
    built); a COLMAP model folder (its 3D points); an image (its features, plane indexes); a
    ``.npy`` file; or a text file of 'x y' / 'x y z' rows ('#' comments)."""
    import stratview as sv

    if callable(source):
        source = source()
    if isinstance(source, (str, os.PathLike)):
        path = os.fspath(source)
        if os.path.isdir(path):
            import stratview.colmap as svc

            return np.array([p.xyz for p in svc.read_model(path).points3D], float).reshape(-1, 3)
        ext = os.path.splitext(path)[1].lower()
        if ext == ".npy":
            return np.load(path)
        if ext in (".png", ".jpg", ".jpeg", ".tif", ".tiff", ".bmp", ".pgm", ".ppm"):
            if kind != "plane":
                raise ValueError(f"{path}: an image gives plane models")
            return sv.image_feature_points(path, level, image_features, max_corners=max_corners)
        try:
            return np.loadtxt(path, comments="#", ndmin=2)
        except (OSError, ValueError) as exc:
            raise ValueError(f"{path}: not a point file ({exc})") from None
    return np.asarray(source, float)


def _build_shard_task(path, kind, level, index_options, items, load_options):
    import stratview as sv

    t0 = time.perf_counter()
    index = sv.InvariantIndex(kind=kind, level=level, **index_options)
    for name, source in items:
        index.add_model(name, load_model_points(source, kind, level, **load_options))
    index.build()
    tmp = f"{path}.{uuid.uuid4().hex}.partial"
    index.save(tmp)
    os.replace(tmp, path)
    return dict(file=os.path.basename(path), models=index.num_models, codes=index.num_codes,
                memory_bytes=index.memory_bytes, seconds=time.perf_counter() - t0)


def build_sharded_index(models, output_dir, n_shards, kind="plane", level="projective", client=None, scheduler=None,
                        n_workers=None, max_corners=300, image_features="all", **index_options):
    """Builds an invariant index of ``models`` in ``n_shards`` files under ``output_dir`` (one Dask
    task per shard) and its manifest ``index.json``; returns the shard paths (for
    :class:`ShardedIndex`). ``models``: a dict name → points (arrays, callables returning them —
    called on the worker —, or paths: point files, images, COLMAP model folders) or a sequence of
    paths (named after the file stem / folder). A model's shard is :func:`shard_of` its name;
    shards that get no model are not written. ``index_options`` as in
    :class:`stratview.InvariantIndex` (``sigma``, ``structure``, ``neighbours``, ``group``)."""
    if kind not in ("plane", "space"):
        raise ValueError(f"kind must be 'plane' or 'space', got {kind!r}")
    if not isinstance(n_shards, int) or n_shards < 1:
        raise ValueError(f"n_shards must be a positive integer, got {n_shards!r}")
    if isinstance(models, dict):
        items = [(str(k), v) for k, v in models.items()]
    else:
        items = _names(models, "models")
    if not items:
        raise ValueError("build_sharded_index needs at least one model")
    if len({n for n, _ in items}) != len(items):
        raise ValueError("two models have the same name")
    output_dir = os.path.abspath(os.fspath(output_dir))
    os.makedirs(output_dir, exist_ok=True)
    groups = [[] for _ in range(n_shards)]
    for name, source in items:
        groups[shard_of(name, n_shards)].append((name, source))
    width = max(4, len(str(n_shards - 1)))
    load = dict(max_corners=max_corners, image_features=image_features)
    with _client(client, scheduler, n_workers) as c:
        futures = [(k, c.submit(_build_shard_task, os.path.join(output_dir, f"shard-{k:0{width}d}.svidx"), kind, level,
                                index_options, g, load, pure=False, retries=1))
                   for k, g in enumerate(groups) if g]
        shards = [dict(shard=k, **f.result()) for k, f in futures]
    manifest = dict(format="stratview-sharded-index", version=1, kind=kind, level=level, n_shards=n_shards,
                    hash="blake2b-64 of the model name, modulo n_shards", index_options=index_options, shards=shards)
    with open(os.path.join(output_dir, MANIFEST), "w") as f:
        json.dump(manifest, f, indent=1)
    return [os.path.join(output_dir, s["file"]) for s in shards]


class _ShardActor:
    """A shard loaded once on its worker (a Dask actor); runs the query stages on it."""

    def __init__(self, path):
        import stratview as sv

        self.index = sv.InvariantIndex.load(path)
        self.path = path

    def info(self):
        i = self.index
        return dict(path=self.path, kind=i.kind, level=i.level, sigma=i.sigma, group=i.group, neighbours=i.neighbours,
                    local_affine=i.local_affine,
                    num_models=i.num_models, num_codes=i.num_codes, memory_bytes=i.memory_bytes,
                    model_names=list(i.model_names), pid=os.getpid())

    def run(self, prepared, options):
        import stratview as sv

        r = self.index._run(prepared, sv.query_options(**options))
        return dict(status=r.status, matches=list(r.matches), hypotheses=r.hypotheses, code_hits=list(r.code_hits),
                    code_distances=[list(d) for d in r.code_distances], model_votes=list(r.model_votes),
                    query_codes=r.query_codes, candidates=r.candidates, uninformative_codes=r.uninformative_codes)


class ShardedIndex:
    """An invariant index spread over shard files (:func:`build_sharded_index`), each loaded by a
    Dask actor on a worker (round robin over the workers) that keeps it in memory.

    ``shard_paths``: the shard files, or the folder holding them with its ``index.json``.
    ``client=None`` starts a LocalCluster (one worker per core, or ``n_workers``) that
    :meth:`close` (or leaving a ``with`` block) shuts down; ``client=`` a Client or
    ``scheduler=`` an address uses that cluster (its workers must see the shard files).
    """

    def __init__(self, shard_paths, client=None, scheduler=None, n_workers=None):
        if isinstance(shard_paths, (str, os.PathLike)) and os.path.isdir(shard_paths):
            folder = os.fspath(shard_paths)
            try:
                with open(os.path.join(folder, MANIFEST)) as f:
                    manifest = json.load(f)
            except (OSError, ValueError) as exc:
                raise ValueError(f"{folder}: not a sharded index folder ({exc})") from None
            shard_paths = [os.path.join(folder, s["file"]) for s in manifest["shards"]]
        elif isinstance(shard_paths, (str, os.PathLike)):
            shard_paths = [shard_paths]
        self.shard_paths = [os.path.abspath(os.fspath(p)) for p in shard_paths]
        if not self.shard_paths:
            raise ValueError("a sharded index needs at least one shard")
        for p in self.shard_paths:
            if not os.path.isfile(p):
                raise ValueError(f"no such shard file: {p}")
        self._stack = contextlib.ExitStack()
        try:
            self.client = self._stack.enter_context(_client(client, scheduler, n_workers))
            workers = sorted(self.client.scheduler_info()["workers"])
            if not workers:
                raise ValueError("the cluster has no workers")
            futures = [self.client.submit(_ShardActor, p, actor=True, workers=[workers[k % len(workers)]],
                                          allow_other_workers=False, pure=False)
                       for k, p in enumerate(self.shard_paths)]
            self._actors = [f.result() for f in futures]
            self._futures = futures  # keep the actors alive
            self.shards = [a.info().result() for a in self._actors]
        except BaseException:
            self._stack.close()
            raise
        first = self.shards[0]
        for s in self.shards[1:]:
            for key in ("kind", "level", "sigma", "group", "neighbours", "local_affine"):
                if s[key] != first[key]:
                    raise ValueError(f"shards disagree on {key}: {first[key]!r} vs {s[key]!r} ({s['path']})")
        self.kind, self.level, self.sigma = first["kind"], first["level"], first["sigma"]
        names = [n for s in self.shards for n in s["model_names"]]
        if len(set(names)) != len(names):
            raise ValueError("a model name appears in two shards")
        self.model_names = names
        self.num_models = len(names)
        self.num_codes = sum(s["num_codes"] for s in self.shards)
        self.memory_bytes = sum(s["memory_bytes"] for s in self.shards)

    def close(self):
        self._actors, self._futures = [], []
        self._stack.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __repr__(self):
        return (f"<ShardedIndex {self.kind}/{self.level} {len(self.shard_paths)} shards, {self.num_models} models, "
                f"{self.num_codes} codes>")

    def _fan_out(self, prepared, options):
        futures = [a.run(prepared, options) for a in self._actors]
        return [f.result() for f in futures]

    def query(self, points=None, lines=None, conics=None, top_k=5, cameras=None, observations=None, views=None, F=None,
              model=None, image=None, max_corners=300, image_features="all", **options):
        """The arguments and the answer of :meth:`stratview.InvariantIndex.query`; the answer is
        the one a single index over all the shards' models gives. The query's features are
        prepared once here, then three stages run on every shard: *census* (per query code, the
        hits in its tolerance box and their distances) → the global per-code limits
        (``max_hits_per_code`` over the sum of the shards' hits, the ``max_votes_per_code``-th
        closest hit over all shards); *votes* under those limits → the global ``max_models`` most
        voted models; *full* (verification of those) → matches merged by score, accepted against
        ``accept_log_lr`` plus the log of the hypotheses scored over all shards."""
        import stratview as sv

        prepared = sv._prepare_query(self.kind, self.level, points, lines, conics, cameras, observations, views, F,
                                     model, image, max_corners, image_features)
        base = sv.query_options(top_k=top_k, **options)  # validates the options here
        opts = dict(options, top_k=top_k)
        max_models = base.max_models if base.max_models > 0 else max(4 * base.top_k, 64)
        census = self._fan_out(prepared, dict(opts, stage="census"))
        status = census[0]["status"]
        self.last_status = status
        self.last_query_codes = census[0]["query_codes"]
        self.last_candidates = 0
        self.last_uninformative_codes = 0
        if status != "ok":
            return []
        limits = []
        for c in range(len(census[0]["code_hits"])):
            hits = sum(s["code_hits"][c] for s in census)
            if base.max_hits_per_code > 0 and hits > base.max_hits_per_code:
                limits.append(-1.0)
                continue
            d = sorted(x for s in census for x in s["code_distances"][c])
            k = base.max_votes_per_code
            limits.append(d[k - 1] if 0 < k <= len(d) else math.inf)
        self.last_uninformative_codes = sum(1 for x in limits if x < 0)
        votes = self._fan_out(prepared, dict(opts, stage="votes", code_vote_limits=limits, max_models=max_models))
        ranked = sorted(((w, n) for s in votes for n, w in s["model_votes"]), key=lambda t: (-t[0], t[1]))
        if not ranked:
            return []
        cut = ranked[max_models - 1][0] if len(ranked) >= max_models else 0.0
        full = self._fan_out(prepared, dict(opts, stage="full", code_vote_limits=limits, max_models=max_models,
                                            min_vote_weight=cut))
        self.last_candidates = sum(s["candidates"] for s in full)
        hypotheses = sum(s["hypotheses"] for s in full)
        threshold = base.accept_log_lr + math.log(max(1, hypotheses))
        matches = [m._with_acceptance(m.score > threshold) for s in full for m in s["matches"]]
        matches.sort(key=lambda m: (-m.score, m.name))  # as one index orders them
        return matches[:top_k]


# ---------------------------------------------------------------- command line


def _cli_index(args):
    import stratview as sv

    if args.sub == "build":
        if (args.models is None) == (args.model_path is None):
            raise SystemExit("stratview index build: give exactly one of --models and --model_path")
        if args.model_path is not None:
            kind = args.kind or "space"
            sources = args.model_path.split(",")
        else:
            kind = args.kind or "plane"
            if os.path.isdir(args.models):
                exts = {".txt", ".npy"} | ({".png", ".jpg", ".jpeg", ".tif", ".tiff", ".bmp", ".pgm", ".ppm"}
                                           if kind == "plane" else set())
                sources = sorted(str(p) for p in pathlib.Path(args.models).iterdir() if p.suffix.lower() in exts)
            else:
                sources = args.models.split(",")
        if not sources:
            raise SystemExit("stratview index build: --models names no point file")
        opts = {k: getattr(args, k) for k in ("sigma", "structure", "neighbours", "group", "local_affine")
                if getattr(args, k) is not None}
        paths = build_sharded_index(sources, args.output, args.shards, kind=kind, level=args.level,
                                    scheduler=args.scheduler, n_workers=args.workers, max_corners=args.max_corners,
                                    image_features=args.image_features, **opts)
        with open(os.path.join(args.output, MANIFEST)) as f:
            m = json.load(f)
        print(f"sharded index: {sum(s['models'] for s in m['shards'])} models, {sum(s['codes'] for s in m['shards'])} "
              f"codes, {kind}/{args.level}, {len(paths)} of {args.shards} shards written to {args.output}")
        return 0
    # query
    with ShardedIndex(args.index, scheduler=args.scheduler, n_workers=args.workers) as index:
        kw = {}
        if args.accept_log_lr is not None:
            kw["accept_log_lr"] = args.accept_log_lr
        if args.model_path:
            import stratview.colmap as svc

            matches = index.query(model=svc.read_model(args.model_path), top_k=args.top_k, **kw)
        elif args.image:
            matches = index.query(image=args.image, top_k=args.top_k, max_corners=args.max_corners,
                                  image_features=args.image_features, **kw)
        elif args.points:
            matches = index.query(load_model_points(args.points, index.kind, index.level), top_k=args.top_k, **kw)
        else:
            raise SystemExit("stratview index query: give --points, --image or --model_path")
        for rank, m in enumerate(matches, 1):
            T = " ".join(f"{x:.6g}" for x in np.ravel(m.transform))
            print(f"{rank} {m.name} score {m.score:.2f} {'accepted' if m.accepted else 'rejected'} "
                  f"inliers {m.inliers}/{m.model_points} transform {T}")
        if not matches:
            print(f"no match ({index.last_status})")
        return 0 if any(m.accepted for m in matches) else 3


def main(argv=None):
    """``stratview batch reconstruct|upgrade …`` and ``stratview index build --shards N …`` /
    ``stratview index query --index FOLDER …`` (a sharded index)."""
    import argparse

    p = argparse.ArgumentParser(prog="stratview", description="stratview on a Dask cluster (batch, sharded index)")
    top = p.add_subparsers(dest="command", required=True)
    batch = top.add_parser("batch", help="one task per COLMAP database / model")
    bsub = batch.add_subparsers(dest="sub", required=True)
    for name, flag, hlp in (("reconstruct", "--database_paths", "COLMAP databases (read-only)"),
                            ("upgrade", "--input_paths", "COLMAP model folders")):
        b = bsub.add_parser(name)
        b.add_argument(flag, nargs="+", required=True, help=hlp)
        b.add_argument("--output_path", required=True, help="one folder per input is written under it")
        b.add_argument("--assume", default="constant", choices=["constant", "per_image", "auto"])
        b.add_argument("--scheduler", help="a Dask scheduler address (tcp://host:8786); default: a LocalCluster")
        b.add_argument("--workers", type=int, help="LocalCluster worker processes (default: one per core)")
        b.add_argument("--retries", type=int, default=2)
        b.add_argument("--no_resume", action="store_true", help="run inputs whose output is already complete again")
        b.add_argument("--quiet", action="store_true", help="no progress bar")
        b.add_argument("--camera_model", default=None,
                       help="SIMPLE_PINHOLE|PINHOLE|SIMPLE_RADIAL|RADIAL|OPENCV (default SIMPLE_RADIAL)")
    index = top.add_parser("index", help="a sharded invariant index")
    isub = index.add_subparsers(dest="sub", required=True)
    ib = isub.add_parser("build")
    ib.add_argument("--shards", type=int, required=True)
    ib.add_argument("--models", help="point files / images, comma separated, or a folder")
    ib.add_argument("--model_path", help="COLMAP model folders, comma separated (space models)")
    ib.add_argument("--output", required=True, help="the shard folder")
    ib.add_argument("--kind", choices=["plane", "space"])
    ib.add_argument("--level", default="projective", choices=["projective", "affine", "similarity"])
    ib.add_argument("--sigma", type=float)
    ib.add_argument("--structure", choices=["kdtree", "hash"])
    ib.add_argument("--neighbours", type=int)
    ib.add_argument("--group", type=int)
    ib.add_argument("--local_affine", type=int, choices=[0, 1],
                    help="projective level: 1 (default) local affine codes, 0 projective codes")
    iq = isub.add_parser("query")
    iq.add_argument("--index", required=True, help="the shard folder (with index.json)")
    iq.add_argument("--points")
    iq.add_argument("--image")
    iq.add_argument("--model_path")
    iq.add_argument("--top_k", type=int, default=5)
    iq.add_argument("--accept_log_lr", type=float)
    for q in (ib, iq):
        q.add_argument("--max_corners", type=int, default=300)
        q.add_argument("--image_features", default="all")
        q.add_argument("--scheduler")
        q.add_argument("--workers", type=int)
        q.add_argument("--quiet", action="store_true")
    args = p.parse_args(argv)
    from .demo import quiet_colmap

    quiet_colmap()
    try:
        if args.command == "index":
            return _cli_index(args)
        settings = {}
        if getattr(args, "camera_model", None):
            settings["camera_model"] = args.camera_model
        fn = reconstruct_many if args.sub == "reconstruct" else upgrade_many
        inputs = args.database_paths if args.sub == "reconstruct" else args.input_paths
        results = fn(inputs, args.output_path, scheduler=args.scheduler, n_workers=args.workers, assume=args.assume,
                     retries=args.retries, resume=not args.no_resume, progress=not args.quiet, **settings)
    except ValueError as exc:
        print(f"stratview {args.command}: {exc}", file=__import__("sys").stderr)
        return 1
    print("| input | status | model | seconds | message |\n|---|---|---|---|---|")
    for r in results:
        print(f"| {r.name} | {r.status}{' (resumed)' if r.resumed else ''} | {r.model_path or '—'} | {r.seconds:.1f} | "
              f"{r.message} |")
    ok = sum(r.status in ("ok", "near-critical") for r in results)
    print(f"{ok} of {len(results)} inputs gave a metric model")
    return 0 if ok == len(results) else 3


if __name__ == "__main__":
    raise SystemExit(main())
