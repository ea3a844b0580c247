"""stratview.distributed (issue 20): batches and a sharded index on a real dask.distributed
LocalCluster of worker processes — good and broken inputs, a worker killed mid-batch, resume,
sharded answers equal to one index's."""

from __future__ import annotations

import os
import pathlib
import shutil
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import stratview as sv

distributed = pytest.importorskip("dask.distributed", reason="dask[distributed] is installed by scripts/setup.sh")
pycolmap = pytest.importorskip("pycolmap")
import stratview.colmap as svc  # noqa: E402
import stratview.distributed as svd  # noqa: E402


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0")
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


def synthetic_database(path, seed, views=6, points=150, focal=900.0):
    db = pycolmap.Database.open(str(path))
    o = pycolmap.SyntheticDatasetOptions()
    o.num_rigs = 1
    o.num_frames_per_rig = views
    o.num_points3D = points
    o.camera_model_id = pycolmap.CameraModelId.PINHOLE
    o.camera_params = [focal, focal, 512.0, 384.0]
    pycolmap.set_random_seed(seed)
    pycolmap.synthesize_dataset(o, db)
    db.close()
    return path


def test_reconstruct_many_good_and_broken_inputs_then_resume(tmp_path, client):
    a = synthetic_database(tmp_path / "a.db", 1)
    b = synthetic_database(tmp_path / "b.db", 3, focal=1100.0)
    junk = tmp_path / "junk.db"
    junk.write_bytes(b"not a database" * 50)
    missing = tmp_path / "missing.db"
    out = tmp_path / "out"
    res = svd.reconstruct_many([a, junk, b, missing], out, client=client)
    assert [r.name for r in res] == ["a", "junk", "b", "missing"]
    by = {r.name: r for r in res}
    for name, focal in (("a", 900.0), ("b", 1100.0)):
        r = by[name]
        assert r.status in ("ok", "near-critical"), r.message
        assert r.model_path == str(out / name) and r.database == str(b if name == "b" else a) and not r.resumed
        model = svc.read_model(r.model_path)
        assert len(model.images) == 6 and len(model.points3D) >= 100
        assert abs(model.cameras[0].params[0] - focal) < 0.01 * focal
        assert (out / name / "stratview.json").exists()
    assert by["junk"].status == "error" and "database" in by["junk"].message.lower()
    assert by["missing"].status == "error" and "no such database" in by["missing"].message
    assert not (out / "junk").exists() and not [p for p in os.listdir(out) if p.endswith(".partial")]
    # The databases were only read.
    assert svc.read_database(a).images
    # A rerun skips the complete outputs and runs the failed inputs again.
    stamp = (out / "a" / "stratview.json").stat().st_mtime_ns
    again = svd.reconstruct_many([a, junk, b], out, client=client)
    assert [r.resumed for r in again] == [True, False, True]
    assert [r.status for r in again] == [by["a"].status, "error", by["b"].status]
    assert (out / "a" / "stratview.json").stat().st_mtime_ns == stamp
    assert again[0].model_path == by["a"].model_path


def test_a_killed_worker_loses_nothing(tmp_path):
    dbs = {f"db{i}": synthetic_database(tmp_path / f"db{i}.db", 1 + i, views=16, points=500) for i in range(4)}
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0")
    c = distributed.Client(cluster)
    try:
        pids = c.run(os.getpid)
        results, errors = [], []

        def run():
            try:
                results.extend(svd.reconstruct_many(dbs, tmp_path / "out", client=c))
            except Exception as exc:  # pragma: no cover - reported by the assertion below
                errors.append(exc)

        t = threading.Thread(target=run)
        t.start()
        victim = None
        deadline = time.time() + 120
        while victim is None and time.time() < deadline:  # a worker with a task running
            busy = [w for w, keys in c.processing().items() if keys and w in pids]
            if busy:
                victim = busy[0]
            else:
                time.sleep(0.05)
        assert victim is not None, "no task ever ran"
        time.sleep(0.3)  # mid-task
        os.kill(pids[victim], signal.SIGKILL)
        t.join(600)
        assert not t.is_alive() and not errors, errors
        assert sorted(r.name for r in results) == sorted(dbs)
        assert all(r.status in ("ok", "near-critical") for r in results), [(r.name, r.status, r.message) for r in results]
        assert all((tmp_path / "out" / n / "cameras.bin").exists() for n in dbs)
        assert pids[victim] not in c.run(os.getpid).values()  # the nanny started a new worker process
    finally:
        c.close()
        cluster.close()


def test_upgrade_many_of_colmap_models(tmp_path, client):
    models = {}
    for i, f in enumerate((800.0, 1000.0)):
        o = pycolmap.SyntheticDatasetOptions()
        o.num_frames_per_rig = 7
        o.num_points3D = 200
        o.camera_model_id = pycolmap.CameraModelId.SIMPLE_PINHOLE
        o.camera_params = [f, 512.0, 384.0]
        pycolmap.set_random_seed(30 + i)
        rec = pycolmap.synthesize_dataset(o)
        folder = tmp_path / f"model{i}" / "sparse" / "0"
        folder.mkdir(parents=True)
        rec.write_binary(str(folder))
        models[f"scene{i}"] = folder
    (tmp_path / "empty").mkdir()
    # Through the scheduler's address, as on a cluster started elsewhere.
    res = svd.upgrade_many({**models, "empty": tmp_path / "empty"}, tmp_path / "out", scheduler=client.scheduler.address)
    for r, f in zip(res, (800.0, 1000.0)):
        assert r.status in ("ok", "near-critical"), r.message
        model = svc.read_model(r.model_path)
        assert abs(model.cameras[0].params[0] - f) < 0.01 * f and r.model == str(models[r.name])
    assert res[2].status == "error" and res[2].model_path is None
    # Paths alone: named after their folders, the parents join where names would collide.
    names = [n for n, _ in svd._names(list(models.values()), "models")]
    assert len(set(names)) == 2 and all(n.endswith("sparse_0") for n in names)


def pattern(g, n=25):
    return g.uniform(0, 1000, (n, 2))


def perspective_view(g, model, sigma=0.5, clutter=0.3, occlusion=0.2, perspective=True):
    th, s = g.uniform(-0.5, 0.5), g.uniform(0.7, 1.3)
    H = np.array([[s * np.cos(th), -s * np.sin(th), 30], [s * np.sin(th), s * np.cos(th), -20],
                  [2e-4, -1e-4, 1] if perspective else [0, 0, 1]])
    keep = g.uniform(size=len(model)) >= occlusion
    y = np.c_[model[keep], np.ones(keep.sum())] @ H.T
    q = y[:, :2] / y[:, 2:] + g.normal(0, sigma, (keep.sum(), 2))
    q = np.vstack([q, g.uniform(q.min(0), q.max(0), (int(clutter * len(model)), 2))])
    return g.permutation(q)


def same_answers(a, b):
    assert [m.name for m in a] == [m.name for m in b]
    for x, y in zip(a, b):
        assert x.score == pytest.approx(y.score, rel=1e-12, abs=1e-12)
        assert (x.accepted, x.inliers, x.model_points, x.votes) == (y.accepted, y.inliers, y.model_points, y.votes)
        np.testing.assert_allclose(x.transform, y.transform, rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("level", ["projective", "affine"])
def test_sharded_index_answers_what_one_index_answers(tmp_path, client, level):
    g = np.random.default_rng(5)
    models = {f"m{i:02d}": pattern(g) for i in range(40)}
    one = sv.InvariantIndex(kind="plane", level=level, sigma=0.5, group=6 if level == "projective" else 5)
    for n, p in models.items():
        one.add_model(n, points=p)
    one.build()
    paths = svd.build_sharded_index(models, tmp_path / "shards", 3, kind="plane", level=level, client=client, sigma=0.5,
                                    group=6 if level == "projective" else 5)
    assert 1 < len(paths) <= 3
    with svd.ShardedIndex(tmp_path / "shards", client=client) as sharded:
        assert sharded.num_models == 40 and sharded.num_codes == one.num_codes
        assert sorted(sharded.model_names) == sorted(models)
        queries = [perspective_view(g, models[f"m{k:02d}"], perspective=level == "projective") for k in (3, 17, 29, 38)]
        queries.append(g.uniform(0, 1000, (25, 2)))  # no model
        found = 0
        for q in queries:
            # Defaults, and limits that bind (few votes per code, few models verified, few hits
            # per code): the global limits of the three stages make the shards answer as one.
            for opts in ({}, dict(max_votes_per_code=3, max_models=4), dict(max_hits_per_code=20, max_models=2)):
                a = one.query(points=q, top_k=4, **opts)
                b = sharded.query(points=q, top_k=4, **opts)
                same_answers(a, b)
                assert sharded.last_status == one.last_status
                assert sharded.last_uninformative_codes == one.last_uninformative_codes
                if not opts:
                    found += bool(a and a[0].accepted)
        assert found >= 3
        assert not any(m.accepted for m in one.query(points=queries[-1]))
        # Too few points: the same status, nothing looked up.
        assert sharded.query(points=queries[0][:3]) == [] and one.query(points=queries[0][:3]) == []
        assert "too few" in sharded.last_status and sharded.last_status == one.last_status
        with pytest.raises(ValueError):
            sharded.query(points=queries[0], no_such_option=1)
        with pytest.raises(ValueError):
            sharded.query(points=queries[0], top_k=0)
    # The manifest, and a model's shard from its name alone.
    assert (tmp_path / "shards" / "index.json").exists()
    for n in models:
        assert svd.shard_of(n, 3) == svd.shard_of(n, 3) < 3
    loaded = [sv.InvariantIndex.load(p) for p in paths]
    for p, idx in zip(paths, loaded):
        k = int(pathlib.Path(p).stem.split("-")[1])
        assert all(svd.shard_of(n, 3) == k for n in idx.model_names)


def test_sharded_space_index_matches_one_index(tmp_path, client):
    g = np.random.default_rng(7)
    models = {f"s{i}": g.uniform(-1, 1, (30, 3)) * g.uniform(0.5, 1, 3) for i in range(12)}
    one = sv.InvariantIndex(kind="space", level="similarity", sigma=0.5)
    for n, p in models.items():
        one.add_model(n, points=p)
    one.build()
    # Models given as files, loaded where the shard is built.
    files = {}
    for n, p in models.items():
        files[n] = tmp_path / f"{n}.txt"
        np.savetxt(files[n], p)
    svd.build_sharded_index(files, tmp_path / "shards", 2, kind="space", level="similarity", client=client, sigma=0.5)
    K = np.array([[1000, 0, 320], [0, 1000, 240], [0, 0, 1.0]])
    cams = []
    for c in (np.array([0.3, 0.1, -6.0]), np.array([2.5, -0.2, -5.5])):
        z = -c / np.linalg.norm(c)
        x = np.cross([0, 1, 0], z)
        x /= np.linalg.norm(x)
        R = np.array([x, np.cross(z, x), z])
        cams.append(K @ np.hstack([R, (-R @ c)[:, None]]))
    X = np.vstack([models["s4"][:25], g.uniform(-1.2, 1.2, (6, 3))])
    obs = [(np.c_[X, np.ones(len(X))] @ P.T)[:, :2] / (np.c_[X, np.ones(len(X))] @ P.T)[:, 2:]
           + g.normal(0, 0.5, (len(X), 2)) for P in cams]
    with svd.ShardedIndex(tmp_path / "shards", client=client) as sharded:
        a = one.query(points=X, cameras=cams, observations=obs, top_k=3)
        b = sharded.query(points=X, cameras=cams, observations=obs, top_k=3)
        same_answers(a, b)
        assert a and a[0].name == "s4" and a[0].accepted


def test_bad_input_is_a_clear_error(tmp_path, client):
    with pytest.raises(ValueError):
        svd.build_sharded_index({"a": np.zeros((10, 2))}, tmp_path / "x", 0, client=client)
    with pytest.raises(ValueError):
        svd.build_sharded_index({}, tmp_path / "x", 2, client=client)
    with pytest.raises(ValueError):
        svd.build_sharded_index({"a": np.zeros((10, 2))}, tmp_path / "x", 2, kind="volume", client=client)
    with pytest.raises(ValueError):
        svd.ShardedIndex([tmp_path / "none.svidx"], client=client)
    with pytest.raises(ValueError):
        svd.ShardedIndex(tmp_path, client=client)  # a folder without index.json
    with pytest.raises(ValueError):
        svd.reconstruct_many(str(tmp_path / "a.db"), tmp_path / "out", client=client)  # one path, not a list
    with pytest.raises(ValueError):
        svd.reconstruct_many([tmp_path / "x" / "a.db", tmp_path / "x" / "a.db"], tmp_path / "out", client=client)
    with pytest.raises(ValueError):
        sv.query_options(detection_probability=1.0)  # would reach log(0)
    with pytest.raises(ValueError):
        sv.query_options(stage="everything")
    # A bad model inside a shard fails its build with the model's error.
    with pytest.raises(Exception, match="point"):
        svd.build_sharded_index({"a": np.zeros((3, 2))}, tmp_path / "y", 1, client=client)
    # Matches survive pickling (they come back from the workers).
    import pickle

    idx = sv.InvariantIndex(kind="plane", level="affine", sigma=0.5)
    g = np.random.default_rng(1)
    m = pattern(g)
    idx.add_model("m", points=m).build()
    res = idx.query(points=m + g.normal(0, 0.3, m.shape))
    back = pickle.loads(pickle.dumps(res))
    same_answers(res, back)


def stratview_exe():
    exe = shutil.which("stratview") or str(pathlib.Path(sys.prefix) / "bin" / "stratview")
    if not os.path.exists(exe):
        pytest.skip("the stratview executable is installed by `pip install .`")
    return exe


def test_cli_batch_and_sharded_index(tmp_path):
    exe = stratview_exe()
    env = dict(os.environ, STRATVIEW_PYTHON=sys.executable)
    a = synthetic_database(tmp_path / "a.db", 5)
    junk = tmp_path / "junk.db"
    junk.write_bytes(b"x" * 100)
    out = subprocess.run([exe, "batch", "reconstruct", "--database_paths", str(a), str(junk), "--output_path",
                          str(tmp_path / "out"), "--workers", "2", "--quiet"], capture_output=True, text=True, env=env,
                         timeout=600)
    assert out.returncode == 3, out.stdout + out.stderr  # one input gave no model
    assert "| a | ok" in out.stdout or "| a | near-critical" in out.stdout, out.stdout
    assert "| junk | error" in out.stdout and "1 of 2 inputs gave a metric model" in out.stdout
    assert (tmp_path / "out" / "a" / "cameras.bin").exists()
    # A sharded index from point files, queried through its folder.
    g = np.random.default_rng(9)
    (tmp_path / "models").mkdir()
    models = [pattern(g) for _ in range(8)]
    for i, m in enumerate(models):
        np.savetxt(tmp_path / "models" / f"m{i}.txt", m)
    out = subprocess.run([exe, "index", "build", "--shards", "2", "--models", str(tmp_path / "models"), "--output",
                          str(tmp_path / "idx"), "--level", "affine", "--sigma", "0.5", "--workers", "1"],
                         capture_output=True, text=True, env=env, timeout=600)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "8 models" in out.stdout
    q = models[5] @ np.array([[0.9, 0.2], [-0.1, 1.1]]).T + [5, 7] + g.normal(0, 0.3, models[5].shape)
    np.savetxt(tmp_path / "q.txt", q)
    out = subprocess.run([exe, "index", "query", "--index", str(tmp_path / "idx"), "--points", str(tmp_path / "q.txt"),
                          "--workers", "1"], capture_output=True, text=True, env=env, timeout=600)
    assert out.returncode == 0, out.stdout + out.stderr
    assert out.stdout.splitlines()[0].startswith("1 m5 ") and "accepted" in out.stdout.splitlines()[0]
