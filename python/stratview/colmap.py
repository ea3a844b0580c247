"""COLMAP adapters: sparse models in, projective reconstruction out, metric model back.

``read_model(path)`` / ``write_model(model, path, format="binary"|"text")`` use stratview's own
readers (binary round trips are byte-identical, rigs/frames of COLMAP 4.x are kept);
``from_pycolmap(rec)`` / ``to_pycolmap(model)`` bridge to ``pycolmap.Reconstruction``.
``to_projective(model, H=…)`` turns a model into a projective reconstruction (P_i = A_i [R_i | t_i]
of the undistorted pinhole core, times H⁻¹ to discard the metric frame), with undistorted
observations; ``upgrade(model, …)`` runs the self-calibration ladder on it and returns a metric
PINHOLE model with image names, ids and tracks preserved.

Conventions are COLMAP's: poses are cam_from_world, pixel centres at +0.5.
"""

from __future__ import annotations

import os
import tempfile

import numpy as np

try:
    from . import _colmap
except ImportError as exc:  # pragma: no cover
    raise ImportError("stratview was built without the COLMAP plugin (stratview._colmap)") from exc

from ._colmap import (  # noqa: F401
    INVALID_POINT3D_ID, Camera, Frame, FrameData, Image, Model, Point2D, Point3D, Rig, RigSensor,
    SensorId, TrackElement, camera_model_id, camera_model_name, camera_model_num_params, pair_id,
)

__all__ = [
    "Camera", "Image", "Point2D", "Point3D", "TrackElement", "Rig", "RigSensor", "Frame",
    "FrameData", "SensorId", "Model", "INVALID_POINT3D_ID", "camera_model_id", "camera_model_name",
    "camera_model_num_params", "read_model", "write_model", "from_pycolmap", "to_pycolmap",
    "to_projective", "ProjectiveImport", "metric_model", "upgrade", "read_database", "pair_id",
]


def read_database(path):
    """Reads a COLMAP database (3.8 or 4.x schema) strictly read-only: cameras, images,
    keypoints, matches, two-view geometries (F, E, H, config, inlier matches). ValueError for a
    missing file or a file that is not a COLMAP database."""
    return _colmap.read_database(os.fspath(path))


def read_model(path) -> Model:
    """Reads a COLMAP model folder (``.bin`` preferred, else ``.txt``). ValueError if malformed."""
    return _colmap.read_model(os.fspath(path))


def write_model(model: Model, path, format: str = "binary") -> None:
    """Writes ``model`` to the folder ``path`` (created) as COLMAP ``binary`` or ``text``."""
    if format == "binary":
        _colmap.write_model_binary(model, os.fspath(path))
    elif format == "text":
        _colmap.write_model_text(model, os.fspath(path))
    else:
        raise ValueError(f"format must be 'binary' or 'text', got {format!r}")


def from_pycolmap(rec) -> Model:
    """A ``pycolmap.Reconstruction`` as a stratview Model (through COLMAP's binary format)."""
    with tempfile.TemporaryDirectory() as d:
        rec.write_binary(d)
        return read_model(d)


def to_pycolmap(model: Model):
    """A stratview Model as a ``pycolmap.Reconstruction``."""
    import pycolmap

    with tempfile.TemporaryDirectory() as d:
        write_model(model, d)
        return pycolmap.Reconstruction(d)


class ProjectiveImport:
    """A model as a projective reconstruction: ``cameras`` (list of (3, 4)), ``points`` (N, 4),
    ``observations`` = (camera_idx, point_idx, xy) with xy undistorted pinhole pixels, the ids
    (``image_ids``, ``point3D_ids``), the ``H`` applied (cameras = P_metric @ inv(H) — so
    ``H`` maps the projective frame back to COLMAP's), and ``intrinsics`` (the pinhole cores)."""

    def __init__(self, cameras, points, observations, image_ids, point3D_ids, H, intrinsics, keypoints):
        self.cameras = cameras
        self.points = points
        self.observations = observations
        self.image_ids = image_ids
        self.point3D_ids = point3D_ids
        self.H = H
        self.intrinsics = intrinsics
        self.keypoints = keypoints  # (image index, point2D_idx) per observation

    def __repr__(self):
        return (f"<ProjectiveImport {len(self.cameras)} views, {len(self.points)} points, "
                f"{len(self.observations[0])} observations>")


def to_projective(model: Model, H=None, random_H: bool = False, seed: int = 0) -> ProjectiveImport:
    """Model → projective reconstruction (see :class:`ProjectiveImport`).

    ``H`` (4×4): the cameras become P_i H⁻¹ and the points H X (the same image points), so the
    metric frame is discarded; ``random_H=True`` draws a well-conditioned random one.
    Observations are undistorted with each camera's model (ValueError for models without a
    pinhole core, e.g. EQUIRECTANGULAR).
    """
    model.validate()
    if H is None and random_H:
        g = np.random.default_rng(seed)
        while True:
            H = np.eye(4) + 0.5 * g.normal(size=(4, 4))
            if np.linalg.cond(H) < 20:
                break
    H = np.eye(4) if H is None else np.asarray(H, float)
    if H.shape != (4, 4) or not np.all(np.isfinite(H)) or abs(np.linalg.det(H)) < 1e-12:
        raise ValueError("H must be a finite, invertible 4×4 matrix")
    Hi = np.linalg.inv(H)
    cams = {c.camera_id: c for c in model.cameras}
    P, A_list, image_ids = [], [], []
    index_of_image = {}
    for i, im in enumerate(model.images):
        A = cams[im.camera_id].pinhole_intrinsics()
        P.append(A @ np.c_[im.rotation(), im.tvec] @ Hi)
        A_list.append(A)
        image_ids.append(im.image_id)
        index_of_image[im.image_id] = i
    point_ids = [p.point3D_id for p in model.points3D]
    index_of_point = {pid: k for k, pid in enumerate(point_ids)}
    X = np.array([np.r_[p.xyz, 1.0] for p in model.points3D]).reshape(-1, 4) @ H.T
    ci, pi, xy, kp = [], [], [], []
    for i, im in enumerate(model.images):
        raw = im.xys
        ids = im.point3D_ids
        sel = [k for k, pid in enumerate(ids) if pid != INVALID_POINT3D_ID and pid in index_of_point]
        if not sel:
            continue
        und = cams[im.camera_id].undistort(raw[sel])
        for row, k in zip(und, sel):
            ci.append(i)
            pi.append(index_of_point[ids[k]])
            xy.append(row)
            kp.append((i, k))
    obs = (np.array(ci, int), np.array(pi, int), np.array(xy, float).reshape(-1, 2))
    return ProjectiveImport(P, X, obs, image_ids, point_ids, H, A_list, kp)


def metric_model(source: Model, imp: ProjectiveImport, result, shared: bool = True) -> Model:
    """A COLMAP model of a metric result (a SelfCalibrationResult): PINHOLE cameras from the
    recovered A (one shared camera if ``shared``, else one per image), poses from the metric
    cameras, points from the result, image names/ids and tracks of ``source`` preserved. The
    keypoints are the undistorted ones (the model is pinhole)."""
    import stratview as sv

    if result.status not in ("ok", "near-critical"):
        raise ValueError(f"the upgrade did not succeed ({result.status}): {result.reason}")
    out = Model()
    src_cams = {c.camera_id: c for c in source.cameras}
    decs = [sv.decompose_camera(P) for P in result.cameras]
    if shared:
        A = result.A[0]
        c0 = src_cams[source.images[0].camera_id]
        out.cameras = [Camera(1, camera_model_id("PINHOLE"), c0.width, c0.height,
                              [A[0, 0], A[1, 1], A[0, 2], A[1, 2]])]
    else:
        out.cameras = []
        for i, im in enumerate(source.images):
            A = result.A[i]
            c = src_cams[im.camera_id]
            out.cameras.append(Camera(i + 1, camera_model_id("PINHOLE"), c.width, c.height,
                                      [A[0, 0], A[1, 1], A[0, 2], A[1, 2]]))
    und = {}
    for (i, k), xy in zip(imp.keypoints, imp.observations[2]):
        und[(i, k)] = xy
    images = []
    for i, im in enumerate(source.images):
        d = decs[i]
        n = Image()
        n.image_id = im.image_id
        n.name = im.name
        n.camera_id = 1 if shared else i + 1
        q = _quaternion_wxyz(d.R)
        n.qvec = q
        n.tvec = d.T
        pts = []
        for k, p in enumerate(im.points2D):
            q2 = Point2D()
            q2.xy = und.get((i, k), p.xy)
            q2.point3D_id = p.point3D_id
            pts.append(q2)
        n.points2D = pts
        images.append(n)
    out.images = images
    pts3 = []
    for k, p in enumerate(source.points3D):
        n = Point3D()
        n.point3D_id = p.point3D_id
        X = result.points[k]
        n.xyz = X[:3] / X[3] if abs(X[3]) > 0 else p.xyz
        n.rgb = p.rgb
        n.error = p.error
        n.track = p.track
        pts3.append(n)
    out.points3D = pts3
    out.has_rigs_and_frames = False
    return out


def _quaternion_wxyz(R):
    R = np.asarray(R, float)
    t = np.trace(R)
    if t > 0:
        s = 0.5 / np.sqrt(t + 1.0)
        q = [0.25 / s, (R[2, 1] - R[1, 2]) * s, (R[0, 2] - R[2, 0]) * s, (R[1, 0] - R[0, 1]) * s]
    else:
        i = int(np.argmax(np.diag(R)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * np.sqrt(1.0 + R[i, i] - R[j, j] - R[k, k])
        q = [0.0, 0.0, 0.0, 0.0]
        q[0] = (R[k, j] - R[j, k]) / s
        q[1 + i] = 0.25 * s
        q[1 + j] = (R[j, i] + R[i, j]) / s
        q[1 + k] = (R[k, i] + R[i, k]) / s
    q = np.array(q)
    return q / np.linalg.norm(q) * (1 if q[0] >= 0 else -1)


def upgrade(model: Model, assume: str = "constant", H=None, random_H: bool = True, seed: int = 0,
            **settings):
    """Discards the metric frame of ``model`` (a random H unless given), runs the ladder
    (``assume="constant"|"per_image"|"auto"``; settings as in :func:`stratview.upgrade`) and
    returns ``(metric_model, result, imported)``."""
    import stratview as sv

    modes = {"constant": "constant", "per_image": "varying", "auto": "auto"}
    if assume not in modes:
        raise ValueError(f"assume must be one of {sorted(modes)}, got {assume!r}")
    imp = to_projective(model, H=H, random_H=random_H, seed=seed)
    res = sv.upgrade(imp.cameras, points=imp.points, observations=imp.observations,
                     intrinsics=modes[assume], **settings)
    out = metric_model(model, imp, res, shared=(res.intrinsics == "constant")) \
        if res.status in ("ok", "near-critical") else None
    return out, res, imp
