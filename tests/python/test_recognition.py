"""InvariantIndex (issue 7; seed 001 §8) from Python: build, query, persist, bad input."""

import numpy as np
import pytest

import stratview as sv


def pattern(g, n=40):
    return g.uniform(0, 640, (n, 2)) * [1, 0.75]


def view(g, model, level, sigma=0.5, clutter=0.2, occlusion=0.2):
    th, s = g.uniform(-0.5, 0.5), g.uniform(0.7, 1.3)
    H = np.array([[s * np.cos(th), -s * np.sin(th), g.uniform(-50, 50)],
                  [s * np.sin(th), s * np.cos(th), g.uniform(-50, 50)], [0, 0, 1]])
    if level == "affine":
        H[0, 1] += 0.3
    if level == "projective":
        H = np.array([[1, 0, 0], [0, 1, 0], [g.uniform(-4e-4, 4e-4), g.uniform(-4e-4, 4e-4), 1]]) @ H
    keep = g.uniform(size=len(model)) >= occlusion
    y = (H @ np.c_[model[keep], np.ones(keep.sum())].T).T
    q = y[:, :2] / y[:, 2:] + g.normal(0, sigma, (keep.sum(), 2))
    lo, hi = q.min(0), q.max(0)
    q = np.vstack([q, g.uniform(lo, hi, (int(clutter * len(model)), 2))])
    return g.permutation(q), H


@pytest.mark.parametrize("level,structure", [("affine", "kdtree"), ("similarity", "hash"), ("projective", "kdtree")])
def test_index_recognises_models_and_round_trips(tmp_path, level, structure):
    g = np.random.default_rng(3)
    models = [pattern(g) for _ in range(20)]
    idx = sv.InvariantIndex(kind="plane", level=level, sigma=0.5, structure=structure)
    for i, m in enumerate(models):
        idx.add_model(f"m{i}", points=m)
    idx.build()
    assert idx.num_models == 20 and idx.num_codes > 20 * 40 and idx.memory_bytes > 0
    full = level != "projective"  # the 2-dof projective code is only asserted without clutter
    correct = 0
    for t in range(8):
        k = int(g.integers(20))
        q, H = view(g, models[k], level, clutter=0.2 if full else 0.0, occlusion=0.2 if full else 0.0)
        res = idx.query(points=q, top_k=3)
        if res and res[0].name == f"m{k}" and res[0].accepted:
            correct += 1
            # The transform maps the model where the view put it (to the noise level).
            m = np.c_[models[k], np.ones(len(models[k]))].T
            a, b = res[0].transform @ m, H @ m
            assert np.median(np.linalg.norm(a[:2] / a[2] - b[:2] / b[2], axis=0)) < 1.0
    assert correct >= 7
    path = tmp_path / "models.svx"
    idx.save(path)
    back = sv.InvariantIndex.load(path)
    assert back.num_codes == idx.num_codes and back.model_names == idx.model_names and back.level == level
    q, _ = view(g, models[4], level, clutter=0.0, occlusion=0.0)
    a, b = idx.query(points=q), back.query(points=q)
    assert [m.name for m in a] == [m.name for m in b] and a[0].score == b[0].score
    # Clutter alone is not accepted.
    assert not any(m.accepted for m in idx.query(points=pattern(g, 50)))


def test_index_bad_input_and_corrupted_files(tmp_path):
    with pytest.raises(ValueError):
        sv.InvariantIndex(kind="space")
    with pytest.raises(ValueError):
        sv.InvariantIndex(level="euclidean")
    with pytest.raises(ValueError):
        sv.InvariantIndex(structure="btree")
    idx = sv.InvariantIndex(level="affine")
    with pytest.raises(ValueError):
        idx.build()  # empty
    with pytest.raises(ValueError):
        idx.add_model("tiny", points=np.zeros((3, 2)))
    with pytest.raises(ValueError):
        idx.add_model("lines", lines=np.zeros((5, 3)))
    g = np.random.default_rng(1)
    idx.add_model("a", points=pattern(g))
    with pytest.raises(ValueError):
        idx.add_model("a", points=pattern(g))
    with pytest.raises(ValueError):
        idx.query(points=pattern(g))  # not built
    idx.build()
    assert idx.query(points=pattern(g, 3)) == [] and idx.last_status.startswith("too few")
    with pytest.raises(ValueError):
        idx.query(points=np.zeros((10, 3)))
    path = tmp_path / "i.svx"
    idx.save(path)
    data = path.read_bytes()
    for broken in (data[:10], data[: len(data) // 2], data[:-1], data[:100] + bytes([data[100] ^ 1]) + data[101:]):
        path.write_bytes(broken)
        with pytest.raises(ValueError):
            sv.InvariantIndex.load(path)
    path.write_bytes(data[:8] + bytes([9, 0, 0, 0]) + data[12:])
    with pytest.raises(ValueError, match="version"):
        sv.InvariantIndex.load(path)
    with pytest.raises(ValueError):
        sv.InvariantIndex.load(tmp_path / "missing.svx")


def test_group_codes_are_invariant_and_labelling_free():
    g = np.random.default_rng(2)
    p = g.uniform(-1, 1, (5, 2))
    A = np.array([[1.3, 0.4], [-0.2, 0.8]])
    for level, T in [("affine", lambda x: x @ A.T + [3, 1]), ("similarity", lambda x: 2 * x @ np.array([[0.6, -0.8], [0.8, 0.6]]).T)]:
        c, order = sv.group_code(p, level)
        c2, order2 = sv.group_code(T(p)[::-1], level)
        assert np.allclose(c, c2, atol=1e-12)
        assert [4 - i for i in order2] == order  # the canonical labelling follows the points
    H = np.array([[1, 0.2, 0.1], [0.1, 1, 0.3], [0.2, 0.1, 1]])
    y = (H @ np.c_[p, np.ones(5)].T).T
    assert np.allclose(sv.group_code(p)[0], sv.group_code(y[:, :2] / y[:, 2:])[0], atol=1e-9)
