import numpy as np
import pytest

import stratview as sv
from conftest import TOL, rel, rel_up_to_scale


def test_fundamental_satisfies_epipolar_constraint(pair):
    P1, P2, X, x1, x2 = pair
    F = sv.fundamental_from_projections(P1, P2)
    Fn = F / np.linalg.norm(F)
    for a, b in zip(x1, x2):
        assert abs(b @ Fn @ a) / (np.linalg.norm(a) * np.linalg.norm(b)) < 1e-12


def test_fundamental_invariant_under_space_homography(pair, rng):
    P1, P2 = pair[:2]
    H = rng.space_homography()
    assert rel_up_to_scale(
        sv.fundamental_from_projections(P1 @ H, P2 @ H), sv.fundamental_from_projections(P1, P2)
    ) < TOL


def test_epipoles_and_epipolar_projection(pair):
    P1, P2 = pair[:2]
    F = sv.fundamental_from_projections(P1, P2)
    e1, e2 = sv.epipoles(F)
    assert np.linalg.norm(F @ e1) < 1e-12 * np.linalg.norm(F)
    assert np.linalg.norm(F.T @ e2) < 1e-12 * np.linalg.norm(F)
    assert rel_up_to_scale(e2, P2 @ sv.optical_center(P1)) < TOL
    S = sv.epipolar_projection(F)
    assert rel(sv.skew(e2) @ S, F) < TOL  # eq. (24)
    assert np.linalg.norm(S.T @ e2) < 1e-12 * np.linalg.norm(S)
    es = sv.second_epipole(P1, P2)
    assert rel(sv.skew(es) @ sv.epipolar_projection_from_projections(P1, P2), F) < TOL
    G = sv.dual_fundamental(F)
    assert rel(sv.skew(e2) @ G @ sv.skew(e1), F) < TOL  # eq. (26)
    assert rel_up_to_scale(sv.swapped_epipolar_projection(F), sv.epipolar_projection(F.T)) < TOL


def test_canonical_projective_reproduces_cameras(pair):
    P1, P2 = pair[:2]
    c = sv.canonical_two_view(P1, P2, "projective")
    assert rel(c.first @ c.T, P1) < TOL and rel(c.second @ c.T, P2) < TOL
    assert np.allclose(c.first, np.hstack([np.eye(3), np.zeros((3, 1))]))
    assert c.parameters.invariant == 7 and c.parameters.transform == 15
    assert c.parameters.total == 22
    assert rel_up_to_scale(sv.skew(c.e_N) @ c.S, sv.fundamental_from_projections(P1, P2)) < TOL


def test_realizations_of_f_differ_by_a_space_homography(pair, rng):
    P1, P2 = pair[:2]
    F = sv.fundamental_from_projections(P1, P2)
    Q1, Q2 = sv.cameras_from_fundamental(F, a=np.array([0.3, -1.0, 2.0]), scale=1.7)
    assert np.allclose(Q1, np.hstack([np.eye(3), np.zeros((3, 1))]))
    assert rel_up_to_scale(sv.fundamental_from_projections(Q1, Q2), F) < TOL
    G, residual = sv.transform_between_camera_pairs(P1, P2, Q1, Q2)
    assert residual < 1e-10
    assert rel_up_to_scale(P1 @ G, Q1) < 1e-8 and rel_up_to_scale(P2 @ G, Q2) < 1e-8
    M, t = sv.factorize_fundamental(F, alpha=2.0)
    assert rel(sv.skew(t) @ M, F) < TOL


def test_plane_homographies(pair, rng):
    P1, P2 = pair[:2]
    F = sv.fundamental_from_projections(P1, P2)
    n = np.array([0.2, -0.5, 1.0])
    plane = np.append(n, 0.3)
    H = sv.plane_homography_from_projections(P1, P2, plane)
    assert sv.is_compatible_homography(H, F)
    r = sv.plane_vector(H, F)
    assert rel_up_to_scale(sv.homography_from_plane_vector(F, r), H) < TOL
    # Three points on the plane give the same homography.
    pts = []
    for _ in range(3):
        X = rng.point_near_origin()
        X[2] = -(n[0] * X[0] + n[1] * X[1] + 0.3) / n[2]
        pts.append(X)
    X = np.array(pts)
    x1 = (P1 @ X.T).T
    x2 = (P2 @ X.T).T
    H3 = sv.homography_from_fundamental_and_points(F, x1[:, :2] / x1[:, 2:], x2)
    assert rel_up_to_scale(H3, H) < 1e-8
    assert not sv.is_compatible_homography(np.random.default_rng(0).normal(size=(3, 3)), F)


def test_triangulation(pair):
    P1, P2, X, x1, x2 = pair
    Xt = sv.triangulate_points(P1, P2, x1[:, :2] / x1[:, 2:], x2)
    assert Xt.shape == (len(X), 4)
    for a, b in zip(Xt, X):
        assert rel_up_to_scale(a, b) < 1e-9
    X0 = sv.triangulate([P1, P2], np.array([x1[0], x2[0]]), refine=True)
    assert rel_up_to_scale(X0, X[0]) < 1e-9
    assert sv.reprojection_error([P1, P2], np.array([x1[0], x2[0]]), X0) < 1e-6
    Q1, Q2 = sv.cameras_from_fundamental(sv.fundamental_from_projections(P1, P2))
    Xc = sv.triangulate_canonical_pair(Q2, x1[0], x2[0])
    assert rel_up_to_scale(Q2 @ Xc, x2[0]) < 1e-8


def test_bad_fundamental_matrices_raise(pair):
    F = sv.fundamental_from_projections(*pair[:2])
    with pytest.raises(ValueError, match="rank 3"):
        sv.epipoles(F + 0.1 * np.linalg.norm(F) * np.eye(3))
    with pytest.raises(ValueError, match="rank 1"):
        sv.epipoles(np.outer([1.0, 2, 3], [4.0, 5, 6]))
    bad = F.copy()
    bad[0, 0] = np.inf
    with pytest.raises(ValueError, match="NaN or Inf"):
        sv.epipolar_projection(bad)
    with pytest.raises(ValueError, match="shape"):
        sv.epipoles(np.zeros((2, 3)))
    sv.check_fundamental(sv.enforce_rank2(F + 1e-3 * np.linalg.norm(F) * np.eye(3)))


def test_coincident_centres_and_degenerate_points_raise(pair, rng):
    P1 = pair[0]
    C = sv.optical_center(P1)[:3]
    M = rng.intrinsics() @ rng.rotation()
    P2 = np.hstack([M, (-M @ C)[:, None]])
    with pytest.raises(ValueError, match="coincident"):
        sv.fundamental_from_projections(P1, P2)
    with pytest.raises(ValueError):
        sv.triangulate([P1, P1], np.array([[100.0, 200.0], [100.0, 200.0]]))
    with pytest.raises(ValueError, match="at least two"):
        sv.triangulate([P1], np.array([[100.0, 200.0]]))
    F = sv.fundamental_from_projections(*pair[:2])
    with pytest.raises(ValueError, match="three"):
        sv.homography_from_fundamental_and_points(F, np.ones((2, 2)), np.ones((2, 2)))


def test_build_tracks_refuses_two_features_of_one_view_and_drops_repeated_structure():
    # Points A (nodes 0, 1, 2) and B (3, 4, 5) in views 0, 1, 2; a random mismatch 0–4 closes no
    # triangle and is refused, the tracks stay.
    views = np.array([0, 1, 2, 0, 1, 2])
    true = [(0, 1), (1, 2), (0, 2), (3, 4), (4, 5), (3, 5)]
    tracks, st = sv.build_tracks(views, np.array([(0, 4)] + true))
    assert [list(t) for t in tracks] == [[0, 1, 2], [3, 4, 5]]
    assert (st.matches, st.refused, st.ambiguous, st.tracks) == (7, 1, 0, 2)
    # Repeated structure: 0–4 and 2–4 together close a triangle with 0–2: both tracks dropped.
    tracks, st = sv.build_tracks(views, np.array(true + [(0, 4), (2, 4)]))
    assert tracks == [] and st.ambiguous == 2 and st.ambiguous_features == 6


def test_build_tracks_on_a_percolating_loop():
    # 40 views, 2000 points each seen in 6 consecutive views, 5 % of the matches to a random
    # feature of the second view: every track keeps one feature per view and most features are
    # in a track of their own point.
    rng = np.random.default_rng(3)
    views, point, per_view, nodes = [], [], [[] for _ in range(40)], []
    for p in range(2000):
        first = rng.integers(40)
        nodes.append([])
        for k in range(6):
            v = (first + k) % 40
            nodes[-1].append(len(views))
            per_view[v].append(len(views))
            views.append(v), point.append(p)
    matches = []
    for p in range(2000):
        for i in range(6):
            for j in range(i + 1, 6):
                b = nodes[p][j]
                if rng.random() < 0.05:
                    b = rng.choice(per_view[views[b]])
                matches.append((nodes[p][i], b))
    views, point = np.array(views), np.array(point)
    tracks, st = sv.build_tracks(views, np.array(matches))
    correct = 0
    for t in tracks:
        assert len(set(views[t])) == len(t)
        values, counts = np.unique(point[t], return_counts=True)
        correct += counts.max() if 2 * counts.max() > len(t) else 0
    assert correct > 0.95 * len(views) and st.refused > 0


@pytest.mark.parametrize("views, matches, min_length", [
    ([0, 1], [(0, 2)], 2),  # node out of range
    ([0, 0], [(0, 1)], 2),  # a match within one view
    ([0, 1], [(0, 1)], 1),  # min_length < 2
    ([0, -1], [(0, 1)], 2),  # negative view
])
def test_build_tracks_bad_input_is_a_value_error(views, matches, min_length):
    with pytest.raises(ValueError):
        sv.build_tracks(np.array(views), np.array(matches), min_length)
    with pytest.raises(ValueError):
        sv.build_tracks(np.array(views), np.zeros((3, 3)))
