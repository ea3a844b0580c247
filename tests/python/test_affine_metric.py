import numpy as np
import pytest

import stratview as sv
from conftest import TOL, rel, rel_up_to_scale


def test_infinity_homography_invariant_under_affinity(pair, rng):
    P1, P2 = pair[:2]
    A = rng.space_affinity()
    H = sv.infinity_homography(P1, P2)
    assert rel(sv.infinity_homography(P1 @ A, P2 @ A), H) < TOL
    d = np.array([0.3, -0.2, 1.0, 0.0])
    assert rel(H @ (P1 @ d), P2 @ d) < TOL


def test_scale_consistent_relations_eq30(pair):
    P1, P2 = pair[:2]
    H = sv.infinity_homography(P1, P2)
    e1, e2 = sv.first_epipole(P1, P2), sv.second_epipole(P1, P2)
    assert rel(H @ e1, -e2) < TOL
    F = sv.fundamental_from_projections(P1, P2)
    assert rel(sv.swapped_fundamental(P1, P2), F.T / np.linalg.det(H)) < TOL
    r = sv.plane_at_infinity_vector(P1, P2)
    assert rel(sv.epipolar_projection_from_projections(P1, P2) + np.outer(e2, r), H) < TOL
    q = sv.normalized_affine(P1, P2)
    assert rel(q.e_N * q.e_norm, e2) < TOL
    assert rel(q.r_inf_N, H.T @ q.e_N) < TOL
    assert rel(q.L_N, P2[:, :3].T @ q.e_N) < TOL
    assert q.nu_N == pytest.approx(P2[:, 3] @ q.e_N, rel=1e-12)


def test_canonical_affine_and_euclidean_reproduce_cameras(pair):
    P1, P2 = pair[:2]
    a = sv.canonical_two_view(P1, P2, "affine")
    assert rel(a.first @ a.T, P1) < TOL and rel(a.second @ a.T, P2) < TOL
    assert np.all(a.T[3, :3] == 0)
    assert (a.parameters.invariant, a.parameters.transform) == (10, 12)
    assert rel(a.H_inf, sv.infinity_homography(P1, P2)) < TOL
    e = sv.canonical_two_view(P1, P2, "euclidean")
    assert rel(e.first @ e.T, P1) < TOL and rel(e.second @ e.T, P2) < TOL
    assert (e.parameters.invariant, e.parameters.transform) == (15, 7)
    assert np.allclose(e.R @ e.R.T, np.eye(3), atol=1e-12)
    assert np.linalg.norm(e.t) == pytest.approx(1.0)
    assert rel(e.A1, sv.decompose_camera(P1).A) < TOL
    with pytest.raises(ValueError, match="level"):
        sv.canonical_two_view(P1, P2, "metric-ish")


def test_unimodular(rng):
    A = rng.intrinsics()
    P1, P2 = rng.camera_with_intrinsics(A), rng.camera_with_intrinsics(A)
    u = sv.unimodular(P1, P2)
    I0 = np.hstack([np.eye(3), np.zeros((3, 1))])
    assert rel(u.kappa1 * I0 @ u.U, P1) < TOL
    assert rel(u.kappa2 * np.hstack([u.Q, u.s[:, None]]) @ u.U, P2) < TOL
    assert np.linalg.det(u.Q) == pytest.approx(1.0, abs=1e-9)
    v = sv.unimodular(P1, P2, normalization="unit_translation")
    assert np.linalg.norm(v.s) == pytest.approx(1.0, abs=1e-12)
    with pytest.raises(ValueError, match="normalization"):
        sv.unimodular(P1, P2, normalization="bogus")


def test_essential_and_cheirality(rng):
    A1, A2 = rng.intrinsics(), rng.intrinsics()
    P1, P2 = rng.camera_with_intrinsics(A1), rng.camera_with_intrinsics(A2)
    R, T = sv.relative_motion(P1, P2)
    E = sv.essential_from_motion(R, T)
    F = sv.fundamental_from_projections(P1, P2)
    assert rel_up_to_scale(sv.fundamental_from_essential(E, A1, A2), F) < TOL
    assert rel_up_to_scale(sv.essential_from_fundamental(F, A1, A2), E) < TOL
    X = np.array([rng.point_near_origin() for _ in range(10)])
    x1 = (np.linalg.inv(A1) @ (P1 @ X.T)).T
    x2 = (np.linalg.inv(A2) @ (P2 @ X.T)).T
    d = sv.essential_decompose(E, x1, x2)
    assert rel(d.R, R) < 1e-9 and rel(d.t, T / np.linalg.norm(T)) < 1e-9
    assert d.num_in_front == 10
    assert len(sv.essential_candidates(E)) == 4
    with pytest.raises(ValueError, match="essential"):
        sv.essential_candidates(np.diag([1.0, 2.0, 3.0]))


def test_stratified_factorization_eq50(pair):
    P1, P2 = pair[:2]
    f = sv.factorize_stratified(P1, P2)
    proj = sv.canonical_projective(P1, P2)
    assert rel(f.product(), proj.T) < TOL
    aff = sv.canonical_affine(P1, P2)
    TP = sv.projective_to_affine(sv.normalized_affine(P1, P2).r_inf_N)
    assert rel(proj.second @ TP, aff.second) < TOL
    TA = sv.affine_to_metric(sv.decompose_camera(P1).A)
    assert rel((aff.first @ TA)[:, :3], sv.decompose_camera(P1).A) < TOL
    X = np.array([0.1, 0.2, -0.3, 1.0])
    Xp = proj.T @ X
    Xa = sv.transform_point(Xp, np.linalg.inv(TP))
    assert rel_up_to_scale(sv.transform_camera(proj.second, np.linalg.inv(TP)) @ Xa, P2 @ X) < TOL


def test_stratify_plane(rng):
    A1 = rng.intrinsics()
    P1 = sv.compose_camera(A1, np.eye(3), np.zeros(3), 1.3)
    P2 = rng.camera()
    n = np.array([0.1, 0.2, 1.0])
    n /= np.linalg.norm(n)
    s = sv.stratify_plane(P1, P2, np.append(n, -4.0))
    assert rel(s.n_over_d, n / 4.0) < TOL
    assert rel(s.r, sv.plane_at_infinity_vector(P1, P2) + s.nu) < 1e-14


def test_affine_inputs_need_finite_cameras(rng):
    P = rng.camera()
    P[:, 1] = 2 * P[:, 0]
    with pytest.raises(ValueError, match="infinity"):
        sv.infinity_homography(P, rng.camera())
    Q = rng.camera()
    with pytest.raises(ValueError, match="coincident"):
        sv.plane_at_infinity_vector(Q, 3.0 * Q)


def _look_at_pose(rng_np):
    """A pose 4–8 units from the origin looking at it (R world → camera)."""
    C = rng_np.normal(size=3)
    C *= rng_np.uniform(4, 8) / np.linalg.norm(C)
    z = -C / np.linalg.norm(C)
    x = np.cross(z, rng_np.normal(size=3))
    x /= np.linalg.norm(x)
    R = np.vstack([x, np.cross(z, x), z])
    return R, -R @ C


def test_p3p_contains_the_true_pose():
    g = np.random.default_rng(41)
    for _ in range(20):
        R, t = _look_at_pose(g)
        X = g.uniform(-1, 1, size=(3, 3))
        f = (R @ X.T).T + t
        poses = sv.p3p(f * g.uniform(0.5, 2, size=(3, 1)), X)
        assert 1 <= len(poses) <= 4
        err = min(np.linalg.norm(p.R - R) + np.linalg.norm(p.t - t) for p in poses)
        assert err < 1e-7
    assert sv.p3p(np.array([[0, 0, 1], [0.1, 0, 1], [0.2, 0, 1.0]]), np.array([[0, 0, 0], [1, 1, 1], [2, 2, 2.0]])) == []
    with pytest.raises(ValueError):
        sv.p3p(np.ones((2, 3)), np.ones((2, 3)))


def test_estimate_absolute_pose_through_outliers_and_distortion():
    g = np.random.default_rng(42)
    A = np.array([[1000.0, 0, 320], [0, 1000, 240], [0, 0, 1]])
    d = np.array([-0.08, 0.01, 0, 0])
    R, t = _look_at_pose(g)
    X = g.uniform(-1, 1, size=(200, 3))
    Y = (R @ X.T).T + t
    x = np.array([A[:2, :2] @ sv.distort(d, *(y[:2] / y[2])) + A[:2, 2] for y in Y])
    x += g.normal(0, 0.5, size=x.shape)
    bad = g.uniform(size=200) < 0.3
    x[bad] += g.uniform(20, 200, size=(bad.sum(), 2))
    r = sv.estimate_absolute_pose(A, X, x, distortion=d)
    assert r is not None
    assert np.linalg.norm(r.R - R) < 5e-3 and np.linalg.norm(r.t - t) < 5e-2
    inl = np.array(r.inlier)
    assert not inl[bad].any() and inl[~bad].mean() > 0.98
    assert r.rms < 1.0 and r.num_inliers == inl.sum()
    # Refined from a given pose: the same minimum.
    again = sv.estimate_absolute_pose(A, X, x, distortion=d, initial=sv.AbsolutePose(R, t))
    assert np.linalg.norm(again.R - r.R) < 1e-6
    # Undistortion inverts distortion.
    u = np.array([0.3, -0.2])
    assert np.allclose(sv.undistort(d, *sv.distort(d, *u)), u, atol=1e-12)
    # Bad input: ValueError; no consistent pose: None.
    with pytest.raises(ValueError):
        sv.estimate_absolute_pose(A, X[:3], x[:3])
    with pytest.raises(ValueError):
        sv.estimate_absolute_pose(A, X, x[:10])
    o = sv.AbsolutePoseOptions()
    o.max_error = 0.0
    with pytest.raises(ValueError):
        sv.estimate_absolute_pose(A, X, x, options=o)
    o.max_error = 1e-6
    assert sv.estimate_absolute_pose(A, X[:20], g.uniform(0, 600, size=(20, 2)), options=o) is None


def _signed_projective_scene(seed, cameras=6, points=40):
    """A metric scene mapped by a random space homography, every camera and point scaled by a
    random factor of random sign; observations by every camera."""
    r, g = sv.Random(seed), np.random.default_rng(seed)
    H = r.space_homography()
    Hi = np.linalg.inv(H)
    s = lambda: g.choice([-1.0, 1.0]) * g.uniform(0.5, 2.0)  # noqa: E731
    Ps = [s() * r.camera() @ H for _ in range(cameras)]
    X = np.array([s() * (Hi @ r.point_near_origin()) for _ in range(points)])
    cam = np.repeat(np.arange(cameras), points)
    pt = np.tile(np.arange(points), cameras)
    h = np.array([Ps[c] @ X[j] for c, j in zip(cam, pt)])
    return Ps, X, cam, pt, h[:, :2] / h[:, 2:], H


@pytest.mark.parametrize("seed", range(5))
def test_chirality_signs_and_the_quasi_affine_test(seed):
    Ps, X, cam, pt, xy, H = _signed_projective_scene(seed)
    c = sv.chirality_signs(Ps, X, cam, pt, xy)
    assert c.consistent == 1.0
    depth = np.array([Ps[i][2] @ X[j] for i, j in zip(cam, pt)])
    assert np.all(np.array(c.camera)[cam] * np.array(c.point)[pt] * depth > 0)
    C = sv.cofactor_centre(Ps[0])
    assert np.linalg.norm(Ps[0] @ C) < 1e-9 * np.linalg.norm(Ps[0]) * np.linalg.norm(C)
    assert C[3] == pytest.approx(-np.linalg.det(Ps[0][:, :3]), rel=1e-9)
    ok = sv.check_quasi_affine(Ps, X, cam, pt, xy, H.T @ np.array([0, 0, 0, 1.0]))
    assert ok.quasi_affine and ok.points == 40
    n = np.random.default_rng(seed).normal(size=3)
    cut = sv.check_quasi_affine(Ps, X, cam, pt, xy, H.T @ np.r_[n / np.linalg.norm(n), 0.0])
    assert not cut.quasi_affine and 0 < cut.point_violations < 40
    assert cut.point_violation_share == pytest.approx(cut.point_violations / 40)


def test_quasi_affine_bad_input_is_a_value_error():
    Ps, X, cam, pt, xy, H = _signed_projective_scene(0, 3, 10)
    with pytest.raises(ValueError):
        sv.check_quasi_affine(Ps, X, cam, pt, xy, np.zeros(4))
    with pytest.raises(ValueError):
        sv.chirality_signs(Ps, X, np.r_[cam, 3], np.r_[pt, 0], np.vstack([xy, [0, 0]]))
    with pytest.raises(ValueError):
        sv.cofactor_centre(np.zeros((3, 4)))
