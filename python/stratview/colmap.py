"""COLMAP adapters: sparse models in, projective reconstruction out, metric model back.

``read_model(path)`` / ``write_model(model, path, format="binary"|"text")`` use stratview's own
readers (binary round trips are byte-identical, rigs/frames of COLMAP 4.x are kept);
``from_pycolmap(rec)`` / ``to_pycolmap(model)`` bridge to ``pycolmap.Reconstruction``.
``to_projective(model, H=…)`` turns a model into a projective reconstruction (P_i = A_i [R_i | t_i]
of the undistorted pinhole core, times H⁻¹ to discard the metric frame), with undistorted
observations; ``upgrade(model, …)`` runs the self-calibration ladder on it and returns a metric
PINHOLE model with image names, ids and tracks preserved. ``build_database(db, images)`` makes a
new COLMAP database with pycolmap (SIFT, exhaustive matching; the same on every run), and
``reconstruct(db)`` the metric model from it alone.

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
    "reconstruct", "ReconstructOptions", "build_database",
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


ProjectiveImport = _colmap.ProjectiveImport
ReconstructOptions = _colmap.ReconstructOptions


def to_projective(model: Model, H=None, random_H: bool = False, seed: int = 0):
    """Model → projective reconstruction (:class:`ProjectiveImport`, C++).

    ``H`` (4×4): the cameras become P_i H⁻¹ and the points H X (the same image points), so the
    metric frame is discarded; ``random_H=True`` draws a well-conditioned random one (seeded).
    Observations are undistorted with each camera's model (ValueError for models without a
    pinhole core, e.g. EQUIRECTANGULAR).
    """
    if H is None:
        H = _colmap.random_space_homography(seed) if random_H else np.eye(4)
    H = np.asarray(H, float)
    if H.shape != (4, 4):
        raise ValueError(f"H must be 4×4, got shape {H.shape}")
    return _colmap.import_projective(model, H)


def metric_model(source: Model, imported, result) -> Model:
    """A COLMAP model of a successful ladder result: PINHOLE cameras (one shared camera for
    constant intrinsics, else one per image), poses from the metric cameras, points from the
    result, image names/ids and tracks of ``source`` preserved, undistorted keypoints."""
    return _colmap.metric_model(source, imported, result)


def upgrade(model: Model, assume: str = "constant", H=None, random_H: bool = True, seed: int = 0,
            camera_model: str = "SIMPLE_RADIAL", **settings):
    """Discards the metric frame of ``model`` (a random H unless given), runs the ladder
    (``assume="constant"|"per_image"|"auto"``; ``camera_model`` SIMPLE_RADIAL by default, as
    ``stratview upgrade`` and COLMAP — "SIMPLE_PINHOLE", "PINHOLE", "RADIAL", "OPENCV"; other
    settings as in :func:`stratview.upgrade`) and returns ``(metric_model, result, imported)``."""
    import stratview as sv

    modes = {"constant": "constant", "per_image": "per_image", "auto": "auto"}
    if assume not in modes:
        raise ValueError(f"assume must be one of {sorted(modes)}, got {assume!r}")
    imp = to_projective(model, H=H, random_H=random_H, seed=seed)
    res = sv.upgrade(imp.cameras, points=imp.points, observations=imp.observations,
                     intrinsics=modes[assume], camera_model=camera_model, **settings)
    out = metric_model(model, imp, res) if res.status in ("ok", "near-critical") else None
    return out, res, imp


class _ProgressBar:
    """A tqdm bar over the views registered by the projective stage, the stage in its
    description (a plain stderr line per stage when tqdm is not installed)."""

    def __init__(self):
        try:
            from tqdm import tqdm
        except ImportError:  # pragma: no cover - tqdm comes with scripts/setup.sh
            tqdm = None
        self._tqdm, self.bar = tqdm, None

    def __call__(self, stage, done, total):
        if self._tqdm is None:
            import sys

            print(f"[stratview] {stage}" + (f": {done} / {total} views" if total else ""), file=sys.stderr)
            return
        if self.bar is None and total:
            self.bar = self._tqdm(total=total, unit="view", desc=stage, leave=True)
        if self.bar is not None:
            self.bar.set_description(stage, refresh=False)
            if total:
                self.bar.update(max(0, done - self.bar.n))
            else:
                self.bar.refresh()

    def close(self):
        if self.bar is not None:
            self.bar.close()


# Settings of the self-calibration ladder (SelfCalibrationOptions) that reconstruct() also takes.
_LADDER_SETTINGS = ("distortion_rung", "predict_rungs", "max_metric_rms_ratio", "focal_prior", "focal_prior_sigma")


def reconstruct(database_path, assume: str = "constant", options=None, progress: bool = False, **settings):
    """Uncalibrated SfM from a COLMAP database alone (read-only): tracks from the verified
    inlier matches, projective reconstruction (RANSAC + resection + local / global projective BA
    with outlier rejection), the self-calibration ladder (``assume="constant"|"per_image"|"auto"``;
    only the image sizes are used, for the principal-point guess), metric BA. Returns a
    ReconstructResult (``model`` — a metric COLMAP model —, ``ladder`` with its stage report,
    ``projective``, ``status``). ``settings`` set ReconstructOptions fields, e.g.
    ``camera_model="SIMPLE_RADIAL"`` (the default; "SIMPLE_PINHOLE", "PINHOLE", "RADIAL", "OPENCV"), and
    the ladder's ``distortion_rung``, ``predict_rungs``, ``max_metric_rms_ratio``, ``focal_prior``,
    ``focal_prior_sigma`` (set on ``options.ladder``).
    ``progress=True`` shows a tqdm progress bar (stage, views registered / total)."""
    import stratview as sv

    opts = options if options is not None else ReconstructOptions()
    modes = {"constant": "constant", "per_image": "per_image", "auto": "auto"}
    if assume not in modes:
        raise ValueError(f"assume must be one of {sorted(modes)}, got {assume!r}")
    opts.intrinsics = modes[assume]
    for key, value in settings.items():
        if key.startswith("_"):
            raise ValueError(f"unknown reconstruct setting {key!r}")
        if key == "camera_model":
            value = sv.camera_model(value)
        if hasattr(opts, key):
            setattr(opts, key, value)
        elif key in _LADDER_SETTINGS:  # a setting of the self-calibration ladder
            setattr(opts.ladder, key, value)
        else:
            raise ValueError(f"unknown reconstruct setting {key!r}")
    db = read_database(database_path)
    if not progress:
        return _colmap.reconstruct_from_database(db, opts)
    bar = _ProgressBar()
    opts.progress = bar
    try:
        return _colmap.reconstruct_from_database(db, opts)
    finally:
        opts.progress = None
        bar.close()


def build_database(database_path, image_path, camera_model: str = "SIMPLE_RADIAL",
                   single_camera: bool = True, deterministic: bool = True):
    """A new COLMAP database of the images in ``image_path`` by pycolmap 4.2.1 on the CPU: SIFT
    features, exhaustive matching and two-view geometric verification, COLMAP's defaults but for
    ``camera_model`` (the model the database's cameras get), ``single_camera`` (one camera shared by
    all images, else one per image) and ``deterministic``: SIFT and matching on one thread and the
    verification's RANSAC seeded with 0, so that the same images give the same database on every
    run (with several threads the keypoints differ from run to run, and what the reconstruction
    finds on a weak sequence with them; measured on entry-P10: identical keypoints and geometries
    over two runs).
    Returns the path. ValueError if ``database_path`` exists: a database is never written over."""
    import pathlib

    import pycolmap

    db = pathlib.Path(database_path)
    if db.exists():
        raise ValueError(f"{db} exists: build_database writes only a new database")
    if not pathlib.Path(image_path).is_dir():
        raise ValueError(f"{image_path} is not a folder of images")
    if camera_model_id(camera_model) < 0:
        raise ValueError(f"unknown COLMAP camera model {camera_model!r}")
    ro = pycolmap.ImageReaderOptions()
    ro.camera_model = camera_model
    eo = pycolmap.FeatureExtractionOptions()
    mo = pycolmap.FeatureMatchingOptions()
    vo = pycolmap.TwoViewGeometryOptions()
    if deterministic:
        eo.num_threads = 1
        mo.num_threads = 1  # the pairs verified in one order, whatever the machine's load
        vo.ransac.random_seed = 0
    mode = pycolmap.CameraMode.SINGLE if single_camera else pycolmap.CameraMode.PER_IMAGE
    pycolmap.extract_features(str(db), str(image_path), camera_mode=mode, reader_options=ro,
                              extraction_options=eo, device=pycolmap.Device.cpu)
    pycolmap.match_exhaustive(str(db), matching_options=mo, verification_options=vo,
                              device=pycolmap.Device.cpu)
    return db
