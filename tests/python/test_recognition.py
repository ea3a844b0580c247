"""InvariantIndex (issue 7; seed 001 §8) from Python: build, query, persist, bad input."""

import pickle

import numpy as np
import pytest

import stratview as sv
from stratview import render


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


@pytest.mark.parametrize("level,structure,group", [("affine", "kdtree", None), ("similarity", "hash", None),
                                                   ("projective", "kdtree", None), ("projective", "kdtree", 5)])
def test_index_recognises_models_and_round_trips(tmp_path, level, structure, group):
    g = np.random.default_rng(3)
    models = [pattern(g) for _ in range(20)]
    idx = sv.InvariantIndex(kind="plane", level=level, sigma=0.5, structure=structure, group=group)
    for i, m in enumerate(models):
        idx.add_model(f"m{i}", points=m)
    idx.build()
    assert idx.group == (group or (6 if level == "projective" else 5))
    assert idx.num_models == 20 and idx.num_codes > 20 * 40 and idx.memory_bytes > 0
    full = idx.group == 6 or level != "projective"  # the 2-dof 5-point projective code: asserted without clutter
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
    assert back.group == idx.group
    q, _ = view(g, models[4], level, clutter=0.0, occlusion=0.0)
    a, b = idx.query(points=q), back.query(points=q)
    assert [m.name for m in a] == [m.name for m in b] and a[0].score == b[0].score
    # Clutter alone is not accepted.
    assert not any(m.accepted for m in idx.query(points=pattern(g, 50)))


def test_index_bad_input_and_corrupted_files(tmp_path):
    with pytest.raises(ValueError):
        sv.InvariantIndex(kind="volume")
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


@pytest.mark.parametrize("structure", ["kdtree", "hash"])
def test_raw_look_ups_are_exact_and_uninformative_codes_are_skipped(structure):
    g = np.random.default_rng(8)
    idx = sv.InvariantIndex(level="affine", sigma=0.5, structure=structure)
    for i in range(10):
        idx.add_model(f"m{i}", points=pattern(g))
    idx.build()
    codes = np.array([idx.stored_code(i) for i in range(idx.num_codes)])
    span = codes.max(0) - codes.min(0)
    for t in range(30):
        c = codes[g.integers(len(codes))] + g.normal(0, 0.01, codes.shape[1]) * span
        tol = span * 10 ** g.uniform(-2, -0.5)
        want = np.flatnonzero(np.all(np.abs(codes - c) <= tol, axis=1))
        got = np.sort(idx.candidates(c, tol))
        assert np.array_equal(got, want)
        closest = idx.candidates(c, tol, closest=3)
        d = (((codes[want] - c) / tol) ** 2).sum(1)
        assert np.allclose((((codes[closest] - c) / tol) ** 2).sum(1), np.sort(d)[:3], rtol=1e-5)
        if len(want) > 5:
            assert len(idx.candidates(c, tol, max_hits=5)) == 0
        lo, hi = c - tol * g.uniform(0.2, 1, len(c)), c + tol * g.uniform(0.2, 1, len(c))
        want = np.flatnonzero(np.all((codes >= lo) & (codes <= hi), axis=1))
        assert np.array_equal(np.sort(idx.candidates_in_box(c, lo, hi)), want)
    with pytest.raises(ValueError):
        idx.candidates(codes[0][:3], span[:3])
    with pytest.raises(ValueError):
        idx.stored_code(idx.num_codes)
    # Codes whose (here huge) tolerance boxes hold more than max_hits_per_code codes cast no votes.
    q, _ = view(g, pattern(g), "affine", clutter=0.0, occlusion=0.0)
    assert idx.query(points=q, tolerance_sigmas=1e4, max_hits_per_code=1) == []
    assert idx.last_uninformative_codes == idx.last_query_codes > 0 and idx.last_candidates == 0


def test_group_code_boxes_hold_the_codes_of_noisy_views():
    # The box a query casts: each unsorted value's ±kσ interval, sorted end by end; it holds the
    # exact code of noisy perspective views at least as often as the sorted code's covariance box.
    g = np.random.default_rng(12)
    H = np.array([[0.9, 0.1, 20], [-0.1, 1.0, 5], [3e-4, -2e-4, 1]])
    held = {}
    for level in ("projective", "affine"):
        n = k = 0
        while n < 200:
            p = g.uniform(0, 200, (5, 2))
            y = (H @ np.c_[p, np.ones(5)].T).T
            y = y[:, :2] / y[:, 2:]
            try:
                truth, _ = sv.group_code(y, level)
                code, lo, hi = sv.group_code_box(y + g.normal(0, 0.5, y.shape), level, sigma=0.5, sigmas=3.5)
            except ValueError:
                continue
            assert np.all(lo <= code) and np.all(code <= hi)
            n += 1
            k += np.all((truth >= lo) & (truth <= hi))
        held[level] = k / n
    assert held["projective"] >= 0.95 and held["affine"] >= 0.97, held
    with pytest.raises(ValueError):
        sv.group_code_box(np.zeros((4, 2)), "affine", 0.5)
    with pytest.raises(ValueError):
        sv.group_code_box(g.uniform(0, 1, (5, 2)), "affine", sigma=0.0)


def test_six_point_group_codes():
    g = np.random.default_rng(21)
    p = g.uniform(0, 100, (6, 2))
    H = np.array([[1, 0.2, 0.1], [0.1, 1, 0.3], [2e-3, 1e-3, 1]])
    y = (H @ np.c_[p, np.ones(6)].T).T
    c, order = sv.group_code(p, "projective")
    c2, order2 = sv.group_code((y[:, :2] / y[:, 2:])[::-1], "projective")
    assert len(c) == 30 and np.allclose(c, c2, atol=1e-9)
    assert [5 - i for i in order2] == order
    assert len(sv.group_code(p, "affine")[0]) == 20 and len(sv.group_code(p, "similarity")[0]) == 15
    code, lo, hi = sv.group_code_box(p, "projective", sigma=0.5)
    assert len(lo) == 30 and np.all(lo <= code) and np.all(code <= hi)
    with pytest.raises(ValueError):
        sv.InvariantIndex(level="affine", group=4)
    with pytest.raises(ValueError):
        sv.InvariantIndex(kind="space", group=5)
    with pytest.raises(ValueError):
        sv.group_code(g.uniform(0, 1, (7, 2)))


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


# ---------------------------------------------------------------- space models


def look_at(K, c):
    z = -c / np.linalg.norm(c)
    x = np.cross([0, 1, 0], z)
    x /= np.linalg.norm(x)
    R = np.array([x, np.cross(z, x), z])
    return K @ np.hstack([R, (-R @ c)[:, None]])


def two_views(g, X, sigma):
    K = np.array([[1000, 0, 320], [0, 1000, 240], [0, 0, 1.0]])
    cams = [look_at(K, np.array([g.uniform(-1, 1), g.uniform(-0.5, 0.5), -6.0])),
            look_at(K, np.array([g.uniform(2, 3), g.uniform(-0.5, 0.5), -5.5]))]
    obs = []
    for P in cams:
        y = np.c_[X, np.ones(len(X))] @ P.T
        obs.append(y[:, :2] / y[:, 2:] + g.normal(0, sigma, (len(X), 2)))
    return cams, obs


# Projective: local affine codes (the default) at σ 0.5 px; the projective codes at 0.05 px.
@pytest.mark.parametrize("level,sigma,local", [("similarity", 0.5, None), ("affine", 0.05, None),
                                               ("projective", 0.5, None), ("projective", 0.05, False)])
def test_space_index_recognises_structures_from_two_views(tmp_path, level, sigma, local):
    g = np.random.default_rng(7)
    models = [g.uniform(-1, 1, (40, 3)) * g.uniform(0.5, 1, 3) for _ in range(20)]
    idx = sv.InvariantIndex(kind="space", level=level, sigma=sigma, local_affine=local)
    assert idx.local_affine == (level == "projective" and local is None)
    for i, m in enumerate(models):
        idx.add_model(f"s{i}", points=m)
    idx.build()
    assert idx.kind == "space" and idx.neighbours == 7 and idx.num_codes > 20 * 40
    correct = 0
    for t in range(4):
        k = int(g.integers(20))
        keep = g.uniform(size=40) >= 0.2
        X = np.vstack([models[k][keep], g.uniform(-1.2, 1.2, (8, 3))])  # occlusion + clutter
        cams, obs = two_views(g, X, sigma)
        if level == "projective":
            res = idx.query(views=(obs[0], obs[1]), top_k=3)  # F from the matches, P1 = [I | 0]
        else:
            # A reconstruction known up to the level: the true one moved by a map of the level.
            T = np.eye(4)
            T[:3, :3] = g.normal(size=(3, 3)) if level == "affine" else 2.0 * np.linalg.qr(g.normal(size=(3, 3)))[0]
            T[:3, 3] = g.normal(size=3)
            Xq = (np.c_[X, np.ones(len(X))] @ T.T)[:, :3]
            Ti = np.linalg.inv(T)
            res = idx.query(points=Xq, cameras=[P @ Ti for P in cams], observations=obs, top_k=3)
        assert idx.last_status == "ok"
        if res and res[0].name == f"s{k}" and res[0].accepted:
            correct += 1
            # The reported camera projects the model onto the first view.
            y = np.c_[models[k], np.ones(40)] @ res[0].transform.T
            y = y[:, :2] / y[:, 2:]
            truth = np.c_[models[k], np.ones(40)] @ cams[0].T
            assert np.median(np.linalg.norm(y - truth[:, :2] / truth[:, 2:], axis=1)) < 3 * sigma + 1
            assert res[0].transform.shape == (3, 4) and res[0].transform3d.shape == (4, 4)
        assert not any(m.accepted for m in res[1:])
    assert correct >= 3
    path = tmp_path / "space.svx"
    idx.save(path)
    back = sv.InvariantIndex.load(path)
    assert back.kind == "space" and back.level == level and back.num_codes == idx.num_codes
    assert back.local_affine == idx.local_affine


def test_space_index_bad_input():
    g = np.random.default_rng(8)
    idx = sv.InvariantIndex(kind="space", level="similarity")
    with pytest.raises(ValueError):
        idx.add_model("flat", points=g.uniform(size=(10, 2)))
    with pytest.raises(ValueError):
        idx.add_model("few", points=g.uniform(size=(5, 3)))
    idx.add_model("a", points=g.uniform(size=(20, 3)))
    idx.build()
    X = g.uniform(size=(20, 3))
    cams, obs = two_views(g, X, 0.5)
    with pytest.raises(ValueError):
        idx.query(points=X)  # no cameras
    with pytest.raises(ValueError):
        idx.query(points=X, cameras=cams, observations=obs[:1])  # one list for two cameras
    with pytest.raises(ValueError):
        idx.query(points=X, cameras=cams, observations=[obs[0], obs[1][:-1]])
    with pytest.raises(ValueError):
        idx.query(views=(obs[0], obs[1]))  # two views give a projective frame, not a similarity one
    nan = np.full_like(obs[1], np.nan)
    assert idx.query(points=X, cameras=cams, observations=[obs[0], nan]) == []
    assert idx.last_status.startswith("too few")
    with pytest.raises(ValueError):
        sv.InvariantIndex(kind="space").add_model("x", points=g.uniform(size=(10, 3)), lines=np.zeros((4, 6)))
    with pytest.raises(ValueError):
        sv.two_view_reconstruction(np.zeros((10, 2)), np.zeros((9, 2)))


VGG_STRUCTURES = ["Merton-College-I", "Merton-College-II", "Corridor"]


def vgg_space_index(shared_data, level, sigma=1.0):
    """The VGG structures (p3d) and 6 random distractor structures of the same extent in a space
    index at ``level`` (σ = 1 px unless given): ``(datasets, index)``."""
    ds = {n: sv.load_vgg_dataset(str(shared_data / "vgg" / n)) for n in VGG_STRUCTURES}
    g = np.random.default_rng(5)
    idx = sv.InvariantIndex(kind="space", level=level, sigma=sigma)
    for n, d in ds.items():
        idx.add_model(n, points=d.points)
    for k in range(6):
        d = ds[VGG_STRUCTURES[k % 3]]
        idx.add_model(f"distractor{k}", points=d.points.mean(0) + d.points.std(0) * g.uniform(-1.7, 1.7, (300, 3)))
    idx.build()
    return ds, idx


def vgg_pair(d, a, b):
    """The corners of views a and b matched by the VGG point tracks: (x1, x2), each (N, 2)."""
    both = [p for p, t in enumerate(d.tracks) if t[a] >= 0 and t[b] >= 0]
    return (np.array([d.corners[a][d.tracks[p][a]] for p in both]),
            np.array([d.corners[b][d.tracks[p][b]] for p in both]))


def vgg_rank(name, views, n_points, res):
    """The rank of ``name`` among the matches (None when absent), printed with the top three."""
    names = [m.name for m in res]
    rank = names.index(name) + 1 if name in names else None
    print(name, views, "points", n_points, "rank", rank, [(m.name, round(m.score, 1), m.accepted, m.inliers) for m in res[:3]])
    return rank


def test_vgg_structures_recognised_from_their_images(shared_data):
    """Real data: the VGG 3D structures (p3d) as space models among random distractor
    structures of the same extent; each queried with its own metric two-view reconstruction
    (VGG cameras, corner matches of the views, σ = 1 px). Ranks and scores are printed; the
    Merton sets must come first and be accepted, no distractor may be accepted."""
    ds, idx = vgg_space_index(shared_data, "similarity")
    for n, (a, b) in [("Merton-College-I", (0, 1)), ("Merton-College-II", (0, 1)), ("Corridor", (0, 4))]:
        d = ds[n]
        x1, x2 = vgg_pair(d, a, b)
        P = [d.cameras[a], d.cameras[b]]
        X = np.array([sv.triangulate(P, [np.r_[u, 1], np.r_[v, 1]]) for u, v in zip(x1, x2)]).reshape(-1, 4)
        res = idx.query(points=X, cameras=P, observations=[x1, x2], query_neighbours=6)
        rank = vgg_rank(n, (a, b), len(x1), res)
        assert not any(m.accepted for m in res if m.name.startswith("distractor"))
        if n.startswith("Merton"):
            assert rank == 1 and res[0].accepted and res[0].inliers > 0.5 * len(x1)


def test_the_corridor_is_recognised_from_two_forward_moving_views_at_its_corners_noise(shared_data):
    """The VGG Corridor from views 0 and 4 (forward motion: both epipoles inside the images) at
    the corners' own noise (σ = 0.35 px: the p3d points reprojected, median 0.28–0.42 px), the
    points triangulated by least squares on the reprojection error: found at rank 1 and accepted.
    The query's tolerances are the covariance of that estimate — the linear triangulation's,
    propagated before, was 3–6× wider under forward motion and left nothing informative."""
    ds, idx = vgg_space_index(shared_data, "similarity", sigma=0.35)
    d = ds["Corridor"]
    x1, x2 = vgg_pair(d, 0, 4)
    P = [d.cameras[0], d.cameras[4]]
    X = np.array([sv.triangulate(P, [np.r_[u, 1], np.r_[v, 1]], refine=True) for u, v in zip(x1, x2)]).reshape(-1, 4)
    res = idx.query(points=X, cameras=P, observations=[x1, x2], query_neighbours=6)
    rank = vgg_rank("Corridor", (0, 4), len(x1), res)
    assert rank == 1 and res[0].accepted, [(m.name, m.score, m.accepted) for m in res]
    assert not any(m.accepted for m in res[1:])


def test_vgg_structures_recognised_at_the_projective_level_from_two_uncalibrated_views(shared_data):
    """The projective case: only the corners matched between two views are given (F by the
    eight-point algorithm, P1 = [I | 0]; no camera, no calibration). Local affine codes (the
    default): the façades' flat groups by the plane codes of the first image, the others in the
    first camera's inverse-depth frame. Merton I and II must come first and be accepted from both
    pairs of views; no other model may be accepted (the Corridor — forward motion, groups a few
    pixels across at its far end — is not found: printed, see benchmarks/results/recognition.md)."""
    ds, idx = vgg_space_index(shared_data, "projective")
    assert idx.local_affine
    for n, (a, b) in [("Merton-College-I", (0, 1)), ("Merton-College-I", (0, 2)), ("Merton-College-II", (0, 1)),
                      ("Merton-College-II", (0, 2)), ("Corridor", (0, 4))]:
        x1, x2 = vgg_pair(ds[n], a, b)
        res = idx.query(views=(x1, x2), query_neighbours=6)
        rank = vgg_rank(n, (a, b), len(x1), res)
        assert not any(m.accepted for m in res if m.name != n)
        if n.startswith("Merton"):
            assert rank == 1 and res[0].accepted and res[0].inliers > 0.5 * len(x1)


# ---------------------------------------------------------------- images (stratview::vision corners)


def polygon_image(polys, H=np.eye(3)):
    return render.shape_image(polys, (), H, supersample=2)


def random_polygons(g, n=10):
    """Rotated rectangles and right triangles (well-defined corners of 90° and 30–60°)."""
    polys = []
    for _ in range(n):
        c = g.uniform([80, 80], [560, 400])
        th = g.uniform(0, np.pi)
        R = np.array([[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]])
        a, b = g.uniform(14, 34, 2)
        P = np.array([[-a, -b], [a, -b], [a, b], [-a, b]]) if g.uniform() < 0.6 else np.array([[-a, -b], [a, -b], [-a, b]])
        polys.append(c + P @ R.T)
    return polys


def test_detect_corners_finds_polygon_vertices():
    g = np.random.default_rng(11)
    polys = random_polygons(g, 6)
    c = sv.detect_corners(polygon_image(polys))
    vertices = np.vstack(polys)
    d = np.linalg.norm(vertices[:, None] - c[None], axis=2).min(axis=1)
    print("vertex → nearest corner, px:", np.round(np.sort(d), 2))
    assert np.median(d) < 1.0 and np.mean(d < 2.0) > 0.7
    with pytest.raises(ValueError):
        sv.detect_corners(np.zeros((10, 10, 3), np.uint8))
    with pytest.raises(ValueError):
        sv.detect_corners("/nonexistent.png")


def test_plane_index_from_images(tmp_path):
    """Models are images of random polygon patterns (their corners); queries are rendered views of
    one pattern under a similarity with a perspective component (files, through stratview::vision)."""
    from PIL import Image

    g = np.random.default_rng(12)
    patterns = [random_polygons(g, 12) for _ in range(8)]
    idx = sv.InvariantIndex(kind="plane", level="similarity", sigma=1.0)
    for i, polys in enumerate(patterns):
        path = tmp_path / f"pattern{i}.png"
        Image.fromarray(polygon_image(polys)).save(path)
        idx.add_model(f"pattern{i}", image=path)
    idx.build()
    correct = 0
    for k in (2, 5, 7):
        th, s = g.uniform(-0.4, 0.4), g.uniform(0.8, 1.1)
        c = np.array([320, 240])
        R = s * np.array([[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]])
        H = np.eye(3)
        H[:2, :2] = R
        H[:2, 2] = c - R @ c + g.uniform(-20, 20, 2)
        q = tmp_path / f"query{k}.png"
        Image.fromarray(polygon_image(patterns[k], H)).save(q)
        res = idx.query(image=q)
        if res and res[0].name == f"pattern{k}" and res[0].accepted:
            correct += 1
            # The recovered similarity maps the pattern's vertices where the view put them.
            v = np.vstack(patterns[k])
            a = np.c_[v, np.ones(len(v))] @ res[0].transform.T
            b = np.c_[v, np.ones(len(v))] @ H.T
            assert np.median(np.linalg.norm(a[:, :2] / a[:, 2:] - b[:, :2] / b[:, 2:], axis=1)) < 2.0
    assert correct == 3
    with pytest.raises(ValueError):
        idx.query(image=q, points=np.zeros((6, 2)))
    with pytest.raises(ValueError):
        sv.InvariantIndex(kind="space").add_model("x", image=q)


# ---------------------------------------------------------------- lines and conics (as derived points)


def segments(g, n=40):
    c = g.uniform([40, 40], [600, 440], (n, 2))
    a = g.uniform(0, np.pi, n)
    h = g.uniform(15, 40, n)[:, None] * np.c_[np.cos(a), np.sin(a)]
    return np.hstack([c - h, c + h])


def map_segments(T, s, sigma, g):
    ends = [s[:, :2], s[:, 2:]]
    out = []
    for e in ends:
        y = np.c_[e, np.ones(len(e))] @ T.T
        out.append(y[:, :2] / y[:, 2:] + g.normal(0, sigma, e.shape))
    return np.hstack(out)


def conic_of_ellipse(c, a, b, th):
    R = np.array([[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]])
    A = R @ np.diag([1 / a**2, 1 / b**2]) @ R.T
    C = np.zeros((3, 3))
    C[:2, :2] = A
    C[:2, 2] = C[2, :2] = -A @ c
    C[2, 2] = c @ A @ c - 1
    return C


def test_feature_points_transform_with_the_features():
    g = np.random.default_rng(13)
    s = segments(g, 30)
    T = np.array([[0.9, 0.2, 30], [-0.1, 1.1, -20], [2e-4, -1e-4, 1]])
    p = sv.feature_points(lines=s, level="projective")
    q = sv.feature_points(lines=map_segments(T, s, 0.0, g), level="projective")
    assert len(p) > 20
    y = np.c_[p, np.ones(len(p))] @ T.T
    y = y[:, :2] / y[:, 2:]
    # The same construction on the mapped segments gives the mapped points (those whose reach test
    # is decided the same way on both sides).
    d = np.linalg.norm(y[:, None] - q[None], axis=2).min(axis=1)
    assert np.mean(d < 1e-6) > 0.9
    C = conic_of_ellipse(np.array([100.0, 50.0]), 30, 10, 0.4)
    assert np.allclose(sv.feature_points(conics=[C], level="affine"), [[100, 50]])
    with pytest.raises(ValueError):
        sv.feature_points(conics=[C], level="projective")  # the centre is affine
    with pytest.raises(ValueError):
        sv.feature_points(lines=np.array([[1.0, 1, 1, 1]]))  # zero length
    with pytest.raises(ValueError):
        sv.feature_points(lines=np.zeros((3, 3)))


def test_plane_index_of_line_and_conic_models():
    g = np.random.default_rng(14)
    # Line models (projective level is too weak a code; affine) and ellipse + point models (similarity).
    line_models = [segments(g) for _ in range(10)]
    idx = sv.InvariantIndex(kind="plane", level="affine", sigma=0.5)
    for i, s in enumerate(line_models):
        idx.add_model(f"lines{i}", lines=s)
    idx.build()
    hits = 0
    for k in (1, 4, 8):
        T = np.array([[0.9, 0.25, 20], [-0.1, 1.05, -15], [0, 0, 1]])
        res = idx.query(lines=map_segments(T, line_models[k], 0.3, g))
        hits += bool(res) and res[0].name == f"lines{k}" and res[0].accepted
    assert hits == 3
    conic_models = []
    for _ in range(6):
        cs = [conic_of_ellipse(g.uniform([50, 50], [590, 430]), g.uniform(8, 20), g.uniform(4, 8), g.uniform(0, np.pi))
              for _ in range(30)]
        conic_models.append(cs)
    idx2 = sv.InvariantIndex(kind="plane", level="similarity", sigma=0.5)
    for i, cs in enumerate(conic_models):
        idx2.add_model(f"ellipses{i}", conics=cs)
    idx2.build()
    S = np.array([[0.8, -0.6, 40], [0.6, 0.8, -30], [0, 0, 1]])
    Si = np.linalg.inv(S)
    res = idx2.query(conics=[Si.T @ C @ Si for C in conic_models[3]])  # C′ = T⁻ᵀ C T⁻¹
    assert res and res[0].name == "ellipses3" and res[0].accepted
    with pytest.raises(ValueError):
        sv.InvariantIndex(kind="plane", level="projective").add_model("e", conics=conic_models[0])
    with pytest.raises(ValueError):
        sv.InvariantIndex(kind="space").add_model("l", lines=line_models[0])


# ---------------------------------------------------------------- features detected in images


def test_detect_segments_and_ellipses_find_the_drawn_shapes():
    g = np.random.default_rng(21)
    polys, ellipses = render.random_shapes(g)
    img = render.shape_image(polys, ellipses)
    found = sv.detect_ellipses(img)
    centres = np.array([sv.feature_points(conics=[C], level="affine")[0] for C in found])
    truth = np.array([c for c, *_ in ellipses])
    assert len(found) == len(ellipses)  # the polygons are not taken for ellipses
    d = np.linalg.norm(truth[:, None] - centres[None], axis=2).min(axis=1)
    print("ellipse centre errors, px:", np.round(d, 3))
    assert d.max() < 0.3
    segs = sv.detect_segments(img)
    assert segs.shape[1] == 4 and len(segs) >= sum(len(P) for P in polys)

    def line(s):
        ell = np.cross([s[0], s[1], 1.0], [s[2], s[3], 1.0])
        return ell / np.linalg.norm(ell[:2])

    lines = np.array([line(s) for s in segs])
    edge_err = []
    for P in polys:
        for a, b in zip(P, np.roll(P, -1, axis=0)):
            edge_err.append(np.min(np.maximum(np.abs(lines @ [*a, 1]), np.abs(lines @ [*b, 1]))))
    print("polygon edge → nearest segment line, px:", np.round(np.sort(edge_err), 2))
    assert np.median(edge_err) < 0.5 and np.max(edge_err) < 1.5
    # The image's points: polygon vertices (corners and edge crossings, merged) and ellipse centres.
    pts = sv.image_feature_points(img, "affine")
    vertices = np.vstack(polys)
    dv = np.linalg.norm(vertices[:, None] - pts[None], axis=2).min(axis=1)
    assert np.median(dv) < 0.5 and np.mean(dv < 1.5) > 0.9
    dc = np.linalg.norm(truth[:, None] - pts[None], axis=2).min(axis=1)
    assert dc.max() < 0.3
    # No two kept points closer than the merge distance.
    dd = np.linalg.norm(pts[:, None] - pts[None], axis=2) + 1e9 * np.eye(len(pts))
    assert dd.min() > 3.0
    # The projective level has no ellipse centres.
    proj = sv.image_feature_points(img, "projective")
    assert np.linalg.norm(truth[:, None] - proj[None], axis=2).min(axis=1).min() > 3.0
    only = sv.image_feature_points(img, "affine", features="ellipses")
    assert len(only) == len(ellipses)
    with pytest.raises(ValueError):
        sv.image_feature_points(img, "affine", features="blobs")
    with pytest.raises(ValueError):
        sv.detect_ellipses(np.zeros((4, 4), np.uint8))
    with pytest.raises(ValueError):
        sv.detect_segments("/nonexistent.png")
    with pytest.raises(ValueError):
        sv.detect_ellipses(np.zeros((20, 20, 3), np.uint8))
    assert len(sv.detect_ellipses(np.full((50, 50), 128, np.uint8))) == 0


def test_plane_index_from_rendered_views_of_shape_patterns(tmp_path):
    """Models: images of patterns of polygons and ellipses, indexed by their detected features
    (corners, segment crossings, ellipse centres). Queries: views of a pattern rendered by the
    renderer of the COLMAP pipeline (render.py) from random perspective cameras."""
    from PIL import Image

    g = np.random.default_rng(22)
    patterns = [render.random_shapes(g) for _ in range(8)]
    textures = [render.shape_image(*p) for p in patterns]
    idx = sv.InvariantIndex(kind="plane", level="affine", sigma=1.0)
    for i, tex in enumerate(textures):
        idx.add_model(f"pattern{i}", image=tex)
    idx.build()
    correct = 0
    for k in (1, 4, 6):
        K, R, t = render.plane_view(g)
        H = render.plane_homography(K, R, t, textures[k].shape)
        path = tmp_path / f"view{k}.png"
        view = render.render(render.plane_scene(textures[k]), K, R, t, 640, 480, supersample=3)
        Image.fromarray(view.mean(axis=2).astype(np.uint8)).save(path)
        res = idx.query(image=path)
        if res and res[0].name == f"pattern{k}" and res[0].accepted:
            correct += 1
            v = np.vstack(patterns[k][0])
            a = np.c_[v, np.ones(len(v))] @ res[0].transform.T
            b = np.c_[v, np.ones(len(v))] @ H.T
            err = np.linalg.norm(a[:, :2] / a[:, 2:] - b[:, :2] / b[:, 2:], axis=1)
            print(f"view {k}: score {res[0].score:.0f}, inliers {res[0].inliers}, vertex error median {np.median(err):.2f} px")
            assert np.median(err) < 2.0
    assert correct == 3


# ---------------------------------------------------------------- space lines (junctions)


def box_edges(g, n_boxes=6, with_corners=False):
    """Edges (M, 6) of random boxes in [-1, 1]³, each shortened by 2 % at both ends (and the
    boxes' corners)."""
    out, all_corners = [], []
    for _ in range(n_boxes):
        c, h = g.uniform(-0.7, 0.7, 3), g.uniform(0.1, 0.3, 3)
        corners = np.array([c + h * [(-1) ** (k & 1), (-1) ** (k >> 1 & 1), (-1) ** (k >> 2 & 1)] for k in range(8)])
        all_corners.append(corners)
        for a in range(8):
            for b in range(a + 1, 8):
                if bin(a ^ b).count("1") == 1:
                    p, q = corners[a], corners[b]
                    out.append(np.r_[p + 0.02 * (q - p), q - 0.02 * (q - p)])
    return (np.array(out), np.vstack(all_corners)) if with_corners else np.array(out)


def test_space_index_of_line_structures_queried_with_two_view_lines():
    """Models: the edges of random boxes (their junctions); queries: the same edges triangulated
    (triangulate_segment) from two noisy views after a similarity."""
    g = np.random.default_rng(31)
    models = [box_edges(g) for _ in range(6)]
    idx = sv.InvariantIndex(kind="space", level="similarity", sigma=0.5)
    for i, m in enumerate(models):
        idx.add_model(f"boxes{i}", lines=m)
    idx.build()
    K = np.array([[1000.0, 0, 320], [0, 1000, 240], [0, 0, 1]])

    def camera(C):
        z = -C / np.linalg.norm(C)
        x = np.cross([0, 1, 0], z)
        x /= np.linalg.norm(x)
        R = np.array([x, np.cross(z, x), z])
        return K @ np.c_[R, -R @ C]

    P = [camera(np.array([-1.2, 0.3, 6.0])), camera(np.array([1.5, -0.2, 6.0]))]
    hits = 0
    for k in (0, 3, 5):
        th = g.uniform(-0.5, 0.5)
        R = np.array([[np.cos(th), -np.sin(th), 0], [np.sin(th), np.cos(th), 0], [0, 0, 1]])
        moved = np.hstack([(1.3 * models[k][:, :3] @ R.T), (1.3 * models[k][:, 3:] @ R.T)])

        def img(Pc, X):
            y = np.c_[X, np.ones(len(X))] @ Pc.T
            return y[:, :2] / y[:, 2:] + g.normal(0, 0.3, (len(X), 2))

        s1 = np.hstack([img(P[0], moved[:, :3]), img(P[0], moved[:, 3:])])
        s2 = np.hstack([img(P[1], moved[:, :3]), img(P[1], moved[:, 3:])])
        segs = []
        for a, b in zip(s1, s2):
            try:
                segs.append(sv.triangulate_segment(P[0], a, P[1], b))
            except ValueError:
                pass
        res = idx.query(lines=np.array(segs), cameras=P)
        print(k, len(segs), [(m.name, round(m.score, 1), m.accepted, m.inliers) for m in res[:3]])
        hits += bool(res) and res[0].name == f"boxes{k}" and res[0].accepted
    assert hits == 3
    edges, corners = box_edges(g, with_corners=True)
    j = sv.space_feature_points(lines=edges, merge=0.01)
    # Every box corner is a junction (three edges meet there; merged to one), to rounding.
    assert np.linalg.norm(corners[:, None] - j[None], axis=2).min(axis=1).max() < 1e-9
    with pytest.raises(ValueError):
        idx.query(lines=np.zeros((3, 5)), cameras=P)
    with pytest.raises(ValueError):
        idx.query(lines=models[0])  # no cameras
    with pytest.raises(ValueError):
        sv.triangulate_segment(P[0], [1, 1, 1, 1], P[1], [0, 0, 5, 5])


def test_small_objects_are_recognised_and_absent_ones_rejected():
    """Issue 21: 25-point models over 100 × 100 px (σ 0.5 px is 0.5 % of the object), affine
    level, views with 20 % occlusion and 8 clutter points: found at rank 1 and accepted (the
    tight 3σ radius gives each inlier enough evidence where the points are dense); views of
    models not in the index are not accepted."""
    g = np.random.default_rng(21)
    models = [g.uniform(0, 100, (25, 2)) for _ in range(30)]
    idx = sv.InvariantIndex(level="affine", sigma=0.5)
    for i, m in enumerate(models[:15]):
        idx.add_model(f"m{i}", points=m)
    idx.build()

    def small_view(m):
        th, s = g.uniform(-0.5, 0.5), g.uniform(0.8, 1.2)
        H = np.array([[s * np.cos(th), -s * np.sin(th) + 0.2, 0], [s * np.sin(th), s * np.cos(th), 0], [0, 0, 1]])
        keep = g.permutation(25)[:20]
        q = (H @ np.c_[m[keep], np.ones(20)].T).T[:, :2] + g.normal(0, 0.5, (20, 2))
        return g.permutation(np.vstack([q, g.uniform(q.min(0), q.max(0), (8, 2))]))

    found = 0
    for k in range(15):
        res = idx.query(points=small_view(models[k]))
        found += bool(res) and res[0].name == f"m{k}" and res[0].accepted
    assert found >= 14
    assert not any(any(r.accepted for r in idx.query(points=small_view(models[k]))) for k in range(15, 30))
    # An explicit inlier radius is the only test (no second, tight radius).
    q = small_view(models[0])
    wide = idx.query(points=q, inlier_px=2.5)
    assert wide[0].score < idx.query(points=q)[0].score + np.log(2) + 1e-9


def test_small_objects_in_perspective_are_found_by_local_affine_codes(tmp_path):
    """Issue 21: the same small objects seen in perspective (the depth changes by up to ±30 %
    across the object) at the projective level. The default codes are local affine ones
    (`local_affine`: a perspective view is affine over a group's few pixels, the tolerance widened
    by `affine_deviation`); the projective codes of such groups are noise. Verification stays
    projective (homographies)."""
    g = np.random.default_rng(22)
    models = [g.uniform(0, 100, (25, 2)) for _ in range(30)]

    def small_view(m):
        th, s = g.uniform(-0.5, 0.5), g.uniform(0.8, 1.2)
        H = np.array([[s * np.cos(th), -s * np.sin(th) + 0.2, 0], [s * np.sin(th), s * np.cos(th), 0], [0, 0, 1]])
        H = np.array([[1, 0, 0], [0, 1, 0], [g.uniform(-0.3, 0.3) / 100, g.uniform(-0.3, 0.3) / 100, 1]]) @ H
        keep = g.permutation(25)[:20]
        y = (H @ np.c_[m[keep], np.ones(20)].T).T
        q = y[:, :2] / y[:, 2:] + g.normal(0, 0.5, (20, 2))
        return g.permutation(np.vstack([q, g.uniform(q.min(0), q.max(0), (8, 2))])), H

    def found_by(idx):
        for i, m in enumerate(models[:15]):
            idx.add_model(f"m{i}", points=m)
        idx.build()
        found, poses = 0, []
        for k in range(15):
            q, H = small_view(models[k])
            res = idx.query(points=q)
            if res and res[0].name == f"m{k}" and res[0].accepted:
                found += 1
                a = np.c_[models[k], np.ones(25)] @ res[0].transform.T
                b = np.c_[models[k], np.ones(25)] @ H.T
                poses.append(np.median(np.linalg.norm(a[:, :2] / a[:, 2:] - b[:, :2] / b[:, 2:], axis=1)))
        return found, poses

    idx = sv.InvariantIndex(level="projective", sigma=0.5)
    assert idx.local_affine and idx.group == 6
    found, poses = found_by(idx)
    assert found >= 13 and np.median(poses) < 0.5  # a homography: the perspective view, not an affinity
    assert not any(any(r.accepted for r in idx.query(points=small_view(models[k])[0])) for k in range(15, 30))
    exact, _ = found_by(sv.InvariantIndex(level="projective", sigma=0.5, local_affine=False))
    assert exact < found
    # The code kind is stored with the index; the option is checked.
    path = tmp_path / "small.svx"
    idx.save(path)
    back = sv.InvariantIndex.load(path)
    assert back.local_affine and back.group == 6 and back.num_codes == idx.num_codes
    assert not sv.InvariantIndex(level="affine", local_affine=True).local_affine  # projective level only
    with pytest.raises(ValueError):
        idx.query(points=small_view(models[0])[0], affine_deviation=-1.0)


def test_detect_regions_finds_blob_centroids_affine_covariantly():
    """MSER centres (`detect_regions`, the `regions` image feature): each dark ellipse on white
    once, at its centre; under an affinity at the mapped centre (area centroids are
    affine-covariant, which makes them repeatable under a change of viewpoint)."""
    h, w = 200, 260
    truth = np.array([[60.3, 50.7], [180.6, 60.2], [100.1, 150.4], [210.8, 150.9]])
    axes = [(14, 8, 0.4), (10, 10, 0.0), (20, 7, -0.9), (9, 6, 1.3)]
    A, t = np.array([[0.9, 0.25], [-0.1, 0.8]]), np.array([15.0, 10.0])
    ys, xs = np.mgrid[0:h * 4, 0:w * 4] / 4.0 - 0.375
    for warped in (False, True):
        p = np.stack([xs, ys], -1)
        if warped:
            p = (p - t) @ np.linalg.inv(A).T
        inside = np.zeros(xs.shape, bool)
        for c, (a, b, th) in zip(truth, axes):
            R = np.array([[np.cos(th), np.sin(th)], [-np.sin(th), np.cos(th)]])
            q = (p - c) @ R.T
            inside |= (q[..., 0] / a) ** 2 + (q[..., 1] / b) ** 2 <= 1
        img = (255 - 255 * inside.reshape(h, 4, w, 4).mean(axis=(1, 3))).astype(np.uint8)
        found = sv.detect_regions(img)
        assert found.shape == (4, 2)
        # An unpickled array (its dtype an equal, distinct object — as Dask and multiprocessing
        # hand them over) is an image too.
        assert np.array_equal(sv.detect_regions(pickle.loads(pickle.dumps(img))), found)
        want = truth @ A.T + t if warped else truth
        assert np.max(np.min(np.linalg.norm(want[:, None] - found[None], axis=2), axis=1)) < 0.2
        assert len(sv.image_feature_points(img, "projective", "regions")) == 4
    with pytest.raises(ValueError):
        sv.detect_regions(img, delta=0)
    with pytest.raises(ValueError):
        sv.detect_regions(img, min_area=50, max_area=40)
    with pytest.raises(ValueError):
        sv.image_feature_points(img, "projective", "regions,blobs")
