import numpy as np
import pytest

import stratview as sv
from conftest import TOL, rel, rel_up_to_scale


@pytest.fixture(params=range(6), ids=lambda s: f"seed{s}")
def triplet(request):
    r = sv.Random(500 + request.param)
    return r, r.camera(), r.camera(), r.camera()


def fs(P1, P2, P3):
    return (sv.fundamental_from_projections(P1, P2), sv.fundamental_from_projections(P2, P3),
            sv.fundamental_from_projections(P1, P3))


def test_composition_relations(triplet):
    r, P1, P2, P3 = triplet
    t = sv.three_view_projective(P1, P2, P3)
    S13, b_e31 = sv.compose_projective(t.S12, t.e_N21, t.S23, t.e_N32, t.beta2, t.q_N2, t.gamma1,
                                       t.e_N12)
    assert rel(S13, t.S13) < TOL and rel(b_e31, t.beta1 * t.e_N31) < TOL
    H13, e31 = sv.compose_affine(sv.infinity_homography(P1, P2), sv.second_epipole(P1, P2),
                                 sv.infinity_homography(P2, P3), sv.second_epipole(P2, P3))
    assert rel(H13, sv.infinity_homography(P1, P3)) < TOL
    assert rel(e31, sv.second_epipole(P1, P3)) < TOL
    u12, u23, u13 = sv.unimodular(P1, P2), sv.unimodular(P2, P3), sv.unimodular(P1, P3)
    Q13, s31 = sv.compose_unimodular(u12.Q, u12.s, u23.Q, u23.s)
    assert rel(Q13, u13.Q) < TOL and rel(s31, u13.s) < TOL
    b1, b2 = sv.affine_epipole_ratios(sv.infinity_homography(P2, P3), t.e_N21, t.e_N31, t.e_N32)
    assert b1 == pytest.approx(t.beta1, rel=1e-9) and b2 == pytest.approx(t.beta2, rel=1e-9)
    R12, T12 = sv.relative_motion(P1, P2)
    R23, T23 = sv.relative_motion(P2, P3)
    R13, T13 = sv.relative_motion(P1, P3)
    a2 = np.linalg.norm(T23) / np.linalg.norm(T12)
    R, a1t13 = sv.compose_euclidean(R12, T12 / np.linalg.norm(T12), R23, T23 / np.linalg.norm(T23), a2)
    assert rel(R, R13) < TOL
    assert rel(a1t13, T13 / np.linalg.norm(T12)) < TOL
    alphas = sv.translation_ratios(R23, T12 / np.linalg.norm(T12), T23 / np.linalg.norm(T23),
                                   T13 / np.linalg.norm(T13))
    assert alphas[1] == pytest.approx(a2, rel=1e-9)


def test_three_view_from_fundamentals_reproduces_fs(triplet):
    r, P1, P2, P3 = triplet
    F12, F23, F13 = fs(P1, P2, P3)
    rec = sv.three_view_from_fundamentals(F12, F23, F13)
    assert np.allclose(rec.P1, np.hstack([np.eye(3), np.zeros((3, 1))]))
    assert rel_up_to_scale(sv.fundamental_from_projections(rec.P1, rec.P2), F12) < TOL
    assert rel_up_to_scale(sv.fundamental_from_projections(rec.P1, rec.P3), F13) < TOL
    assert rel_up_to_scale(sv.fundamental_from_projections(rec.P2, rec.P3), F23) < TOL
    assert rec.trifocal_residual.max() < 1e-10
    assert np.isfinite(rec.beta1) and rec.q_N1.shape == (3,)
    # Transfer with the recovered cameras.
    X = r.point_near_origin()
    x1, x2, x3 = P1 @ X, P2 @ X, P3 @ X
    pred = sv.predict_point(rec, x1[:2] / x1[2], x2[:2] / x2[2])
    assert np.linalg.norm(pred - x3[:2] / x3[2]) < 1e-6


def test_inconsistent_and_degenerate_triplets(triplet):
    r, P1, P2, P3 = triplet
    F12, F23, F13 = fs(P1, P2, P3)
    assert sv.trifocal_residual(F12, F13, sv.fundamental_from_projections(P2, r.camera())).max() > 1e-4
    C1, C2 = sv.optical_center(P1)[:3], sv.optical_center(P2)[:3]
    M = r.intrinsics() @ r.rotation()
    P3c = np.hstack([M, (-M @ (C1 + 2.0 * (C2 - C1)))[:, None]])  # collinear centres
    with pytest.raises(ValueError, match="collinear"):
        sv.three_view_from_fundamentals(F12, sv.fundamental_from_projections(P2, P3c),
                                        sv.fundamental_from_projections(P1, P3c))
    B = 0.4 * sv.optical_center(P1) + 0.6 * sv.optical_center(P2)  # on the baseline
    with pytest.raises(ValueError, match="critical"):
        sv.predict_point([P1, P2, P3], (P1 @ B)[:2] / (P1 @ B)[2], (P2 @ B)[:2] / (P2 @ B)[2])


def test_propagate_infinity_homography(triplet):
    r, P1, P2, P3 = triplet
    F12, F23, F13 = fs(P1, P2, P3)
    H23, H13 = sv.propagate_infinity_homography(F12, F23, F13, sv.infinity_homography(P1, P2))
    assert rel_up_to_scale(H23, sv.infinity_homography(P2, P3)) < 1e-8
    assert rel_up_to_scale(H13, sv.infinity_homography(P1, P3)) < 1e-8
    assert H23[2, 2] == pytest.approx(1.0)
    G = r.space_homography()
    plane, res = sv.plane_at_infinity_from_homography(P1 @ G, P2 @ G, sv.infinity_homography(P1, P2))
    assert res < 1e-10
    assert rel_up_to_scale(plane, G.T @ np.array([0, 0, 0, 1.0])) < 1e-9
    with pytest.raises(ValueError, match="compatible"):
        sv.propagate_infinity_homography(F12, F23, F13, np.random.default_rng(1).normal(size=(3, 3)))


@pytest.mark.parametrize("n", [2, 3, 5, 10])
def test_canonical_n_view_all_levels(n):
    r = sv.Random(900 + n)
    Ps = [r.camera() for _ in range(n)]
    for level, inv in [("projective", 11 * n - 15), ("affine", 11 * n - 12), ("euclidean", 11 * n - 7),
                       ("unimodular", 11 * n - 11), ("displacement", 11 * n - 6)]:
        c = sv.canonical_n_view(Ps, level)
        assert c.parameters.invariant == inv and c.parameters.total == 11 * n
        for P, I in zip(Ps, c.cameras):
            assert rel(I @ c.T, P) < 1e-9
    with pytest.raises(ValueError, match="level"):
        sv.canonical_n_view(Ps, "bogus")


def test_chain_of_views_and_resection():
    r = sv.Random(77)
    Ps = [r.camera() for _ in range(6)]
    graph = {(i, j): sv.fundamental_from_projections(Ps[i], Ps[j])
             for i in range(6) for j in range(i + 1, min(6, i + 3))}
    Q = sv.cameras_from_fundamental_graph(graph, 6)
    for (i, j), F in graph.items():
        assert rel_up_to_scale(sv.fundamental_from_projections(Q[i], Q[j]), F) < 1e-8
    with pytest.raises(ValueError, match="two are needed"):
        sv.cameras_from_fundamental_graph({(0, 1): graph[(0, 1)], (1, 2): graph[(1, 2)]}, 3)
    X = np.array([r.point_near_origin() for _ in range(10)])
    x = (Ps[0] @ X.T).T
    assert rel_up_to_scale(sv.resect_camera(X, x[:, :2] / x[:, 2:]), Ps[0]) < 1e-9
    with pytest.raises(ValueError, match="at least 6"):
        sv.resect_camera(X[:4], x[:4])


def test_relative_affine_frame(triplet):
    r, P1, P2, P3 = triplet
    plane = np.array([0.2, 0.1, 1.0, -0.3])
    F12, F13 = sv.fundamental_from_projections(P1, P2), sv.fundamental_from_projections(P1, P3)
    a = sv.relative_affine_cameras(F12, sv.plane_homography_from_projections(P1, P2, plane))
    b = sv.relative_affine_cameras(F13, sv.plane_homography_from_projections(P1, P3, plane))
    X = np.array([r.point_near_origin() for _ in range(8)])
    x1, x2, x3 = [(P @ X.T).T for P in (P1, P2, P3)]
    Xa, Xb = sv.triangulate_points(*a, x1, x2), sv.triangulate_points(*b, x1, x3)
    wa = Xa[:, 3] / np.einsum("ij,ij->i", Xa[:, :3], x1) * np.einsum("ij,ij->i", x1, x1)
    wb = Xb[:, 3] / np.einsum("ij,ij->i", Xb[:, :3], x1) * np.einsum("ij,ij->i", x1, x1)
    ratio = wb / wa
    assert np.ptp(ratio) < 1e-7 * abs(ratio[0])  # X_b = diag(1, 1, 1, λ) X_a: an affinity
    c = sv.canonical_relative_affine(P1, P2, plane)
    assert rel(c.first @ c.T, P1) < TOL and rel(c.second @ c.T, P2) < TOL


def test_eight_point_and_bundle_adjustment():
    r = sv.Random(5)
    P1, P2 = r.camera(), r.camera()
    X = np.array([r.point_near_origin() for _ in range(40)])
    x1, x2 = [(P @ X.T).T for P in (P1, P2)]
    x1 = x1[:, :2] / x1[:, 2:]
    x2 = x2[:, :2] / x2[:, 2:]
    F = sv.fundamental_eight_point(x1, x2)
    assert rel_up_to_scale(F, sv.fundamental_from_projections(P1, P2)) < 1e-6
    assert sv.sampson_distance(F, x1, x2).max() < 1e-6
    noisy1 = x1 + np.random.default_rng(0).normal(0, 1.0, x1.shape)
    Fn = sv.fundamental_eight_point(noisy1, x2)
    Q1, Q2 = sv.cameras_from_fundamental(Fn)
    Xh = sv.triangulate_points(Q1, Q2, noisy1, x2)
    n = len(X)
    ba = sv.bundle_adjust_projective([Q1, Q2], Xh, np.r_[np.zeros(n), np.ones(n)],
                                     np.r_[np.arange(n), np.arange(n)], np.vstack([noisy1, x2]))
    assert ba.final_rms <= ba.initial_rms
    assert ba.points.shape == (n, 4)
    gn = sv.bundle_adjust_projective([Q1, Q2], Xh, np.r_[np.zeros(n), np.ones(n)],
                                     np.r_[np.arange(n), np.arange(n)], np.vstack([noisy1, x2]),
                                     initial_trust_region_radius=1e8)  # nearly Gauss–Newton
    assert abs(ba.final_rms - gn.final_rms) <= 1e-6 * ba.final_rms
    with pytest.raises(ValueError, match="initial_trust_region_radius"):
        sv.bundle_adjust_projective([Q1, Q2], Xh, np.zeros(2 * n), np.r_[np.arange(n), np.arange(n)],
                                    np.vstack([noisy1, x2]), initial_trust_region_radius=-1.0)
    with pytest.raises(ValueError, match="at least 8"):
        sv.fundamental_eight_point(x1[:7], x2[:7])


def _matches(d, a, b):
    t = d.tracks
    m = (t[:, a] >= 0) & (t[:, b] >= 0)
    return d.corners[a][t[m, a]], d.corners[b][t[m, b]]


@pytest.mark.parametrize("name", ["Merton-College-I", "Merton-College-II"])
def test_vgg_three_views(shared_data, name):
    d = sv.load_vgg_dataset(str(shared_data / "vgg" / name))
    P = d.cameras
    F12, F23, F13 = fs(P[0], P[1], P[2])
    rec = sv.three_view_from_fundamentals(F12, F23, F13)
    G, res = sv.transform_between_camera_pairs(P[0], P[1], rec.P1, rec.P2)
    assert rel_up_to_scale(P[2] @ G, rec.P3) < 1e-6
    G12 = sv.fundamental_eight_point(*_matches(d, 0, 1))
    G23 = sv.fundamental_eight_point(*_matches(d, 1, 2))
    G13 = sv.fundamental_eight_point(*_matches(d, 0, 2))
    est = sv.three_view_from_fundamentals(G12, G23, G13)
    # RMS reprojection of the tracks seen in all three views through the estimated cameras.
    t = d.tracks
    full = np.all(t[:, :3] >= 0, axis=1)
    errs = []
    for p in np.where(full)[0]:
        xs = np.array([d.corners[v][t[p, v]] for v in range(3)])
        Xp = sv.triangulate(est.cameras, xs, refine=True)
        errs.append(sv.reprojection_error(est.cameras, xs, Xp))
    rms = float(np.sqrt(np.mean(np.square(errs))))
    print(f"[vgg {name}] 8-point F's → three-view cameras: RMS reprojection {rms:.3f} px "
          f"over {full.sum()} three-view tracks")
    assert rms < 10.0


def test_bundle_adjustment_rejects_non_integer_indices():
    P = [np.hstack([np.eye(3), np.zeros((3, 1))]), np.hstack([np.eye(3), np.ones((3, 1))])]
    X = np.array([[0.1, 0.2, 3.0, 1.0]])
    xy = np.array([[0.03, 0.07], [0.4, 0.5]])
    with pytest.raises(ValueError, match="integers"):
        sv.bundle_adjust_projective(P, X, np.array([0, np.nan]), np.array([0, 0]), xy)
    with pytest.raises(ValueError, match="integers"):
        sv.bundle_adjust_metric(P, X[:, :3], np.array([0, 0.5]), np.array([0, 0]), xy)
    with pytest.raises(ValueError, match=r"shape \(N, 4\)"):
        sv.bundle_adjust_projective(P, X[:, :3], np.array([0, 1]), np.array([0, 0]), xy)


def four_digits(M):
    """M as a paper prints it: every entry to 4 significant digits."""
    M = np.asarray(M, float)
    return np.array([float(f"{x:.4g}") for x in M.ravel()]).reshape(M.shape)


def test_measured_matrices_printed_to_four_digits_are_accepted(triplet):
    # Issue 18 item 4: F's and H∞ rounded to 4 significant digits are consistent only to ~1e-4;
    # the §6.3 propagation, the three-view local → global and the plane vector accept them and
    # agree with the exact results to about 1e-3.
    r, P1, P2, P3 = triplet
    F12, F23, F13 = fs(P1, P2, P3)
    H12 = sv.infinity_homography(P1, P2)
    exact = sv.propagate_infinity_homography(F12, F23, F13, H12)
    rounded = sv.propagate_infinity_homography(four_digits(F12), four_digits(F23), four_digits(F13), four_digits(H12))
    for a, b in zip(exact, rounded):
        assert rel_up_to_scale(b, a) < 2e-3
    t = sv.three_view_from_fundamentals(four_digits(F12), four_digits(F23), four_digits(F13))
    assert max(t.trifocal_residual) < 1e-2
    F = four_digits(F12)
    e1, e2 = sv.epipoles(F)
    e1x, e2x = sv.epipoles(F12)
    assert rel_up_to_scale(e1, e1x) < 1e-3 and rel_up_to_scale(e2, e2x) < 1e-3
    r_exact = sv.plane_vector(H12, F12)
    r_meas = sv.plane_vector(four_digits(H12), F)
    assert np.linalg.norm(r_meas - r_exact) < 2e-3 * max(1.0, np.linalg.norm(r_exact))
    # Beyond measurement precision the matrices are still refused.
    with pytest.raises(ValueError, match="rank 3"):
        sv.epipoles(F12 + 0.01 * np.linalg.norm(F12) * np.eye(3))
    with pytest.raises(ValueError, match="compatible"):
        sv.plane_vector(H12 + 0.05 * np.linalg.norm(H12) * np.eye(3), F12)
