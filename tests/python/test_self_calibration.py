import pathlib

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
    assert res.status == "ok" and res.outcome == sv.CalibrationOutcome.ok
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
    assert fam.outcome == sv.CalibrationOutcome.one_parameter_family
    res = sv.calibrate_from_infinity_homographies([H], zero_skew=True)
    assert res.outcome in (sv.CalibrationOutcome.one_parameter_family,
                           sv.CalibrationOutcome.no_valid_root)
    assert any((not c.degenerate) and rel(c.A, A) < 1e-7 for c in res.candidates)
    assert all(c.reason for c in res.candidates if c.degenerate)
    pp = sv.calibrate_from_infinity_homographies([H], principal_point=A[:2, 2])
    assert rel(pp.best.A, A) < 1e-7
    assert sv.is_non_singular_homography(H)
    singular = H.copy()
    singular[2] = singular[0] + singular[1]
    assert not sv.is_non_singular_homography(singular)
    assert not sv.is_non_singular_homography(np.full((3, 3), np.nan))
    with pytest.raises(ValueError, match="singular"):
        sv.calibrate_from_infinity_homographies([singular])


def test_moduli_and_degenerate_inputs():
    r = sv.Random(4)
    A = r.intrinsics()
    P1, P2 = r.camera_with_intrinsics(A), r.camera_with_intrinsics(A)
    m = sv.infinity_homography_moduli(sv.infinity_homography(P1, P2))
    assert np.allclose(m, 1.0, atol=1e-9)
    assert abs(sv.infinity_homography_moduli_spread(-2 * sv.infinity_homography(P1, P2)) - 1) < 1e-9
    assert sv.infinity_homography_moduli_spread(np.zeros((3, 3))) == np.inf
    B = A.copy()
    B[0, 0] *= 1.4
    assert not sv.moduli_suggest_equal_intrinsics(
        sv.infinity_homography(P1, r.camera_with_intrinsics(B)), 1e-3)
    pure = sv.calibrate_from_infinity_homographies([np.eye(3)])
    assert "pure translation" in pure.status and pure.outcome == sv.CalibrationOutcome.pure_translation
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


def project(P, X, sigma=0.0, g=None):
    """Observations (camera_idx, point_idx, xy) of Euclidean points X (N, 3)."""
    ci, pi, xy = [], [], []
    Xh = np.c_[X, np.ones(len(X))]
    for i, Pi in enumerate(P):
        h = (Pi @ Xh.T).T
        ci += [i] * len(X)
        pi += list(range(len(X)))
        noise = g.normal(0, sigma, (len(X), 2)) if sigma > 0 else 0.0
        xy.append(h[:, :2] / h[:, 2:] + noise)
    return np.array(ci), np.array(pi), np.vstack(xy)


def distorted_scene(seed, n=5, npts=30, A=None, sigma=0.0):
    r = sv.Random(seed)
    A = zero_skew_intrinsics(r) if A is None else A
    G = r.space_homography()
    P = [r.camera_with_intrinsics(A) for _ in range(n)]
    X = np.array([r.point_near_origin()[:3] for _ in range(npts)])
    obs = project(P, X, sigma, np.random.default_rng(seed))
    Xq = np.linalg.solve(G, np.c_[X, np.ones(len(X))].T).T
    return A, G, P, [p @ G for p in P], X, Xq, obs


@pytest.mark.parametrize("seed", range(5))
def test_upgrade_ladder_constant_intrinsics(seed):
    A, G, P, Q, X, Xq, obs = distorted_scene(6000 + seed)
    res = sv.upgrade(Q, points=Xq, observations=obs)
    assert res.status == "ok", res.report()
    assert len(res.A) == 5 and all(rel(Ai, A) < 1e-8 for Ai in res.A)
    assert rel_up_to_scale(res.plane_at_infinity, G.T @ np.array([0, 0, 0, 1.0])) < 1e-7
    assert res.metric_rms < 1e-6 and res.intrinsics == "constant"
    assert [s.name for s in res.stages][:2] == ["input", "projective refinement"]
    assert "| stage | method | status | s |" in res.report()
    # Each stage's wall time, from the end of the previous one: they add up to the call's.
    assert all(st.seconds >= 0.0 for st in res.stages) and sum(st.seconds for st in res.stages) > 0.0
    # Metric points reproject onto the observations; the first two centres are 1 apart.
    for c, p, xy in zip(*obs):
        x = res.cameras[c] @ res.points[p]
        assert np.allclose(x[:2] / x[2], xy, atol=1e-6)
    C = [sv.optical_center(Pm) for Pm in res.cameras[:2]]
    assert abs(np.linalg.norm(C[1] - C[0]) - 1.0) < 1e-9
    # The cameras alone (no observations): the exact gates decide.
    res2 = sv.upgrade(Q)
    assert res2.status == "ok" and rel(res2.A[0], A) < 1e-8
    plane, sol = sv.locate_plane_at_infinity(Q)
    assert rel_up_to_scale(plane, G.T @ np.array([0, 0, 0, 1.0])) < 1e-7
    assert abs(sv.modulus_residual(sv.infinity_homography(P[0], P[1]))) < 1e-12
    # Minima whose H∞ eigenvalue moduli differ by more than max_moduli_ratio are not kept.
    po = sv.PlaneAtInfinityOptions()
    assert po.max_moduli_ratio == 2.0 and sol.starts_unequal_moduli >= 0
    po.max_moduli_ratio = 0.5
    with pytest.raises(ValueError, match="max_moduli_ratio"):
        sv.locate_plane_at_infinity(Q, options=po)
    with pytest.raises(ValueError, match="at least 3"):
        sv.locate_plane_at_infinity(Q[:2])


def test_upgrade_noisy_observations_and_metric_bundle_adjustment():
    r = sv.Random(77)
    A = r.intrinsics()
    A[0, 1] = 0.0
    A, G, P, Q, X, Xq, obs = distorted_scene(77, n=6, npts=60, A=A, sigma=0.5)
    res = sv.upgrade(Q, points=Xq, observations=obs)
    assert res.status == "ok", res.report()
    assert abs(res.A[0][0, 0] - A[0, 0]) < 0.02 * A[0, 0]
    assert res.metric_rms <= 1.05 * res.projective_rms
    ba = sv.bundle_adjust_metric(res.cameras, res.points[:, :3], *obs, huber_delta=2.0,
                                 square_pixels=False)
    assert ba.final_rms <= ba.initial_rms + 1e-9 and len(ba.cameras) == 6
    # A looser function tolerance stops no later, near the same fit (from a perturbed start).
    Ps = [p + 1e-4 * np.linalg.norm(p) * np.sin(np.arange(12.0) + i).reshape(3, 4)
          for i, p in enumerate(res.cameras)]
    tight = sv.bundle_adjust_metric(Ps, res.points[:, :3], *obs, function_tolerance=1e-10)
    loose = sv.bundle_adjust_metric(Ps, res.points[:, :3], *obs, function_tolerance=1e-3)
    assert loose.iterations <= tight.iterations and loose.final_rms <= 1.05 * tight.final_rms
    with pytest.raises(ValueError, match="shape"):
        sv.bundle_adjust_metric(res.cameras, res.points, *obs)
    with pytest.raises(ValueError, match="function_tolerance"):
        sv.bundle_adjust_metric(res.cameras, res.points[:, :3], *obs, function_tolerance=0.0)
    # Levenberg–Marquardt's first trust region (default 1e4, Ceres'): large, the same optimum —
    # in fewer iterations from near it.
    near = [p + 1e-6 * np.linalg.norm(p) * np.sin(np.arange(12.0) + i).reshape(3, 4)
            for i, p in enumerate(res.cameras)]
    runs = {tr: sv.bundle_adjust_metric(start, res.points[:, :3], *obs, function_tolerance=1e-10,
                                        initial_trust_region_radius=tr)
            for start in [near] for tr in (1e4, 1e8)}
    assert runs[1e8].iterations < runs[1e4].iterations
    assert runs[1e8].final_rms == pytest.approx(runs[1e4].final_rms, rel=1e-8)
    far = sv.bundle_adjust_metric(Ps, res.points[:, :3], *obs, function_tolerance=1e-10,
                                  initial_trust_region_radius=1e8)
    assert far.final_rms == pytest.approx(tight.final_rms, rel=1e-8)
    with pytest.raises(ValueError, match="initial_trust_region_radius"):
        sv.bundle_adjust_metric(Ps, res.points[:, :3], *obs, initial_trust_region_radius=0.0)


def test_metric_bundle_adjustment_without_observations_of_view_0():
    """The first observed view holds the gauge; view 0, unobserved, keeps its start (this
    aborted the process inside Ceres before)."""
    g = np.random.default_rng(5)
    A = np.array([[800.0, 0, 320], [0, 800, 240], [0, 0, 1]])
    A, G, P, Q, X, Xq, obs = distorted_scene(5, n=5, npts=40, A=A, sigma=0.5)
    ci, pi, xy = obs
    keep = ci != 0
    start = [A @ np.c_[sv.decompose_camera(p).R, sv.decompose_camera(p).T] for p in P]
    Xs = X + g.normal(0, 1e-3, X.shape)
    ba = sv.bundle_adjust_metric(start, Xs, ci[keep], pi[keep], xy[keep])
    assert np.isfinite(ba.final_rms) and ba.final_rms < 0.8
    for i in (0, 1):  # poses at their starts (the shared intrinsics moved)
        d = sv.decompose_camera(start[i])
        assert np.allclose(ba.R[i], d.R, atol=1e-12) and np.allclose(ba.t[i], d.T, atol=1e-9)
    assert not np.allclose(ba.R[2], sv.decompose_camera(start[2]).R, atol=1e-9)


def test_stratification_diagnostic_reports_the_deviation_of_one_upgrade():
    """The metric cameras as P_i·ℋ for one ℋ: the focal length's deviation is reported (small on
    a well-conditioned scene; a diagnostic, not a gate)."""
    A = np.array([[900.0, 0, 320], [0, 900, 240], [0, 0, 1]])
    A, G, P, Q, X, Xq, obs = distorted_scene(21, n=8, npts=80, A=A, sigma=0.5)
    res = sv.upgrade(Q, points=Xq, observations=obs)
    assert res.status == "ok", res.report()
    st = [s for s in res.stages if s.name == "critical motions (metric)"][0]
    assert 0.0 <= st.values["focal deviation of P·ℋ (median)"] < 0.01
    assert st.values["focal deviation of P·ℋ (median)"] <= st.values["focal deviation of P·ℋ (max)"]


def test_metric_focal_uncertainty_matches_a_profile_of_the_cost():
    """Gauss–Newton 1σ of f at the metric optimum against two adjustments with f held at
    f̂(1 ± 2 %): σ = 0.02 / √(Δχ²/2), Δχ² in units of the residual variance."""
    A, G, P, Q, X, Xq, obs = distorted_scene(78, n=6, npts=60, sigma=0.5)
    o = sv.MetricBundleOptions()
    o.zero_skew = True
    fit = sv.bundle_adjust_metric_with(P, X, *obs, o)
    u = sv.metric_focal_uncertainty(fit, *obs, o)
    m = len(obs[0])
    S = fit.final_rms ** 2 * m
    dof = 2 * m - (3 * 60 + 6 * 5 - 1 + 4)
    dchi2 = 0.0
    for delta in (-0.02, 0.02):
        cams = []
        for Ai, R, t in zip(fit.A, fit.R, fit.t):
            Ad = np.array(Ai) @ np.diag([1 + delta, 1 + delta, 1.0])
            Ad[:, 2] = np.array(Ai)[:, 2]
            cams.append(Ad @ np.hstack([R, np.reshape(t, (3, 1))]))
        held = sv.MetricBundleOptions()
        held.zero_skew = True
        held.refine_focal = held.refine_aspect = False
        b = sv.bundle_adjust_metric_with(cams, fit.points, *obs, held)
        dchi2 += (b.final_rms ** 2 * m - S) / (S / dof)
    assert u == pytest.approx(0.02 / np.sqrt(dchi2 / 2), rel=0.05)
    held = sv.MetricBundleOptions()
    held.refine_focal = False
    assert sv.metric_focal_uncertainty(fit, *obs, held) == -1.0
    with pytest.raises(ValueError, match="out of range"):
        sv.metric_focal_uncertainty(fit, obs[0], obs[1] + 1000, obs[2], o)


def test_metric_focal_uncertainty_leaves_out_a_point_at_infinity():
    """A point whose rays are parallel to rounding (far background: castle-P30 photos 20–27 hold
    35) does not fix its position; it is left out of the analysis instead of making the whole
    1σ undefined (−1)."""
    A, G, P, Q, X, Xq, obs = distorted_scene(79, n=6, npts=60, sigma=0.5)
    o = sv.MetricBundleOptions()
    o.zero_skew = True
    o.function_tolerance, o.max_iterations = 1e-15, 500  # both fits at the optimum
    fit = sv.bundle_adjust_metric_with(P, X, *obs, o)
    ref = sv.metric_focal_uncertainty(fit, *obs, o)
    C0 = sv.optical_center(P[0])
    C0 = C0[:3] / C0[3]
    Xfar = C0 + 1e9 * np.asarray(P[0])[2, :3] / np.linalg.norm(np.asarray(P[0])[2, :3])
    cams = [np.asarray(c) for c in fit.cameras]
    far = [(c @ np.r_[Xfar, 1.0]) for c in cams]
    ci = np.r_[obs[0], np.arange(6)]
    pi = np.r_[obs[1], np.full(6, 60)]
    xy = np.r_[obs[2], np.array([x[:2] / x[2] for x in far])]
    pts = np.r_[np.asarray(fit.points), [Xfar]]
    with_far = sv.bundle_adjust_metric_with(cams, pts, ci, pi, xy, o)
    u = sv.metric_focal_uncertainty(with_far, ci, pi, xy, o)
    assert ref > 0.0 and u == pytest.approx(ref, rel=1e-6)


def test_principal_point_uncertainty_matches_the_errors_on_exact_model_data():
    """On data the model describes exactly (pinhole cameras, N(0, 0.5²) px noise) the principal
    point's Gauss–Newton 1σ is the size of its actual error: over 12 scenes the normalised
    errors (estimate − truth)/σ have an RMS near 1 and none beyond 4.5; the 1σ is also in the
    stage report."""
    z = []
    for seed in range(12):
        A = np.array([[900.0, 0, 320], [0, 900, 240], [0, 0, 1]])
        A, G, P, Q, X, Xq, obs = distorted_scene(9100 + seed, n=8, npts=80, A=A, sigma=0.5)
        res = sv.upgrade(Q, points=Xq, observations=obs)
        assert res.status == "ok", res.report()
        s = np.asarray(res.principal_point_uncertainty)
        assert s.shape == (2,) and np.all(s > 0.0) and np.all(s < 20.0), s
        z.extend((np.asarray(res.A[0])[:2, 2] - A[:2, 2]) / s)
        values = {k: v for st in res.stages for k, v in st.values.items()}
        assert values["principal point x 1σ (px, Gauss–Newton)"] == pytest.approx(s[0])
    z = np.array(z)
    assert np.max(np.abs(z)) < 4.5 and 0.5 < np.sqrt(np.mean(z ** 2)) < 1.6, z


def test_metric_bundle_with_every_pose_held_calibrates_from_known_poses():
    """constant_views holding every pose: the poses stay as given and the intrinsics (shared,
    from a start 2 % off in f and 5 px in the principal point) are recovered from noise-free
    observations — calibration from known poses; a view out of range is a ValueError."""
    A, G, P, Q, X, Xq, obs = distorted_scene(79, n=6, npts=60)
    A0 = np.array(A, dtype=float) @ np.diag([1.02, 1.02, 1.0])
    A0[:, 2] = np.array(A)[:, 2] + np.array([5.0, -5.0, 0.0])
    start = []
    for Pi in P:
        Rt = np.linalg.solve(np.array(A), Pi)
        start.append(A0 @ Rt)
    o = sv.MetricBundleOptions()
    o.zero_skew = True
    o.constant_views = list(range(6))
    o.function_tolerance = 1e-12
    fit = sv.bundle_adjust_metric_with(start, X, *obs, o)
    assert fit.final_rms < 1e-6
    for Pi, Ri, ti in zip(P, fit.R, fit.t):
        Rt = np.linalg.solve(np.array(A), Pi)
        Rt = Rt / np.cbrt(np.linalg.det(Rt[:, :3]))
        assert np.allclose(np.c_[Ri, ti], Rt, atol=1e-9)
    Af = np.array(fit.A[0])
    assert np.allclose(Af[[0, 1, 0, 1], [0, 1, 2, 2]], np.array(A)[[0, 1, 0, 1], [0, 1, 2, 2]], rtol=1e-7)
    o.constant_views = [6]
    with pytest.raises(ValueError, match="constant_views"):
        sv.bundle_adjust_metric_with(start, X, *obs, o)


def test_upgrade_screened_search_matches_the_exhaustive_one():
    """The default fast path (no random modulus start after the dual-quadric and focal-sweep
    seeds; hypotheses screened, one refinement per distinct minimum) and the exhaustive settings
    give the same fit; the options are checked."""
    r = sv.Random(81)
    A = r.intrinsics()
    A[0, 1] = 0.0
    A, G, P, Q, X, Xq, obs = distorted_scene(81, n=7, npts=80, A=A, sigma=0.5)
    fast = sv.upgrade(Q, points=Xq, observations=obs)
    full = sv.upgrade(Q, points=Xq, observations=obs, verified_modulus_starts=1000, hypotheses_refined=0)
    assert fast.status == full.status == "ok", fast.report()
    assert abs(fast.metric_rms - full.metric_rms) <= 1e-4 * full.metric_rms
    assert abs(fast.A[0][0, 0] - full.A[0][0, 0]) <= 1e-4 * full.A[0][0, 0]
    tried = [dict(s.values)["starts_tried"] for res in (fast, full) for s in res.stages if s.name == "plane at infinity"]
    assert tried[0] < tried[1]
    for bad in (dict(hypotheses_refined=-1), dict(screen_iterations=0), dict(screen_points_per_view=0),
                dict(verified_modulus_starts=-2)):
        with pytest.raises(ValueError):
            sv.upgrade(Q, points=Xq, observations=obs, **bad)


@pytest.mark.parametrize("offset", [(30.0, -20.0), (0.0, 0.0)])
def test_ladder_prediction_skips_only_rungs_it_rules_out(offset):
    """predict_rungs: a principal-point prior 36 px off the truth is ruled out by the Gauss–Newton
    prediction (reported, within 5 % of the fitted rung's RMS) and every result is as with the rung
    fitted; a prior at the truth is fitted and chosen either way."""
    r = sv.Random(91)
    A = r.intrinsics()
    A[0, 1] = 0.0
    A[1, 1] = A[0, 0]
    A, G, P, Q, X, Xq, obs = distorted_scene(91, n=8, npts=120, A=A, sigma=0.5)
    prior = [A[:2, 2] + np.array(offset)]
    fast = sv.upgrade(Q, points=Xq, observations=obs, principal_points=prior)
    full = sv.upgrade(Q, points=Xq, observations=obs, principal_points=prior, predict_rungs=False)
    assert fast.status == full.status == "ok", fast.report()
    assert fast.model_chosen == full.model_chosen
    assert rel(fast.A[0], full.A[0]) < 1e-9 and fast.focal_uncertainty == pytest.approx(full.focal_uncertainty, rel=1e-9)
    values = lambda res: next(dict(st.values) for st in res.stages if st.name == "camera model")
    fitted = values(full)["principal point at prior rms"]
    if offset == (0.0, 0.0):
        assert fast.model_chosen == "principal point at prior", fast.report()
        assert "principal point at prior rms (predicted)" not in values(fast)
    else:
        assert values(fast)["principal point at prior rms (predicted)"] == pytest.approx(fitted, rel=0.05)
        assert "principal point at prior: not fitted (Gauss–Newton prediction" in fast.report()


def test_ladder_rung_predicted_to_win_is_adjusted_only_on_every_track():
    """With a calibration subset (the chosen rung adjusted on every track afterwards), square
    pixels on a square-pixel camera is chosen by its Gauss–Newton prediction without a fit on the
    subset, and the result is that of the ladder that adjusts every rung."""
    r = sv.Random(95)
    A = r.intrinsics()
    A[0, 1] = 0.0
    A[1, 1] = A[0, 0]
    A, G, P, Q, X, Xq, obs = distorted_scene(95, n=8, npts=150, A=A, sigma=0.5)
    fast = sv.upgrade(Q, points=Xq, observations=obs, calibration_points_per_view=30)
    full = sv.upgrade(Q, points=Xq, observations=obs, calibration_points_per_view=30, predict_rungs=False)
    assert fast.status == full.status == "ok", fast.report()
    assert fast.model_chosen == full.model_chosen == "square pixels", fast.report()
    values = lambda res: next(dict(st.values) for st in res.stages if st.name == "camera model")
    assert "square pixels rms (predicted)" in values(fast) and "square pixels rms" not in values(fast)
    assert "square pixels rms" in values(full)
    assert fast.A[0][1, 1] == fast.A[0][0, 0]
    assert rel(fast.A[0], full.A[0]) < 1e-5 and fast.metric_rms == pytest.approx(full.metric_rms, rel=1e-6)
    assert abs(fast.A[0][0, 0] - A[0, 0]) / A[0, 0] < 0.01


def test_upgrade_trust_region_reaches_the_same_optimum():
    """trust_region_radius (1e8: the upgrade's adjustments take nearly Gauss–Newton steps) gives
    the fit Ceres' default first trust region (1e4) gives, within the focal 1σ; it must be > 0."""
    r = sv.Random(93)
    A = r.intrinsics()
    A[0, 1] = 0.0
    A, G, P, Q, X, Xq, obs = distorted_scene(93, n=8, npts=120, A=A, sigma=0.5)
    fast = sv.upgrade(Q, points=Xq, observations=obs)
    slow = sv.upgrade(Q, points=Xq, observations=obs, trust_region_radius=1e4)
    assert fast.status == slow.status == "ok", fast.report()
    assert fast.model_chosen == slow.model_chosen
    f, g = fast.A[0][0, 0], slow.A[0][0, 0]
    assert abs(f - g) < fast.focal_uncertainty * f
    assert fast.metric_rms == pytest.approx(slow.metric_rms, rel=1e-4)
    with pytest.raises(ValueError, match="trust_region_radius"):
        sv.upgrade(Q, points=Xq, observations=obs, trust_region_radius=0.0)


def test_modulus_search_gives_up_without_an_admissible_plane():
    """PlaneAtInfinityOptions.max_starts_without_plane: where no minimum qualifies (a different A
    per view), the search stops after that many random starts and says so; upgrade's
    modulus_give_up_starts is the same budget (checked like the other options)."""
    r = sv.Random(117)
    G = r.space_homography()
    gave_up = 0
    for _ in range(6):
        V = [r.camera() @ G for _ in range(5)]
        o = sv.PlaneAtInfinityOptions()
        o.num_starts = o.min_starts_noisy = 200
        full = sv.locate_plane_at_infinity_modulus(V, o)
        o.max_starts_without_plane = 10
        capped = sv.locate_plane_at_infinity_modulus(V, o)
        if not full.candidates:
            assert full.starts_tried == 200 and capped.starts_tried == 10 and not capped.candidates
            assert "gave up after 10 random starts" in capped.status
            gave_up += 1
    assert gave_up > 0
    o = sv.PlaneAtInfinityOptions()
    o.max_starts_without_plane = -1
    with pytest.raises(ValueError):
        sv.locate_plane_at_infinity_modulus(V, o)
    A, G, P, Q, X, Xq, obs = distorted_scene(81, n=7, npts=80, sigma=0.5)
    with pytest.raises(ValueError):
        sv.upgrade(Q, points=Xq, observations=obs, modulus_give_up_starts=-1)
    assert sv.SelfCalibrationOptions().modulus_give_up_starts == 64


def _random_views(seed, views=10, points=200, W=640, H=480):
    """benchmarks/self_calibration_benchmark.py's trial scene: one K, cameras 4–8 units from the
    origin in random directions looking near it, points in [-1, 1]³; exact observations."""
    g = np.random.default_rng(seed)
    f = g.uniform(600, 1400)
    A = np.array([[f, 0, W / 2], [0, f, H / 2], [0, 0, 1.0]])
    P = []
    for _ in range(views):
        r = g.uniform(4, 8)
        c = g.normal(size=3)
        c = r * c / np.linalg.norm(c)
        z = -c + 0.3 * g.normal(size=3)
        z /= np.linalg.norm(z)
        x = np.cross(g.normal(size=3), z)
        x /= np.linalg.norm(x)
        R = np.vstack([x, np.cross(z, x), z])
        P.append(A @ np.c_[R, -R @ c])
    X = g.uniform(-1, 1, (points, 3))
    ci, pi, xy = [], [], []
    for i, Pi in enumerate(P):
        h = (Pi @ np.c_[X, np.ones(points)].T).T
        ci += [i] * points
        pi += list(range(points))
        xy.append(h[:, :2] / h[:, 2:])
    return A, (np.array(ci), np.array(pi), np.vstack(xy))


def test_an_orbit_seen_only_in_a_poorly_conditioned_projective_frame_is_not_critical():
    """Random (non-orbital) motion whose projective frame passes the orbit test (σ4/σ1 of the
    centres ≈ 6e-4): the metric centres are not coplanar, so the exact fit stays ok."""
    A, obs = _random_views(6)
    rec = sv.reconstruct_projective(10, *obs)
    res = sv.upgrade(rec.cameras, points=rec.points, observations=obs)
    stages = {s.name: s for s in res.stages}
    assert stages["critical motions (projective)"].status == "critical"  # the frame's test fires
    assert res.status == "ok", res.report()
    assert "not confirmed" in stages["critical motions (metric)"].detail
    assert abs(res.A[0][0, 0] - A[0, 0]) < 1e-6 * A[0, 0]


def test_upgrade_varying_focal_lengths_and_zoom_detection():
    r = sv.Random(90)
    pp = np.array([320.0, 240.0])
    P, As = [], []
    for i in range(6):
        A = np.array([[800.0 if i < 3 else 1300.0, 0, pp[0]], [0, 800.0 if i < 3 else 1300.0, pp[1]], [0, 0, 1]])
        As.append(A)
        P.append(r.camera_with_intrinsics(A))
    G = r.space_homography()
    X = np.array([r.point_near_origin()[:3] for _ in range(30)])
    obs = project(P, X)
    Xq = np.linalg.solve(G, np.c_[X, np.ones(len(X))].T).T
    Q = [p @ G for p in P]
    res = sv.upgrade(Q, points=Xq, observations=obs, intrinsics="per_image", principal_points=pp)
    assert res.status == "ok", res.report()
    assert all(rel(a, b) < 1e-8 for a, b in zip(res.A, As))
    assert res.intrinsics_changes == [3]
    d = sv.self_calibrate_dual_quadric(Q, pp)
    assert d.status == "ok" and d.outcome == sv.DualQuadricOutcome.ok and rel(d.A[4], As[4]) < 1e-8
    few = sv.self_calibrate_dual_quadric(Q[:2], pp[:2], square_pixels=False)
    assert few.outcome == sv.DualQuadricOutcome.too_few_views and few.status.startswith("too few")
    plane, _ = sv.locate_plane_at_infinity(Q, method="dual_quadric", principal_points=pp)
    assert rel_up_to_scale(plane, G.T @ np.array([0, 0, 0, 1.0])) < 1e-8
    # "auto": the modulus constraint finds no consistent constant K, the dual quadric does.
    auto = sv.upgrade(Q, points=Xq, observations=obs, intrinsics="auto", principal_points=pp)
    assert auto.intrinsics == "per_image" and auto.status == "ok", auto.report()
    # Updating along the sequence from the true first A.
    seq = sv.propagate_calibration(As[0], [sv.infinity_homography(P[0], p) for p in P[1:]])
    assert seq.segments == [0, 3] and all(rel(a, b) < 1e-9 for a, b in zip(seq.A, As))


def test_per_image_ladder_holds_each_principal_point_at_its_prior():
    # A zoom over eight views (f 800–1500 px), each view's principal point its own, 0.5 px noise.
    r, g = sv.Random(92), np.random.default_rng(92)
    P, As = [], []
    for i in range(8):
        f = 800.0 + 100.0 * i
        A = np.array([[f, 0, 320.0 + 7 * i], [0, f, 240.0 - 5 * i], [0, 0, 1]])
        As.append(A)
        P.append(r.camera_with_intrinsics(A))
    pp = np.array([A[:2, 2] for A in As])
    G = r.space_homography()
    X = np.array([r.point_near_origin()[:3] for _ in range(120)])
    obs = project(P, X, sigma=0.5, g=g)
    Xq = np.linalg.solve(G, np.c_[X, np.ones(len(X))].T).T
    Q = [p @ G for p in P]
    res = sv.upgrade(Q, points=Xq, observations=obs, intrinsics="per_image", principal_points=pp)
    assert res.status == "ok" and res.model_chosen == "principal point at prior", res.report()
    assert any("every view's principal point at its prior" in f for f in res.fixed), res.fixed
    assert all(np.allclose(a[:2, 2], c, atol=1e-9) for a, c in zip(res.A, pp))
    general = sv.upgrade(Q, points=Xq, observations=obs, intrinsics="per_image", principal_points=pp,
                         model_ladder=False)
    assert general.status == "ok" and general.model_chosen == "general", general.report()
    err = lambda res: np.mean([abs(a[0, 0] / b[0, 0] - 1) for a, b in zip(res.A, As)])
    assert err(res) < 0.7 * err(general), (err(res), err(general))


def test_kruppa_equations_from_fundamental_matrices():
    r = sv.Random(91)
    A = r.intrinsics()
    P = [r.camera_with_intrinsics(A) for _ in range(4)]
    Fs = [sv.fundamental_from_projections(P[i], P[j]) for i in range(4) for j in range(i + 1, 4)]
    assert np.linalg.norm(sv.kruppa_residual(Fs[0], sv.kruppa_from_intrinsics(A))) < 1e-12
    k = sv.calibrate_kruppa(Fs, zero_skew=False, initial_principal_point=[320, 240])
    assert k.status == "ok" and rel(k.A, A) < 1e-6
    with pytest.raises(ValueError):
        sv.calibrate_kruppa([np.eye(3)])


def test_critical_motions_are_named():
    r = sv.Random(92)
    A = r.intrinsics()
    G = r.space_homography()
    # Pure rotation: one centre.
    C = np.array([1.0, 2.0, 3.0])
    rot = [sv.compose_camera(A, sv.Random(i).rotation(), -sv.Random(i).rotation() @ C) for i in range(3)]
    rot = [sv.compose_camera(A, R, -R @ C) for R in (sv.Random(10 + i).rotation() for i in range(4))]
    res = sv.upgrade([p @ G for p in rot])
    assert (res.status, res.critical_motion) == ("critical", "pure rotation") and res.unobservable
    # Pure translation: one orientation.
    R = sv.Random(5).rotation()
    tr = [sv.compose_camera(A, R, -R @ (np.array([0, 0, -6.0]) + np.random.default_rng(i).normal(size=3)))
          for i in range(4)]
    res = sv.upgrade([p @ G for p in tr])
    assert (res.status, res.critical_motion) == ("critical", "pure translation")
    assert rel_up_to_scale(res.plane_at_infinity, G.T @ np.array([0, 0, 0, 1.0])) < 1e-6
    # Two views.
    res = sv.upgrade([r.camera_with_intrinsics(A) @ G for _ in range(2)])
    assert (res.status, res.critical_motion) == ("critical", "too few views")


def test_upgrade_rejects_bad_input():
    r = sv.Random(93)
    P = [r.camera() for _ in range(3)]
    with pytest.raises(ValueError, match="unknown upgrade setting"):
        sv.upgrade(P, focal=3)
    with pytest.raises(ValueError, match="intrinsics"):
        sv.upgrade(P, intrinsics="zoom")
    with pytest.raises(ValueError, match="out of range"):
        sv.upgrade(P, points=np.ones((2, 4)), observations=np.array([[5, 0, 1.0, 2.0]]))
    with pytest.raises(ValueError, match="observations"):
        sv.upgrade(P, points=np.ones((2, 4)), observations=np.ones((3, 3)))
    res = sv.upgrade(P, intrinsics="per_image")
    assert res.status == "failed" and "principal_points" in res.reason


def test_reconstruct_projective_from_tracks_then_upgrade():
    A, G, P, Q, X, Xq, obs = distorted_scene(94, n=6, npts=40)
    rec = sv.reconstruct_projective(6, *obs)
    assert rec.status == "ok" and rec.rms < 1e-6 and all(rec.registered)
    res = sv.upgrade(rec.cameras, points=rec.points, observations=obs)
    assert res.status == "ok", res.report()
    # The typed outcome beside its name (the C API's SV_STATUS_* values).
    assert res.status_code == sv.SelfCalibrationStatus.ok and int(res.status_code) == 0
    assert int(sv.SelfCalibrationStatus.failed) == 3
    assert rel(res.A[0], A) < 1e-7
    with pytest.raises(ValueError, match="out of range"):
        sv.reconstruct_projective(2, *obs)


def test_reconstruct_projective_lo_ransac_option():
    """ransac_local_optimization (LO-RANSAC, 3 refits by default; 0: plain RANSAC): both
    reconstruct the noisy scene with outliers, to the same RMS; a negative value is refused."""
    A, G, P, Q, X, Xq, obs = distorted_scene(97, n=8, npts=60, sigma=0.5)
    cams, pts, xy = (np.asarray(a).copy() for a in obs)
    g = np.random.default_rng(7)
    bad = g.choice(len(xy), size=len(xy) // 10, replace=False)
    xy[bad] += g.normal(0, 40, (len(bad), 2))  # 10 % gross outliers
    assert sv.IncrementalOptions().ransac_local_optimization == 3
    lo = sv.reconstruct_projective(8, cams, pts, xy, outlier_threshold=2.0)
    plain = sv.reconstruct_projective(8, cams, pts, xy, outlier_threshold=2.0, ransac_local_optimization=0)
    assert lo.status == plain.status == "ok" and all(lo.registered) and all(plain.registered)
    assert lo.rms == pytest.approx(plain.rms, rel=0.05) and lo.rms < 1.0
    with pytest.raises(ValueError, match="ransac_local_optimization"):
        sv.reconstruct_projective(8, cams, pts, xy, ransac_local_optimization=-1)


def test_reconstruct_projective_registration_needs_enough_inliers():
    """min_registration_inliers / min_inlier_ratio (15 and 0.25 by default): a view whose pose
    explains too few of its correspondences is left out, with the reason; out of range refused."""
    A, G, P, Q, X, Xq, obs = distorted_scene(98, n=6, npts=60, sigma=0.3)
    o = sv.IncrementalOptions()
    assert o.min_registration_inliers == 15 and o.min_inlier_ratio == 0.25
    rec = sv.reconstruct_projective(6, *obs, options=o, outlier_threshold=2.0)
    assert rec.status == "ok" and all(rec.registered)
    o.min_registration_inliers = 1000
    rec = sv.reconstruct_projective(6, *obs, options=o, outlier_threshold=2.0)
    assert sum(rec.registered) == 2 and "explains only" in rec.status, rec.status
    o.min_registration_inliers = 15
    o.min_inlier_ratio = 1.0
    with pytest.raises(ValueError, match="min_inlier_ratio"):
        sv.reconstruct_projective(6, *obs, options=o)


def test_reconstruct_projective_options_local_windows_and_progress():
    A, G, P, Q, X, Xq, obs = distorted_scene(96, n=9, npts=40)
    calls = []
    o = sv.IncrementalOptions()
    assert o.local_ba_views == 6 and o.ransac_max_iterations == 2000  # the C++ defaults
    o.local_ba_views = 3
    o.progress = lambda stage, done, total: calls.append((stage, done, total))
    rec = sv.reconstruct_projective(9, *obs, options=o, outlier_threshold=2.0)
    assert rec.status == "ok" and rec.rms < 1e-6 and all(rec.registered)
    done = [d for s, d, t in calls if s == "projective"]
    assert done[0] == 2 and done[-1] == 9 and done == sorted(done)
    assert all(t == 9 for s, d, t in calls)
    assert o.outlier_threshold == 0.0  # keyword arguments set a copy
    with pytest.raises(ValueError, match="unknown"):
        sv.reconstruct_projective(9, *obs, no_such_option=1)
    with pytest.raises(ValueError, match="global_ba_ratio"):
        sv.reconstruct_projective(9, *obs, global_ba_ratio=0.5)
    assert o.growth_function_tolerance == 1e-3 and o.function_tolerance == 1e-6
    assert not o.final_huber_loss  # the end-of-run adjustments: plain least squares
    huber = sv.reconstruct_projective(9, *obs, options=o, outlier_threshold=2.0, final_huber_loss=True)
    assert huber.status == "ok" and huber.rms < 1e-6
    with pytest.raises(ValueError, match="function tolerances"):
        sv.reconstruct_projective(9, *obs, growth_function_tolerance=0.0)


def test_average_homography_and_homography_dlt():
    r = sv.Random(95)
    A = zero_skew_intrinsics(r)
    R1, R2 = r.rotation(), r.rotation()
    C = np.array([0.2, 0.1, -6.0])
    P1, P2 = sv.compose_camera(A, R1, -R1 @ C), sv.compose_camera(A, R2, -R2 @ C)
    X = np.array([r.point_near_origin() for _ in range(20)])
    x1, x2 = (P1 @ X.T).T, (P2 @ X.T).T
    H_true = A @ R2 @ R1.T @ np.linalg.inv(A)
    assert rel_up_to_scale(sv.infinity_homography_average(x1, x2), H_true) < 1e-9
    H = sv.estimate_homography(x1, x2)
    assert sv.homography_transfer_rms(H, x1, x2) < 1e-8
    with pytest.raises(ValueError, match="at least 4"):
        sv.estimate_homography(x1[:3], x2[:3])


def radially_distorted_scene(seed, k1, n=8, npts=80):
    """Constant square-pixel camera with radial distortion k1; projective frame G."""
    r = sv.Random(seed)
    A = zero_skew_intrinsics(r)
    A[1, 1] = A[0, 0]
    G = r.space_homography()
    P = [r.camera_with_intrinsics(A) for _ in range(n)]
    X = np.array([r.point_near_origin()[:3] for _ in range(npts)])
    ci, pi, xy = [], [], []
    for i, Pi in enumerate(P):
        d = sv.decompose_camera(Pi)
        for p, Xp in enumerate(X):
            Xc = d.R @ Xp + d.T
            u, v = sv.distort(np.array([k1, 0, 0, 0.0]), Xc[0] / Xc[2], Xc[1] / Xc[2])
            ci.append(i), pi.append(p), xy.append([A[0, 0] * u + A[0, 2], A[1, 1] * v + A[1, 2]])
    Xq = np.linalg.solve(G, np.c_[X, np.ones(len(X))].T).T
    return A, [p @ G for p in P], Xq, (np.array(ci), np.array(pi), np.array(xy))


def test_upgrade_estimates_radial_distortion_with_a_radial_camera_model():
    A, Q, Xq, obs = radially_distorted_scene(81, k1=-0.05)
    res = sv.upgrade(Q, points=Xq, observations=obs, camera_model="SIMPLE_RADIAL")
    assert res.status in ("ok", "near-critical"), res.report()
    assert res.camera_model == sv.CameraModel.SIMPLE_RADIAL
    assert abs(res.distortion[0][0] - (-0.05)) < 1e-4
    assert abs(res.A[0][0, 0] - A[0, 0]) < 1e-3 * A[0, 0]
    assert res.metric_rms < 1e-3
    assert res.model_chosen in ("general", "principal point at prior")
    assert any("aspect ratio 1" in f for f in res.fixed)
    # A pinhole model cannot absorb the distortion: its metric fit costs more.
    pin = sv.upgrade(Q, points=Xq, observations=obs, camera_model="PINHOLE", square_pixels=True)
    assert pin.metric_rms > 10 * res.metric_rms
    with pytest.raises(ValueError, match="camera_model"):
        sv.upgrade(Q, points=Xq, observations=obs, camera_model="FISHEYE")
    with pytest.raises(ValueError, match="camera_model"):
        sv.upgrade(Q, points=Xq, observations=obs, camera_model=3)


def test_the_distortion_rung_keeps_a_radial_term_only_when_the_data_pay_for_it():
    """SIMPLE_RADIAL on noisy images (σ 0.3 px): with k1 = −0.05 in the images the ladder keeps
    the radial term; with none it drops the k1 the noise alone would pay for (BIC), says so in
    `fixed`, and its distortion is zero; distortion_rung=False keeps the term."""
    rng = np.random.default_rng(83)
    for k1 in (-0.05, 0.0):
        A, Q, Xq, (ci, pi, xy) = radially_distorted_scene(83, k1=k1)
        obs = (ci, pi, xy + rng.normal(0.0, 0.3, xy.shape))
        res = sv.upgrade(Q, points=Xq, observations=obs, camera_model="SIMPLE_RADIAL")
        assert res.status == "ok", res.report()
        ladder = next(s for s in res.stages if s.name == "camera model")
        assert "general, no lens distortion: rms" in ladder.detail  # the rung was fitted
        if k1 != 0.0:
            assert res.model_chosen == "general", ladder.detail
            assert abs(res.distortion[0][0] - k1) < 0.005
            assert not any("lens distortion 0" in f for f in res.fixed)
        else:
            assert res.model_chosen == "general, no lens distortion", ladder.detail
            assert np.all(np.asarray(res.distortion) == 0.0)
            assert any("lens distortion 0" in f and "BIC" in f for f in res.fixed), res.fixed
            assert res.camera_model == sv.CameraModel.SIMPLE_RADIAL
            assert abs(res.A[0][0, 0] - A[0, 0]) < 0.01 * A[0, 0]
            kept = sv.upgrade(Q, points=Xq, observations=obs, camera_model="SIMPLE_RADIAL",
                              distortion_rung=False)
            assert kept.model_chosen == "general" and kept.distortion[0][0] != 0.0
            assert "no lens distortion" not in kept.report()
    # A pinhole camera model has no distortion to drop: no such rung.
    pin = sv.upgrade(Q, points=Xq, observations=obs, camera_model="PINHOLE")
    assert "no lens distortion" not in next(s for s in pin.stages if s.name == "camera model").detail


def test_focal_sweep_and_calibrated_plane():
    r = sv.Random(82)
    A = zero_skew_intrinsics(r)
    A[1, 1] = A[0, 0]
    G = r.space_homography()
    Q = [r.camera_with_intrinsics(A) @ G for _ in range(5)]
    plane = G.T @ np.array([0, 0, 0, 1.0])
    c = sv.plane_at_infinity_from_calibration(Q, A)
    assert c.residual < 1e-9 and rel_up_to_scale(c.plane, plane) < 1e-9
    o = sv.FocalSweepOptions()
    o.principal_point = A[:2, 2]
    o.scale = 2 * A[:2, 2].max()
    best = sv.focal_sweep(Q, o)[0]
    assert abs(best.focal - A[0, 0]) < 1e-6 * A[0, 0]
    with pytest.raises(ValueError, match="three cameras"):
        sv.focal_sweep(Q[:2], o)
    with pytest.raises(ValueError, match="scale"):
        sv.focal_sweep(Q, sv.FocalSweepOptions())
    # A long sequence: the sweep on max_views of its views, each candidate's plane from all of them.
    rng = np.random.default_rng(82)
    L = [r.camera_with_intrinsics(A) @ G for _ in range(150)]
    L = [P + 1e-8 * np.linalg.norm(P) * rng.normal(size=(3, 4)) for P in L]
    assert o.max_views == 100
    sub = sv.focal_sweep(L, o)[0]
    o.max_views = 0
    full = sv.focal_sweep(L, o)[0]
    assert abs(sub.focal - full.focal) < 2e-3 * full.focal and abs(full.focal - A[0, 0]) < 5e-3 * A[0, 0]
    assert sub.plane.residual <= 1.05 * full.plane.residual
    o.max_views = 2
    with pytest.raises(ValueError, match="max_views"):
        sv.focal_sweep(L, o)


def test_upgrade_drops_gross_mismatches_as_metric_outliers():
    r = sv.Random(78)
    A = r.intrinsics()
    A[0, 1] = 0.0
    A, G, P, Q, X, Xq, obs = distorted_scene(78, n=6, npts=60, A=A, sigma=0.3)
    cam, pt, xy = (np.asarray(a).copy() for a in obs)
    bad = [5, 100, 250]  # three observations of three tracks, 30 px off (< 1 % of 360)
    xy[bad] += np.array([30.0, -20.0])
    res = sv.upgrade(Q, points=Xq, observations=(cam, pt, xy))
    assert res.status == "ok", res.report()
    inl = np.asarray(res.inlier)
    assert inl.shape == (len(cam),) and not inl[bad].any()
    assert inl.sum() >= len(cam) - 6  # the mismatches, and at most a few borderline inliers
    assert abs(res.A[0][0, 0] - A[0, 0]) < 0.02 * A[0, 0]
    refinement = next(s for s in res.stages if s.name == "metric refinement")
    assert dict(refinement.values)["metric outliers (observations)"] >= 3
    # Without the robust step every observation is used, and the fit is pulled by the mismatches.
    plain = sv.upgrade(Q, points=Xq, observations=(cam, pt, xy), metric_outlier_threshold=-1.0)
    assert np.asarray(plain.inlier).all()
    assert plain.metric_rms > 2.0 * res.metric_rms
    with pytest.raises(ValueError, match="metric_outlier_threshold"):
        sv.upgrade(Q, points=Xq, observations=obs, metric_outlier_threshold=float("nan"))
    # MetricBundleResult.project: pixel images under the fitted cameras (pinhole here).
    ba = sv.bundle_adjust_metric(res.cameras, res.points[:, :3], cam, pt, xy)
    x = ba.cameras[2] @ np.append(ba.points[7], 1.0)
    assert np.allclose(ba.project(2, ba.points[7]), x[:2] / x[2], atol=1e-9)
    with pytest.raises(ValueError, match="camera index"):
        ba.project(6, ba.points[7])


def _sweep(seed, views=30, sigma=0.3):
    """A sweep along x in front of a wall 8–12 units away (each point in ~15 of the views), with
    yaw / pitch / roll jitter; f = 800, square pixels, 640 × 480 (the C++ test's scene)."""
    rng = np.random.default_rng(seed)
    K = np.array([[800.0, 0, 320], [0, 800, 240], [0, 0, 1]])
    d = np.pi / 180

    def rot(v):
        a = np.linalg.norm(v)
        k = v / a
        Kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
        return np.eye(3) + np.sin(a) * Kx + (1 - np.cos(a)) * Kx @ Kx

    Rs, ts, cs = [], [], []
    for v in range(views):
        c = np.array([0.5 * v, rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3)])
        R = rot(np.array([rng.uniform(-8, 8) * d, rng.uniform(-8, 8) * d, rng.uniform(-5, 5) * d]))
        Rs.append(R), ts.append(-R @ c), cs.append(c)
    X = np.c_[rng.uniform(-6, 0.5 * views + 6, 60 * views), rng.uniform(-4, 4, 60 * views),
              rng.uniform(8, 12, 60 * views)]
    cam, pt, xy = [], [], []
    for v in range(views):
        y = (K @ (Rs[v] @ X.T + ts[v][:, None])).T
        x = y[:, :2] / y[:, 2:]
        ok = (y[:, 2] > 0) & (x[:, 0] >= 0) & (x[:, 0] <= 640) & (x[:, 1] >= 0) & (x[:, 1] <= 480)
        idx = np.flatnonzero(ok)
        cam += [v] * len(idx)
        pt += list(idx)
        xy.append(x[idx] + sigma * rng.standard_normal((len(idx), 2)))
    return K, np.array(cs), (np.array(cam), np.array(pt), np.vstack(xy))


def test_reconstruct_projective_leaves_the_projective_stratum_with_metric_options():
    K, centres, obs = _sweep(3611)
    mo = sv.IncrementalMetricOptions()
    assert mo.upgrade_after_views == 100 and mo.upgrade_points_per_view == 200  # the C++ defaults
    mo.upgrade_after_views = 10
    mo.principal_points = [np.array([320.0, 240.0])]
    mo.self_calibration.calibration.square_pixels = True
    mo.self_calibration.bundle.square_pixels = True
    calls = []
    rec = sv.reconstruct_projective(30, *obs, metric=mo, outlier_threshold=2.0,
                                    progress=lambda s, d, t: calls.append((s, d)))
    assert rec.status == "ok" and all(rec.registered)
    assert 10 <= rec.metric_from_views < 30 and ("metric frame", rec.metric_from_views) in calls
    assert rec.rms < 0.45  # σ = 0.3
    # Every camera is K [R | t] with one K, the true one within 1 %.
    As = [sv.decompose_camera(P).A for P in rec.cameras]
    assert all(rel(A, As[0]) < 1e-9 for A in As)
    assert abs(As[0][0, 0] - 800.0) < 8.0 and abs(As[0][1, 2] - 240.0) < 5.0
    plain = sv.reconstruct_projective(30, *obs, outlier_threshold=2.0)
    assert plain.status == "ok" and plain.metric_from_views == 0
    # The upgrade on every track (not a subset of 200 per view) ends in the same model.
    mo.upgrade_points_per_view = 0
    every = sv.reconstruct_projective(30, *obs, metric=mo, outlier_threshold=2.0)
    assert every.status == "ok" and 10 <= every.metric_from_views < 30
    A_every = sv.decompose_camera(every.cameras[0]).A
    assert abs(A_every[0, 0] - As[0][0, 0]) < 0.002 * A_every[0, 0]
    bad = sv.IncrementalMetricOptions()
    bad.upgrade_after_views = 2
    with pytest.raises(ValueError, match="upgrade_after_views"):
        sv.reconstruct_projective(30, *obs, metric=bad)
    bad = sv.IncrementalMetricOptions()
    bad.upgrade_points_per_view = -1
    with pytest.raises(ValueError, match="upgrade_points_per_view"):
        sv.reconstruct_projective(30, *obs, metric=bad)


def test_a_self_calibrated_plane_leaves_an_orbit_critical():
    """A single-axis orbit with its plane at infinity given is resolved by zero skew (ok); the same
    plane flagged as self-calibrated from these views (the incremental stage's metric frame) is no
    independent evidence, and the orbit stays critical."""
    g = np.random.default_rng(5)
    A = np.array([[900.0, 0, 320], [0, 900, 240], [0, 0, 1]])
    c0 = np.array([6.0, 0, 1.5])
    z = -c0 / np.linalg.norm(c0)
    x = np.cross([0, 0, 1.0], z)
    x /= np.linalg.norm(x)
    w = 0.2 * g.normal(size=3)  # a generic tilt of the camera on the turntable
    W = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
    R0 = (np.eye(3) + np.sin(np.linalg.norm(w)) / np.linalg.norm(w) * W
          + (1 - np.cos(np.linalg.norm(w))) / np.linalg.norm(w) ** 2 * W @ W) @ np.vstack([x, np.cross(z, x), z])
    H = np.eye(4) + 0.3 * g.normal(size=(4, 4))
    X = np.c_[g.uniform(-1, 1, (40, 3)), np.ones(40)]
    Ps = []
    for i in range(7):
        th = 0.5 * i + g.uniform(-0.1, 0.1)
        Rz = np.array([[np.cos(th), -np.sin(th), 0], [np.sin(th), np.cos(th), 0], [0, 0, 1.0]])
        R, C = R0 @ Rz, Rz.T @ c0
        Ps.append(A @ np.c_[R, -R @ C] @ H)
    Xp = np.linalg.solve(H, X.T).T
    cam, pt = np.repeat(np.arange(7), 40), np.tile(np.arange(40), 7)
    h = np.array([Ps[c] @ Xp[j] for c, j in zip(cam, pt)])
    xy = h[:, :2] / h[:, 2:]
    o = sv.SelfCalibrationOptions()
    assert o.plane_at_infinity_self_calibrated is False
    o.plane_at_infinity = H.T @ np.array([0, 0, 0, 1.0])
    o.calibration.zero_skew = True
    r = sv.self_calibrate(Ps, Xp, cam, pt, xy, o)
    assert r.status == "ok" and r.critical_motion == "orbital (turntable) motion", r.report()
    o.plane_at_infinity_self_calibrated = True
    c = sv.self_calibrate(Ps, Xp, cam, pt, xy, o)
    assert c.status == "critical" and c.critical_motion == "orbital (turntable) motion" and c.unobservable


def test_upgrade_is_quiet_when_a_hypothesis_cannot_be_evaluated(capfd):
    """The self-calibration benchmark's σ = 0.5 scene of seed 2012: one metric hypothesis stops
    because a residual cannot be evaluated — Ceres logs that as a glog ERROR, which the ladder
    handles and reports itself; nothing may reach stderr (quiet by default)."""
    import sys

    sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "benchmarks"))
    import self_calibration_benchmark as bench

    t = bench.make_trial(2012, 10, 200, 0.5)
    rec = sv.reconstruct_projective(10, *t["obs"])
    capfd.readouterr()
    res = sv.upgrade(rec.cameras, points=rec.points, observations=t["obs"])
    assert res.status == "ok"
    assert abs(res.A[0][0, 0] / t["A"][0, 0] - 1) < 0.01
    assert capfd.readouterr().err == ""
