"""Invariants (issue 6; seed 001 §3, §6, §7, §9–§13): property tests on seeded random data,
covariance vs Monte-Carlo, two-view forms vs space forms, bad input, and the real VGG sets."""

import itertools

import numpy as np
import pytest

import stratview as sv
from conftest import rel

RNG = np.random.default_rng


def random_projectivity(g):
    while True:
        T = np.eye(3) + 0.4 * g.normal(size=(3, 3))
        T[2] *= 0.3
        T[2, 2] = 1.0
        if abs(np.linalg.det(T)) > 0.2:
            return T * g.uniform(0.5, 3)


def hom(x):
    return np.c_[x, np.ones(len(x))]


def apply(T, x):
    y = (T @ hom(x).T).T
    return y[:, :2] / y[:, 2:]


def ellipse(g):
    a, b, th = g.uniform(0.5, 2), g.uniform(0.5, 2), g.uniform(0, np.pi)
    c = g.uniform(-1, 1, 2)
    R = np.array([[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]])
    Q = R @ np.diag([1 / a**2, 1 / b**2]) @ R.T
    C = np.zeros((3, 3))
    C[:2, :2], C[:2, 2], C[2, :2], C[2, 2] = Q, -Q @ c, -Q @ c, c @ Q @ c - 1
    return C


@pytest.mark.parametrize("seed", range(5))
def test_plane_invariants_are_projective_invariants(seed):
    g = RNG(seed)
    T = random_projectivity(g)
    p = g.uniform(-1, 1, (5, 2))
    assert rel(sv.five_point_invariants(p), sv.five_point_invariants(apply(T, p))) < 1e-9
    assert rel(sv.five_point_invariants(p, symmetric=True),
               sv.five_point_invariants(apply(T, p)[::-1], symmetric=True)) < 1e-9
    lines = np.array([np.cross(hom(g.uniform(-1, 1, (1, 2)))[0], hom(g.uniform(-1, 1, (1, 2)))[0]) for _ in range(5)])
    tl = (np.linalg.inv(T).T @ lines.T).T
    assert rel(sv.five_line_invariants(lines), sv.five_line_invariants(tl)) < 1e-9
    # Collinear points and their cross ratio / j-invariant under relabelling.
    a, d = g.uniform(-1, 1, 2), g.uniform(-1, 1, 2)
    s = g.uniform(-2, 2, 4)
    x = a + s[:, None] * d
    cr = sv.cross_ratio(x)
    assert abs(cr - sv.cross_ratio(s)) < 1e-9 * abs(cr)
    assert abs(sv.cross_ratio(apply(T, x)) - cr) < 1e-9 * abs(cr)
    js = [sv.cross_ratio_j(x[list(q)]) for q in itertools.permutations(range(4))]
    assert max(js) - min(js) < 1e-9 * max(js)
    # Conics.
    C, D = ellipse(g), ellipse(g)
    Ti = np.linalg.inv(T)
    x1, x2 = g.uniform(-3, 3, 2), g.uniform(-3, 3, 2)
    tx = apply(T, np.array([x1, x2]))
    assert abs(sv.conic_point_invariant(C, x1, x2) - sv.conic_point_invariant(Ti.T @ C @ Ti, tx[0], tx[1])) < 1e-9 * abs(
        sv.conic_point_invariant(C, x1, x2))
    l1, l2 = lines[0], lines[1]
    v = sv.conic_line_invariant(C, l1, l2)
    assert abs(v - sv.conic_line_invariant(-2 * Ti.T @ C @ Ti, Ti.T @ l1, Ti.T @ l2)) < 1e-9 * abs(v)
    I = sv.two_conic_invariants(C, D)
    assert rel(I, sv.two_conic_invariants(Ti.T @ C @ Ti, 3 * Ti.T @ D @ Ti)) < 1e-9
    assert rel(sv.two_conic_invariants(C, D, symmetric=True), sv.two_conic_invariants(D, C, symmetric=True)) < 1e-12
    # Not invariant under a non-projective warp.
    w = p * (1 + 0.3 * (p**2).sum(1, keepdims=True))
    assert rel(sv.five_point_invariants(w), sv.five_point_invariants(p)) > 1e-3


def test_transformation_strata_and_primitives():
    g = RNG(7)
    th = 0.4
    E = np.array([[np.cos(th), -np.sin(th), 1], [np.sin(th), np.cos(th), 2], [0, 0, 1]])
    S = E.copy()
    S[:2, :2] *= 3
    A = S.copy()
    A[0, 1] += 0.5
    P = random_projectivity(g)
    for T, name in [(E, "euclidean"), (S, "similarity"), (A, "affine"), (P, "projective")]:
        assert sv.classify_transform(T) == name
        x = g.uniform(-1, 1, (8, 2))
        Te = sv.estimate_transform(x, apply(T, x), name)
        assert rel(Te / Te[2, 2], T / T[2, 2]) < 1e-9
    assert np.allclose(sv.line_through([0, 0, 1], [1, 0, 1]) @ [5, 0, 1], 0)
    assert np.allclose(sv.meet([1, 0, 0], [0, 1, 0]), [0, 0, 1])
    C = ellipse(g)
    th = g.uniform(0, 2 * np.pi, 7)
    c = -np.linalg.solve(C[:2, :2], C[:2, 2])
    pts = []
    for t in th:
        d = np.array([np.cos(t), np.sin(t)])
        q, r = d @ C[:2, :2] @ d, np.r_[c, 1] @ C @ np.r_[c, 1]
        pts.append(c + np.sqrt(-r / q) * d)
    F = sv.fit_conic(np.array(pts))
    assert min(rel(F / np.linalg.norm(F), s * C / np.linalg.norm(C)) for s in (1, -1)) < 1e-9
    with pytest.raises(ValueError):
        sv.classify_transform(np.zeros((3, 3)))
    with pytest.raises(ValueError):
        sv.estimate_transform(x, x, "conformal")


def monte_carlo(f, x0, sigma, n, g, mask=None):
    out = []
    for _ in range(n):
        noise = g.normal(0, sigma, x0.shape)
        if mask is not None:
            noise = noise * mask
        out.append(np.atleast_1d(f(x0 + noise)))
    return np.cov(np.array(out).T).reshape(len(out[0]), len(out[0]))


def test_covariance_matches_monte_carlo_within_ten_percent():
    g = RNG(3)
    sigma = 0.002
    # Five points.
    p = g.uniform(-1, 1, (5, 2))
    v, C = sv.five_point_invariants(p, sigma=sigma)
    mc = monte_carlo(sv.five_point_invariants, p, sigma, 4000, g)
    assert np.allclose(np.sqrt(np.diag(mc)), np.sqrt(np.diag(C)), rtol=0.10), (np.diag(mc), np.diag(C))
    # Cross ratio of (noisy) collinear points, and conic + two points (conic exact).
    x = np.array([[0, 0], [1, 0.0], [3, 0], [7, 0]])
    v, var = sv.cross_ratio(x, sigma=sigma * 2)
    mc = monte_carlo(sv.cross_ratio, x, sigma * 2, 4000, g)
    assert abs(np.sqrt(mc[0, 0]) / np.sqrt(var) - 1) < 0.10
    Cc = ellipse(g)
    x1, x2 = np.array([2.5, 0.3]), np.array([-0.4, 2.2])
    v, var = sv.conic_point_invariant(Cc, x1, x2, sigma=sigma)
    mc = monte_carlo(lambda z: sv.conic_point_invariant(Cc, z[:2], z[2:]), np.r_[x1, x2], sigma, 4000, g)
    assert abs(np.sqrt(mc[0, 0]) / np.sqrt(var) - 1) < 0.10
    # Six points in space.
    X = g.normal(size=(6, 3))
    v, C = sv.six_point_invariants(X, sigma=sigma)
    mc = monte_carlo(sv.six_point_invariants, X, sigma, 4000, g)
    assert np.allclose(np.sqrt(np.diag(mc)), np.sqrt(np.diag(C)), rtol=0.10)
    # A full covariance is accepted, a wrong-shaped one is a clear error.
    v2, C2 = sv.six_point_invariants(X, cov=np.eye(18) * sigma**2)
    assert np.allclose(C2, C)
    with pytest.raises(ValueError):
        sv.six_point_invariants(X, cov=np.eye(3))
    with pytest.raises(ValueError):
        sv.six_point_invariants(X, sigma=0.1, cov=np.eye(18))


def random_cameras(seed):
    r = sv.Random(seed)
    return r, r.camera(), r.camera()


@pytest.mark.parametrize("seed", range(8))
def test_space_invariants_and_two_view_forms_agree(seed):
    r, P1, P2 = random_cameras(50 + seed)
    F = sv.fundamental_from_projections(P1, P2)
    X = np.array([r.point_near_origin() for _ in range(6)])
    H = r.space_homography()
    Y = (H @ X.T).T
    I = sv.six_point_invariants(X)
    for form in ("eq24", "eq17", "canonical", "symmetric"):
        assert rel(sv.six_point_invariants(X, form=form), sv.six_point_invariants(Y, form=form)) < 1e-9
    x1, x2 = (P1 @ X.T).T, (P2 @ X.T).T
    # Pixel-scale two-view brackets: the identity holds to the ~1e-9 floating-point limit.
    assert rel(sv.six_point_invariants_two_view(F, x1, x2), I) < 2e-9
    assert rel(sv.six_point_invariants_two_view(F, x1[:, :2] / x1[:, 2:], x2[:, :2] / x2[:, 2:]), I) < 2e-9
    # Projective reconstruction from F alone gives the same invariants.
    Q1, Q2 = sv.cameras_from_fundamental(F)
    Xr = np.array([sv.triangulate([Q1, Q2], [a, b]) for a, b in zip(x1, x2)])
    assert rel(sv.six_point_invariants(Xr), I) < 1e-8
    # Four lines: 3D (points or planes), two views (Carlsson), plane pairs (Lemma 11.10).
    L = np.array([[r.point_near_origin(), r.point_near_origin()] for _ in range(4)])
    res = sv.four_line_invariants(L)
    assert res.configuration == "general" and not res.degenerate
    l1 = np.array([np.cross(P1 @ a, P1 @ b) for a, b in L])
    l2 = np.array([np.cross(P2 @ a, P2 @ b) for a, b in L])
    assert rel(sv.four_line_invariants_two_view(F, l1, l2), res.invariant) < 2e-9  # pixel-scale F: ~1e-9 limit
    planes = np.array([sv.line_from_two_views(P1, a, P2, b) for a, b in zip(l1, l2)])
    assert rel(sv.four_line_invariants(planes, representation="planes").invariant, res.invariant) < 1e-9
    LH = np.einsum("ij,klj->kli", H, L)
    assert rel(sv.four_line_invariants(LH).invariant, res.invariant) < 1e-9
    tr = sv.four_line_transversals(L)
    tr2 = sv.four_line_transversals(LH)
    key = lambda z: (round(z.real, 6), round(z.imag, 6))
    a, b = sorted(tr["cross_ratios"], key=key), sorted(tr2["cross_ratios"], key=key)
    assert all(abs(u - v) < 1e-7 * abs(u) for u, v in zip(a, b))
    # Gros–Quan constructions vs their space counterparts.
    assert rel(sv.six_points_gros_quan_invariants(F, x1, x2), sv.six_points_gros_quan_invariants_3d(X)) < 1e-9
    v2 = sv.four_points_one_line_invariant(F, x1[:4], x2[:4], l1[0], l2[0])
    assert abs(v2 - sv.four_points_one_line_invariant_3d(X[:4], L[0])) < 1e-9 * abs(v2)
    assert rel(sv.three_points_two_lines_invariants(F, x1[:3], x2[:3], l1[:2], l2[:2]),
               sv.three_points_two_lines_invariants_3d(X[:3], L[:2])) < 1e-9
    # Coplanarity (Prop. 12.11).
    Z = X[:3].T @ np.array([0.2, 0.5, 0.3])
    q1 = np.vstack([x1[:3], P1 @ Z])
    q2 = np.vstack([x2[:3], P2 @ Z])
    assert sv.coplanarity_test(F, q1, q2)["coplanar"]
    assert not sv.coplanarity_test(F, x1[:4], x2[:4])["coplanar"]
    # Butterfly from one view equals the space value.
    A, B = r.point_near_origin()[:3], r.point_near_origin()[:3]
    u, w = r.point_near_origin()[:3], r.point_near_origin()[:3]
    g = RNG(seed)
    wing = lambda d: np.r_[A + g.uniform(-1, 1) * (B - A) + g.uniform(0.3, 1) * d, 1]
    Bf = np.array([np.r_[A, 1], np.r_[B, 1], wing(u), wing(u), wing(w), wing(w)])
    assert abs(sv.butterfly_invariant((P1 @ Bf.T).T) - sv.butterfly_invariant_3d(Bf)) < 1e-8 * abs(sv.butterfly_invariant_3d(Bf))


def test_degenerate_inputs_are_clear_errors():
    with pytest.raises(ValueError, match="coincide"):
        sv.cross_ratio(np.array([[0, 0], [1, 0], [1, 0], [3, 0.0]]))
    with pytest.raises(ValueError, match="collinear"):
        sv.five_point_invariants(np.array([[0, 0], [1, 0], [2, 0], [0, 1], [1, 2.0]]))
    with pytest.raises(ValueError, match="singular"):
        sv.conic_line_invariant(np.diag([1.0, -1, 0]), [1, 0, 0], [0, 1, -2])
    with pytest.raises(ValueError, match="lies on"):
        sv.conic_point_invariant(np.diag([1.0, 1, -1]), [1, 0], [0, 3])
    with pytest.raises(ValueError, match="coplanar"):
        sv.six_point_invariants(np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [0, 0, 1], [1, 2, 3.0]]))
    with pytest.raises(ValueError):
        sv.six_point_invariants(np.zeros((5, 3)))
    o, ex, ey, ez = [0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]
    far = [[0.3, 0.2, 1], [2, -1, 3]]
    r = sv.four_line_invariants(np.array([[o, ex], [o, ey], [ex, ey], far], float))
    assert r.degenerate and r.configuration == "three-coplanar", r.description
    r = sv.four_line_invariants(np.array([[o, ex], [o, ey], [o, ez], far], float))
    assert r.configuration == "three-concurrent"
    m = [[0, 0, 0], [1, 0, 0]]
    L = np.array([m, [[0.2, 0, 0], [0.2, 1, 1]], [[0.5, 0, 0], [0.5, -1, 2]], [[0.8, 0, 0], [0.8, 2, -1]]])
    r = sv.four_line_invariants(L)
    assert r.configuration == "one-meets-three", r.description
    with pytest.raises(ValueError, match="degenerate"):
        sv.four_line_invariants(L, sigma=0.01)
    with pytest.raises(ValueError):
        sv.four_line_transversals(L)
    with pytest.raises(ValueError):
        sv.four_line_invariants(np.zeros((3, 2, 3)))


def test_stratified_invariants_refuse_levels_the_data_does_not_have():
    g = RNG(9)
    r = sv.Random(9)
    X = g.normal(size=(8, 3))
    H = r.space_homography()
    Xh = (H @ hom(X).T).T
    with pytest.raises(ValueError, match="only known up to a projective"):
        sv.invariants("affine", Xh)
    with pytest.raises(ValueError, match="only known up to a projective"):
        sv.angle(Xh, 0, 1, 2)
    p = sv.invariants("projective", Xh)
    assert rel(p["values"], sv.invariants("projective", X, known="similarity")["values"]) < 1e-9
    pi = np.linalg.inv(H).T @ [0, 0, 0, 1]
    a = sv.invariants("affine", Xh, plane_at_infinity=pi)
    assert rel(a["values"], sv.invariants("affine", X, known="affine")["values"]) < 1e-9
    with pytest.raises(ValueError):
        sv.invariants("similarity", Xh, plane_at_infinity=pi)
    s = sv.invariants("similarity", X, known="similarity")
    assert len(s["values"]) == 3 * 8 - 7 and len(s["names"]) == len(s["values"])
    R = sv.Random(1).rotation()
    Y = 2.5 * X @ R.T + [1, 2, 3]
    assert rel(s["values"], sv.invariants("similarity", Y, known="similarity")["values"]) < 1e-9
    assert abs(sv.angle(X, 0, 1, 2, known="similarity") - sv.angle(Y, 0, 1, 2, known="similarity")) < 1e-9
    with pytest.raises(ValueError):
        sv.invariants("conformal", X)
    with pytest.raises(ValueError, match="metric"):
        sv.invariants("similarity", reconstruction=type("R", (), {"status": "critical", "reason": "pure rotation"})())


def test_transfer_methods_on_synthetic_triplets_and_critical_sets():
    r = sv.Random(77)
    P = [r.camera() for _ in range(3)]
    X = np.array([r.point_near_origin() for _ in range(30)])
    x = [(Pi @ X.T).T for Pi in P]
    px = [xi[:, :2] / xi[:, 2:] for xi in x]
    F13, F23 = sv.fundamental_from_projections(P[0], P[2]), sv.fundamental_from_projections(P[1], P[2])
    e = sv.epipolar_transfer(F13, F23, px[0], px[1])
    ok = ~np.array(e["degenerate"])
    assert np.max(np.linalg.norm(e["points"][ok] - px[2][ok], axis=1)) < 1e-6
    T = sv.trifocal_tensor(*P)
    t = sv.trifocal_transfer(T, px[0], px[1])
    assert np.max(np.linalg.norm(t["points"] - px[2], axis=1)) < 1e-6
    Te = sv.estimate_trifocal_tensor(*px)
    assert np.max(np.linalg.norm(sv.trifocal_transfer(Te, px[0], px[1])["points"] - px[2], axis=1)) < 1e-6
    rec = sv.transfer_by_reconstruction(px[0][:10], px[1][:10], px[2][:10], px[0], px[1])
    assert np.max(np.linalg.norm(rec["points"] - px[2], axis=1)) < 1e-5
    # Critical sets: the trifocal plane (epipolar transfer) and the baseline (all methods).
    C = [sv.optical_center(Pi) for Pi in P]
    Z = 0.3 * C[0] + 0.3 * C[1] + 0.4 * C[2]
    assert sv.epipolar_transfer(F13, F23, (P[0] @ Z)[None], (P[1] @ Z)[None])["degenerate"][0]
    assert not sv.trifocal_transfer(T, (P[0] @ Z)[None], (P[1] @ Z)[None])["degenerate"][0]
    B = 0.6 * C[0] + 0.4 * C[1]
    assert sv.trifocal_transfer(T, (P[0] @ B)[None], (P[1] @ B)[None])["degenerate"][0]
    with pytest.raises(ValueError):
        sv.estimate_trifocal_tensor(px[0][:6], px[1][:6], px[2][:6])
    with pytest.raises(ValueError):
        sv.transfer_by_reconstruction(px[0][:5], px[1][:5], px[2][:5], px[0], px[1])


# ---------------------------------------------------------------- real data (VGG)

VGG = [("Merton-College-I", 0, 1, 2), ("Merton-College-II", 0, 1, 2), ("Corridor", 0, 4, 8)]


def pixel_sigma(d, views):
    """Corner noise (per coordinate) estimated from the reprojection of p3d by the VGG cameras."""
    res = []
    for p, t in enumerate(d.tracks):
        for v in views:
            if t[v] >= 0:
                x = d.cameras[v] @ np.r_[d.points[p], 1]
                res.append(x[:2] / x[2] - d.corners[v][t[v]])
    return float(np.sqrt(np.mean(np.square(res))))


def line_sigma(d, views):
    res = []
    for l, t in enumerate(d.line_tracks):
        for v in views:
            if t[v] >= 0:
                s = d.lines[v][t[v]]
                line = np.cross([s[0], s[1], 1], [s[2], s[3], 1])
                for X in (d.segments3d[l][:3], d.segments3d[l][3:]):
                    x = d.cameras[v] @ np.r_[X, 1]
                    res.append(line @ (x / x[2]) / np.linalg.norm(line[:2]))
    return float(np.sqrt(np.mean(np.square(res))))


@pytest.mark.parametrize("name,a,b,c", VGG)
def test_vgg_invariants_from_3d_two_views_and_reconstruction_agree(shared_data, name, a, b, c):
    d = sv.load_vgg_dataset(str(shared_data / "vgg" / name))
    F = sv.fundamental_from_projections(d.cameras[a], d.cameras[b])
    Q1, Q2 = sv.cameras_from_fundamental(F)
    g = RNG(2024)
    # Six-point invariants on random groups of points seen in both views.
    both = [p for p, t in enumerate(d.tracks) if t[a] >= 0 and t[b] >= 0]
    sig = pixel_sigma(d, (a, b))
    z, relative, rec_rel = [], [], []
    for _ in range(400):
        idx = g.choice(both, 6, replace=False)
        X = d.points[idx]
        x1 = np.array([d.corners[a][d.tracks[p][a]] for p in idx])
        x2 = np.array([d.corners[b][d.tracks[p][b]] for p in idx])
        try:
            I3 = sv.six_point_invariants(X)
            I2, C = sv.six_point_invariants_two_view(F, x1, x2, sigma=sig)
        except ValueError:
            continue  # a near-degenerate group (refused, as it should be)
        Xr = np.array([sv.triangulate([Q1, Q2], [np.r_[u, 1], np.r_[v, 1]]) for u, v in zip(x1, x2)])
        Ir = sv.six_point_invariants(Xr)
        z.extend(np.abs(I2 - I3) / np.sqrt(np.diag(C)))
        relative.extend(np.abs(I2 - I3) / np.abs(I3))
        rec_rel.extend(np.abs(Ir - I3) / np.abs(I3))
    assert len(z) > 300
    # Four-line invariants on random groups of lines seen in both views.
    lboth = [l for l, t in enumerate(d.line_tracks) if t[a] >= 0 and t[b] >= 0]
    lsig = line_sigma(d, (a, b))
    m, lrel, lrec = [], [], []
    for _ in range(400):
        idx = g.choice(lboth, 4, replace=False)
        L3 = d.segments3d[idx].reshape(4, 2, 3)
        s1 = np.array([d.lines[a][d.line_tracks[l][a]] for l in idx])
        s2 = np.array([d.lines[b][d.line_tracks[l][b]] for l in idx])
        r3 = sv.four_line_invariants(L3)
        if r3.degenerate:
            continue
        try:
            I2, C = sv.four_line_invariants_two_view(F, s1, s2, sigma=lsig)
        except ValueError:
            continue
        I3 = r3.invariant * np.sign(r3.invariant @ I2)
        diff = I2 - I3
        # The invariant is a unit vector: compare in the tangent plane at I2 (its covariance has
        # rank 2 there; the radial direction carries no information).
        B = np.linalg.svd(I2[None])[2][1:]  # (2, 3) orthonormal basis ⟂ I2
        dt, Ct = B @ diff, B @ C @ B.T
        m.append(float(np.sqrt(dt @ np.linalg.solve(Ct, dt))))
        lrel.append(np.linalg.norm(diff))
        l1 = np.array([np.cross([s[0], s[1], 1], [s[2], s[3], 1]) for s in s1])
        l2 = np.array([np.cross([s[0], s[1], 1], [s[2], s[3], 1]) for s in s2])
        planes = np.array([sv.line_from_two_views(Q1, u, Q2, v) for u, v in zip(l1, l2)])
        Ir = sv.four_line_invariants(planes, representation="planes").invariant
        lrec.append(np.linalg.norm(Ir * np.sign(Ir @ I3) - I3))
    assert len(m) > 200
    print(f"\n{name} views {a},{b}: corner σ = {sig:.2f} px, line σ = {lsig:.2f} px")
    print(f"  six points ({len(z) // 3} groups): two-view vs p3d median relative difference "
          f"{np.median(relative):.3g}, median |z| = {np.median(z):.2f} (Gaussian 0.67); "
          f"projective reconstruction vs p3d {np.median(rec_rel):.3g}")
    print(f"  four lines ({len(m)} groups): two-view vs l3d median ‖ΔI‖ {np.median(lrel):.3g}, "
          f"median Mahalanobis {np.median(m):.2f} (χ₂ 1.18); reconstruction vs l3d {np.median(lrec):.3g}")
    # Within what the propagated covariance predicts: the normalised differences have the
    # median a correct covariance gives, up to a factor of 2 for what it leaves out (the p3d /
    # l3d errors and VGG's F).
    assert np.median(z) < 2 * 0.674
    assert np.median(m) < 2 * 1.177
    # The projective reconstruction carries exactly the two-view information.
    assert np.median(rec_rel) < 2 * np.median(relative) + 1e-9


@pytest.mark.parametrize("name,a,b,c", VGG)
def test_vgg_transfer_into_a_third_view_by_each_method(shared_data, name, a, b, c):
    d = sv.load_vgg_dataset(str(shared_data / "vgg" / name))
    tri = [p for p, t in enumerate(d.tracks) if t[a] >= 0 and t[b] >= 0 and t[c] >= 0]
    g = RNG(5)
    g.shuffle(tri)
    ref, test = tri[: len(tri) // 2], tri[len(tri) // 2:]
    pts = lambda ids, v: np.array([d.corners[v][d.tracks[p][v]] for p in ids])
    r1, r2, r3 = pts(ref, a), pts(ref, b), pts(ref, c)
    q1, q2, q3 = pts(test, a), pts(test, b), pts(test, c)
    # Everything estimated from the reference correspondences only (no VGG cameras).
    F13, F23 = sv.fundamental_eight_point(r1, r3), sv.fundamental_eight_point(r2, r3)
    results = {
        "epipolar": sv.epipolar_transfer(F13, F23, q1, q2),
        "trifocal (linear)": sv.trifocal_transfer(sv.estimate_trifocal_tensor(r1, r2, r3), q1, q2),
        "reconstruction + DLT": sv.transfer_by_reconstruction(r1, r2, r3, q1, q2),
        "trifocal (VGG cameras)": sv.trifocal_transfer(sv.trifocal_tensor(*(d.cameras[v] for v in (a, b, c))), q1, q2),
    }
    print(f"\n{name}: views {a},{b} → {c}, {len(ref)} reference / {len(test)} test points")
    med = {}
    for method, res in results.items():
        ok = ~np.array(res["degenerate"])
        err = np.linalg.norm(res["points"][ok] - q3[ok], axis=1)
        med[method] = float(np.median(err))
        print(f"  {method:24s} median {med[method]:.2f} px, 90 % {np.quantile(err, 0.9):.2f} px, "
              f"{int((~ok).sum())} flagged critical")
    assert all(np.isfinite(v) for v in med.values())
    # The methods estimated from the reference correspondences alone stay within a small factor
    # of transfer with VGG's own (all-view) cameras; epipolar transfer is reported (its
    # trifocal-plane weakness is what §6 describes) but not bounded.
    base = med["trifocal (VGG cameras)"]
    for method in ("trifocal (linear)", "reconstruction + DLT"):
        assert med[method] < 4 * base, (method, med[method], base)


def test_covariance_of_butterfly_gros_quan_and_stratified_invariants():
    g = RNG(11)
    r, P1, P2 = random_cameras(321)
    F = sv.fundamental_from_projections(P1, P2)
    X = np.array([r.point_near_origin() for _ in range(6)])
    L = np.array([r.point_near_origin(), r.point_near_origin()])
    px = lambda P, Y: (P @ Y.T).T[:, :2] / (P @ Y.T).T[:, 2:]
    x1, x2 = px(P1, X), px(P2, X)
    s1 = np.r_[px(P1, L).ravel()]
    s2 = np.r_[px(P2, L).ravel()]
    sigma = 0.05  # pixels
    v, var = sv.four_points_one_line_invariant(F, x1[:4], x2[:4], s1, s2, sigma=sigma)
    f = lambda z: sv.four_points_one_line_invariant(F, z[:8].reshape(4, 2), z[8:16].reshape(4, 2), z[16:20], z[20:])
    mc = monte_carlo(f, np.r_[x1[:4].ravel(), x2[:4].ravel(), s1, s2], sigma, 3000, g)
    assert abs(np.sqrt(mc[0, 0] / var) - 1) < 0.10
    v, C = sv.six_points_gros_quan_invariants(F, x1, x2, sigma=sigma)
    f = lambda z: sv.six_points_gros_quan_invariants(F, z[:12].reshape(6, 2), z[12:].reshape(6, 2))
    mc = monte_carlo(f, np.r_[x1.ravel(), x2.ravel()], sigma, 3000, g)
    assert np.allclose(np.sqrt(np.diag(mc)), np.sqrt(np.diag(C)), rtol=0.10)
    # Butterfly in one image.
    A, B = r.point_near_origin()[:3], r.point_near_origin()[:3]
    u, w = r.point_near_origin()[:3], r.point_near_origin()[:3]
    wing = lambda d: np.r_[A + g.uniform(-1, 1) * (B - A) + g.uniform(0.3, 1) * d, 1]
    Bf = np.array([np.r_[A, 1], np.r_[B, 1], wing(u), wing(u), wing(w), wing(w)])
    xb = px(P1, Bf)
    v, var = sv.butterfly_invariant(xb, sigma=sigma)
    mc = monte_carlo(sv.butterfly_invariant, xb, sigma, 3000, g)
    assert abs(np.sqrt(mc[0, 0] / var) - 1) < 0.10
    # Stratified (affine) invariants of noisy 3D points.
    Y = g.normal(size=(6, 3))
    res = sv.invariants("affine", Y, known="affine", sigma=0.001)
    mc = monte_carlo(lambda z: sv.invariants("affine", z, known="affine")["values"], Y, 0.001, 3000, g)
    assert np.allclose(np.sqrt(np.diag(mc)), np.sqrt(np.diag(res["covariance"])), rtol=0.10)
