import numpy as np
import pytest

import stratview as sv
from conftest import rel, rel_up_to_scale


def zero_skew_intrinsics(r):
    A = r.intrinsics()
    A[0, 1] = 0.0
    return A


@pytest.mark.parametrize("seed", range(10))
def test_two_motions_give_the_intrinsics(seed):
    r = sv.Random(2000 + seed)
    A = r.intrinsics()
    P = [r.camera_with_intrinsics(A) for _ in range(3)]
    res = sv.calibrate_from_infinity_homographies(
        [sv.infinity_homography(P[0], P[1]), sv.infinity_homography(P[0], P[2])])
    assert res.status == "ok"
    assert rel(res.best.A, A) < 1e-8
    assert rel(sv.update_calibration(A, sv.infinity_homography(P[0], P[1])), A) < 1e-9


@pytest.mark.parametrize("seed", range(10))
def test_one_motion_family_and_zero_skew_roots(seed):
    r = sv.Random(3000 + seed)
    A = zero_skew_intrinsics(r)
    P1, P2 = r.camera_with_intrinsics(A), r.camera_with_intrinsics(A)
    H = sv.infinity_homography(P1, P2)
    fam = sv.calibrate_from_infinity_homographies([H])
    assert len(fam.family) == 2 and fam.best is None and "family" in fam.status
    res = sv.calibrate_from_infinity_homographies([H], zero_skew=True)
    assert any((not c.degenerate) and rel(c.A, A) < 1e-7 for c in res.candidates)
    assert all(c.reason for c in res.candidates if c.degenerate)
    pp = sv.calibrate_from_infinity_homographies([H], principal_point=A[:2, 2])
    assert rel(pp.best.A, A) < 1e-7


def test_moduli_and_degenerate_inputs():
    r = sv.Random(4)
    A = r.intrinsics()
    P1, P2 = r.camera_with_intrinsics(A), r.camera_with_intrinsics(A)
    m = sv.infinity_homography_moduli(sv.infinity_homography(P1, P2))
    assert np.allclose(m, 1.0, atol=1e-9)
    B = A.copy()
    B[0, 0] *= 1.4
    assert not sv.moduli_suggest_equal_intrinsics(
        sv.infinity_homography(P1, r.camera_with_intrinsics(B)), 1e-3)
    assert "pure translation" in sv.calibrate_from_infinity_homographies([np.eye(3)]).status
    with pytest.raises(ValueError):
        sv.calibrate_from_infinity_homographies([np.zeros((3, 3))])
    with pytest.raises(ValueError, match="shape"):
        sv.calibrate_from_infinity_homographies([np.eye(3)], principal_point=[1.0, 2.0, 3.0])


def test_vanishing_points_and_far_points():
    r = sv.Random(8)
    P1, P2 = r.camera(), r.camera()
    F = sv.fundamental_from_projections(P1, P2)
    D = np.array([[r.point_near_origin()[0], 1.0, 0.3, 0.0] for _ in range(3)]) + \
        np.array([[0, 0, 0, 0], [0.5, -1, 2, 0], [1, 1, -1, 0]])
    v1, v2 = (P1 @ D.T).T, (P2 @ D.T).T
    H = sv.infinity_homography_from_vanishing_points(F, v1, v2)
    assert rel_up_to_scale(H, sv.infinity_homography(P1, P2)) < 1e-8
    X = np.array([[1000.0, 200, -300, 1], [-500, 800, 900, 1], [300, -900, 100, 1], [700, 700, 700, 1]])
    Hf = sv.infinity_homography_from_far_points(F, (P1 @ X.T).T, (P2 @ X.T).T)
    assert rel_up_to_scale(Hf, sv.infinity_homography(P1, P2)) < 0.05  # an approximation


@pytest.mark.parametrize("seed", range(5))
def test_upgrade_ladder_constant_intrinsics(seed):
    r = sv.Random(6000 + seed)
    A = r.intrinsics()
    G = r.space_homography()
    P = [r.camera_with_intrinsics(A) for _ in range(5)]
    Q = [p @ G for p in P]
    X = np.array([r.point_near_origin() for _ in range(5)])
    Xq = np.linalg.solve(G, X.T).T  # the same points in Q's frame
    res, Xm = sv.upgrade(Q, points=Xq)
    assert res.status == "ok", res.status
    for Ai in res.A:
        assert rel(Ai, A) < 1e-8
    plane, _ = sv.locate_plane_at_infinity(Q)
    assert rel_up_to_scale(plane, G.T @ np.array([0, 0, 0, 1.0])) < 1e-7
    # Metric points reproject like the originals.
    for Pm, Pq in zip(res.cameras, Q):
        assert rel_up_to_scale(Pm @ Xm[0], Pq @ Xq[0]) < 1e-9
    assert abs(sv.modulus_residual(sv.infinity_homography(P[0], P[1]))) < 1e-12
    with pytest.raises(ValueError, match="at least 3"):
        sv.locate_plane_at_infinity(Q[:2])


def test_metric_bundle_adjustment_after_upgrade():
    r = sv.Random(77)
    A = r.intrinsics()
    A[0, 1] = 0.0
    G = r.space_homography()
    P = [r.camera_with_intrinsics(A) for _ in range(5)]
    X = np.array([r.point_near_origin()[:3] for _ in range(40)])
    g = np.random.default_rng(0)
    ci, pi, xy = [], [], []
    for i, Pi in enumerate(P):
        h = (Pi @ np.c_[X, np.ones(len(X))].T).T
        ci += [i] * len(X)
        pi += list(range(len(X)))
        xy.append(h[:, :2] / h[:, 2:] + g.normal(0, 0.5, (len(X), 2)))
    xy = np.vstack(xy)
    res, Xm = sv.upgrade([p @ G for p in P], points=np.linalg.solve(G, np.c_[X, np.ones(len(X))].T).T)
    assert res.status == "ok"
    ba = sv.bundle_adjust_metric(res.cameras, Xm[:, :3] / Xm[:, 3:], np.array(ci), np.array(pi), xy,
                                 huber_delta=2.0)
    assert ba.final_rms < ba.initial_rms
    assert abs(ba.A[0][0, 0] - A[0, 0]) < 0.02 * A[0, 0]
    assert len(ba.cameras) == 5
    with pytest.raises(ValueError, match="shape"):
        sv.bundle_adjust_metric(res.cameras, Xm, np.array(ci), np.array(pi), xy)
