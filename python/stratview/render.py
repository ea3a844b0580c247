"""A renderer of textured synthetic scenes with exact ground truth (numpy + Pillow).

Scenes are sets of textured rectangles (a ground plane, walls and boxes) with dense, non-repeating
procedural texture so that SIFT finds many distinctive features. Cameras follow COLMAP's
conventions: x_cam = R X + t, pixel = K x_cam / z with the centre of the top-left pixel at
(0.5, 0.5). ``render_dataset`` writes the images and ``ground_truth.json`` (K, R, t per image).

Motions: ``"general"`` (cameras around the scene at varied elevation and distance, constant K),
``"zoom"`` (the same path with a focal length that grows along the sequence, 1 → 1.6 times, and the
distance to the scene growing with it, so that every view frames as much of the scene) and ``"orbit"`` (a
single-axis turntable orbit at fixed elevation — a critical motion for self-calibration, kept as
a deliberate negative case).
"""

from __future__ import annotations

import json
import pathlib
from dataclasses import dataclass, field

import numpy as np


@dataclass
class Quad:
    origin: np.ndarray  # a corner (3,)
    u: np.ndarray       # edge vector (3,)
    v: np.ndarray       # edge vector (3,)
    texture: np.ndarray  # (h, w, 3) uint8


@dataclass
class Scene:
    quads: list = field(default_factory=list)
    sky: tuple = (170, 200, 235)


def _noise_texture(g, size, cells):
    """Multi-octave value noise, coloured, plus random shapes: dense distinctive texture."""
    h = w = size
    img = np.zeros((h, w, 3))
    for octave, weight in ((cells, 0.5), (cells * 3, 0.3), (cells * 9, 0.2)):
        grid = g.uniform(0, 1, (octave + 1, octave + 1, 3))
        ys = np.linspace(0, octave, h, endpoint=False)
        xs = np.linspace(0, octave, w, endpoint=False)
        y0, x0 = ys.astype(int), xs.astype(int)
        fy, fx = (ys - y0)[:, None, None], (xs - x0)[None, :, None]
        fy, fx = fy * fy * (3 - 2 * fy), fx * fx * (3 - 2 * fx)
        a = grid[y0][:, x0]
        b = grid[y0][:, x0 + 1]
        c = grid[y0 + 1][:, x0]
        d = grid[y0 + 1][:, x0 + 1]
        img += weight * ((a * (1 - fx) + b * fx) * (1 - fy) + (c * (1 - fx) + d * fx) * fy)
    yy, xx = np.mgrid[0:h, 0:w]
    for _ in range(60):  # discs and squares of random colour
        cy, cx, r = g.uniform(0, h), g.uniform(0, w), g.uniform(size / 80, size / 15)
        col = g.uniform(0, 1, 3)
        if g.uniform() < 0.5:
            mask = (yy - cy) ** 2 + (xx - cx) ** 2 < r * r
        else:
            mask = (np.abs(yy - cy) < r) & (np.abs(xx - cx) < r * g.uniform(0.3, 1.0))
        img[mask] = 0.3 * img[mask] + 0.7 * col
    return (255 * np.clip(img, 0, 1)).astype(np.uint8)


def _box(g, centre, size, tex_size):
    cx, cy, cz = centre
    sx, sy, sz = size
    o = np.array([cx - sx / 2, cy - sy / 2, 0.0])
    X, Y, Z = np.array([sx, 0, 0.0]), np.array([0, sy, 0.0]), np.array([0, 0, sz])
    faces = [(o, X, Y), (o + Z, X, Y), (o, X, Z), (o + Y, X, Z), (o, Y, Z), (o + X, Y, Z)]
    return [Quad(np.array(a, float), np.array(b, float), np.array(c, float), _noise_texture(g, tex_size, 6))
            for a, b, c in faces]


def make_scene(seed: int = 0, tex_size: int = 512) -> Scene:
    """A ground plane (18 m square), three walls and three boxes, all textured (seeded)."""
    g = np.random.default_rng(seed)
    s = Scene()
    s.quads.append(Quad(np.array([-9.0, -9, 0]), np.array([18.0, 0, 0]), np.array([0, 18.0, 0]),
                        _noise_texture(g, 2048, 24)))
    for o, u in (([-9.0, 9, 0], [18.0, 0, 0]), ([-9.0, -9, 0], [0, 18.0, 0]), ([9.0, -9, 0], [0, 18.0, 0])):
        s.quads.append(Quad(np.array(o), np.array(u), np.array([0, 0, 5.0]), _noise_texture(g, 1024, 16)))
    for centre, size in (((-1.2, 0.8, 0), (1.2, 1.0, 1.4)), ((1.3, -0.6, 0), (1.0, 1.4, 0.9)),
                         ((0.2, -1.8, 0), (0.8, 0.8, 0.6))):
        s.quads += _box(g, centre, size, tex_size)
    return s


def look_at(centre, target, up=(0, 0, 1.0), roll=0.0):
    """R (world → camera) of a camera at ``centre`` looking at ``target`` (y down, z forward)."""
    z = np.asarray(target, float) - np.asarray(centre, float)
    z /= np.linalg.norm(z)
    x = np.cross(z, np.asarray(up, float))
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    R = np.vstack([x, y, z])
    c, s = np.cos(roll), np.sin(roll)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]]) @ R


def render(scene: Scene, K, R, t, width: int, height: int, supersample: int = 2) -> np.ndarray:
    """(height, width, 3) uint8 image of the scene (ray casting, supersampled)."""
    K, R, t = (np.asarray(a, float) for a in (K, R, t))
    C = -R.T @ t
    ss = supersample
    offs = (np.arange(ss) + 0.5) / ss
    jj, ii = np.meshgrid(np.arange(width), np.arange(height))
    acc = np.zeros((height, width, 3))
    Kinv = np.linalg.inv(K)
    for oy in offs:
        for ox in offs:
            pix = np.stack([jj + ox, ii + oy, np.ones_like(jj, float)], -1).reshape(-1, 3)
            d = (R.T @ (Kinv @ pix.T)).T
            best_t = np.full(len(d), np.inf)
            colour = np.tile(np.array(scene.sky, float), (len(d), 1))
            for q in scene.quads:
                n = np.cross(q.u, q.v)
                denom = d @ n
                with np.errstate(divide="ignore", invalid="ignore"):
                    tt = ((q.origin - C) @ n) / denom
                p = C + tt[:, None] * d
                rel = p - q.origin
                a = rel @ q.u / (q.u @ q.u)
                b = rel @ q.v / (q.v @ q.v)
                hit = (tt > 1e-6) & (tt < best_t) & (a >= 0) & (a <= 1) & (b >= 0) & (b <= 1)
                if not hit.any():
                    continue
                h, w = q.texture.shape[:2]
                fx, fy = a[hit] * (w - 1), b[hit] * (h - 1)
                x0, y0 = np.floor(fx).astype(int), np.floor(fy).astype(int)
                x1, y1 = np.minimum(x0 + 1, w - 1), np.minimum(y0 + 1, h - 1)
                wx, wy = (fx - x0)[:, None], (fy - y0)[:, None]
                T = q.texture.astype(float)
                col = (T[y0, x0] * (1 - wx) + T[y0, x1] * wx) * (1 - wy) + (T[y1, x0] * (1 - wx) + T[y1, x1] * wx) * wy
                colour[hit] = col
                best_t[hit] = tt[hit]
            acc += colour.reshape(height, width, 3)
    return np.clip(acc / (ss * ss), 0, 255).astype(np.uint8)


def camera_path(motion: str, n: int, seed: int = 0, width: int = 640, height: int = 480, focal: float = 600.0):
    """Ground-truth (K, R, t) per view for ``motion`` in {"general", "zoom", "orbit"}."""
    g = np.random.default_rng(seed)
    cams = []
    for i in range(n):
        f = focal
        if motion == "zoom":
            f = focal * (1.0 + 0.6 * i / max(1, n - 1))
        K = np.array([[f, 0, width / 2], [0, f, height / 2], [0, 0, 1.0]])
        if motion == "orbit":
            ang = 2 * np.pi * 0.5 * i / n
            C = np.array([6.0 * np.cos(ang), 6.0 * np.sin(ang), 2.5])
            R = look_at(C, (0, 0, 0.5))
        elif motion in ("general", "zoom"):
            ang = -0.9 + 1.8 * i / max(1, n - 1) + g.uniform(-0.1, 0.1)
            # Zoom: the distance grows with the focal length (the framing kept). Cameras brought in
            # closer while zooming in saw one or two planes in their last views, where the projective
            # reconstruction is not determined: a projective BA started at the true cameras drifted to
            # the same wrong optimum as the reconstruction (RMS 0.199 vs 0.267 px at the truth), and
            # 4 of 8 seeds failed (0.75 times the distance, seeds 2–9; 2026-12-24).
            radius = g.uniform(5.0, 7.0) * (f / focal if motion == "zoom" else 1.0)
            C = np.array([radius * np.cos(ang) - 0.5, radius * np.sin(ang), g.uniform(1.2, 3.8)])
            target = np.array([g.uniform(-0.6, 0.6), g.uniform(-0.6, 0.6), g.uniform(0.0, 1.0)])
            R = look_at(C, target, roll=g.uniform(-0.25, 0.25))
        else:
            raise ValueError(f"motion must be 'general', 'zoom' or 'orbit', got {motion!r}")
        cams.append((K, R, -R @ C))
    return cams


def render_dataset(folder, motion: str = "general", n: int = 10, seed: int = 0, width: int = 640,
                   height: int = 480, focal: float = 600.0, supersample: int = 2):
    """Renders ``n`` views to ``folder/images/view_XX.png`` and writes
    ``folder/ground_truth.json``. Returns the ground truth as a dict."""
    from PIL import Image as PILImage

    folder = pathlib.Path(folder)
    (folder / "images").mkdir(parents=True, exist_ok=True)
    scene = make_scene(seed)
    truth = {"motion": motion, "width": width, "height": height, "images": []}
    for i, (K, R, t) in enumerate(camera_path(motion, n, seed, width, height, focal)):
        name = f"view_{i:02d}.png"
        PILImage.fromarray(render(scene, K, R, t, width, height, supersample)).save(folder / "images" / name)
        truth["images"].append({"name": name, "K": K.tolist(), "R": R.tolist(), "t": t.tolist()})
    (folder / "ground_truth.json").write_text(json.dumps(truth, indent=1))
    return truth


# ---------------------------------------------------------------- planar shape patterns (recognition)


def random_shapes(g, n_polygons: int = 8, n_ellipses: int = 5, size=(480, 640), min_gap: float = 80.0):
    """Non-overlapping black shapes for a ``size`` = (height, width) pattern: ``n_polygons``
    rotated rectangles and right triangles (vertex arrays (k, 2)) and ``n_ellipses`` ellipses
    (centre, a, b, θ), in pixel coordinates ((0, 0) the centre of the top-left pixel)."""
    h, w = size
    polys, ellipses, centres = [], [], []
    for _ in range(10000):
        if len(polys) + len(ellipses) == n_polygons + n_ellipses:
            break
        c = g.uniform([70, 70], [w - 70, h - 70])
        if centres and np.min(np.linalg.norm(np.array(centres) - c, axis=1)) < min_gap:
            continue
        centres.append(c)
        th = g.uniform(0, np.pi)
        if len(polys) < n_polygons:
            R = np.array([[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]])
            a, b = g.uniform(14, 32, 2)
            P = np.array([[-a, -b], [a, -b], [a, b], [-a, b]]) if g.uniform() < 0.6 else np.array([[-a, -b], [a, -b], [-a, b]])
            polys.append(c + P @ R.T)
        else:
            ellipses.append((c, g.uniform(18, 32), g.uniform(9, 16), th))
    else:
        raise ValueError("cannot place that many shapes with that gap")
    return polys, ellipses


def shape_image(polygons, ellipses=(), H=np.eye(3), size=(480, 640), supersample: int = 3) -> np.ndarray:
    """(height, width) uint8 image: black convex polygons and ellipses (model coordinates) seen
    through the homography H (model → image pixel), white elsewhere; each shape is rasterised in
    its bounding box only, ``supersample``² samples per pixel."""
    h, w = size
    ss = supersample
    Hinv = np.linalg.inv(np.asarray(H, float))
    acc = np.zeros((h, w))

    def bbox(pts):
        y = np.c_[pts, np.ones(len(pts))] @ np.asarray(H, float).T
        y = y[:, :2] / y[:, 2:]
        lo = np.clip(np.floor(y.min(0)).astype(int) - 2, 0, [w, h])
        hi = np.clip(np.ceil(y.max(0)).astype(int) + 3, 0, [w, h])
        return lo, hi

    shapes = [("polygon", np.asarray(P, float)) for P in polygons] + [("ellipse", e) for e in ellipses]
    for kind, s in shapes:
        if kind == "polygon":
            outline = s
        else:
            c, a, b, th = s
            R = np.array([[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]])
            outline = np.asarray(c) + np.array([[-a, -b], [a, -b], [a, b], [-a, b]]) @ R.T
        lo, hi = bbox(outline)
        if np.any(hi <= lo):
            continue
        ys, xs = np.mgrid[lo[1] * ss:hi[1] * ss, lo[0] * ss:hi[0] * ss]
        pix = np.c_[(xs.ravel() + 0.5) / ss - 0.5, (ys.ravel() + 0.5) / ss - 0.5, np.ones(xs.size)]
        m = pix @ Hinv.T
        m = m[:, :2] / m[:, 2:]
        if kind == "polygon":
            e = np.roll(s, -1, axis=0) - s
            cross = e[:, 0][None] * (m[:, 1:2] - s[:, 1][None]) - e[:, 1][None] * (m[:, 0:1] - s[:, 0][None])
            inside = np.all(cross > 0, axis=1) | np.all(cross < 0, axis=1)
        else:
            q = (m - c) @ R
            inside = (q[:, 0] / a) ** 2 + (q[:, 1] / b) ** 2 <= 1
        cover = inside.reshape(hi[1] - lo[1], ss, hi[0] - lo[0], ss).mean(axis=(1, 3))
        acc[lo[1]:hi[1], lo[0]:hi[0]] = np.maximum(acc[lo[1]:hi[1], lo[0]:hi[0]], cover)
    return np.round(255 * (1 - acc)).astype(np.uint8)


def plane_scene(texture, extent=(6.4, 4.8)) -> Scene:
    """A scene of one textured rectangle in the plane z = 0: ``texture`` (h, w) or (h, w, 3)
    uint8 spread over [0, extent[0]] × [0, extent[1]], on a white background."""
    tex = np.asarray(texture)
    if tex.ndim == 2:
        tex = np.repeat(tex[:, :, None], 3, axis=2)
    return Scene(quads=[Quad(np.zeros(3), np.array([extent[0], 0, 0.0]), np.array([0, extent[1], 0.0]), tex)],
                 sky=(255, 255, 255))


def plane_homography(K, R, t, texture_shape, extent=(6.4, 4.8)) -> np.ndarray:
    """The homography texture pixel → image pixel of :func:`plane_scene` seen by (K, R, t), both
    with (0, 0) the centre of the top-left pixel (``render`` samples the texture at
    (a (w − 1), b (h − 1)) and puts pixel centres at (i + 0.5)), normalised to H[2, 2] = 1."""
    h, w = texture_shape[:2]
    M = np.array([[extent[0] / (w - 1), 0, 0], [0, extent[1] / (h - 1), 0], [0, 0, 1.0]])
    H = np.array([[1, 0, -0.5], [0, 1, -0.5], [0, 0, 1.0]]) @ np.asarray(K, float) @ np.c_[np.asarray(R, float)[:, :2],
                                                                                        np.asarray(t, float)] @ M
    return H / H[2, 2]


def plane_view(g, distance=(9.0, 12.0), tilt: float = 0.6, focal: float = 900.0, width: int = 640, height: int = 480,
               extent=(6.4, 4.8)):
    """A random camera (K, R, t) looking at the centre of :func:`plane_scene`'s rectangle from
    ``distance`` at up to ``tilt`` rad off its normal, with a random roll."""
    K = np.array([[focal, 0, width / 2], [0, focal, height / 2], [0, 0, 1.0]])
    centre = np.array([extent[0] / 2, extent[1] / 2, 0.0])
    az, el, d = g.uniform(0, 2 * np.pi), g.uniform(0, tilt), g.uniform(*distance)
    C = centre + d * np.array([np.sin(el) * np.cos(az), np.sin(el) * np.sin(az), -np.cos(el)])
    R = look_at(C, centre + g.uniform(-0.3, 0.3, 3) * [1, 1, 0], up=(0, -1.0, 0), roll=g.uniform(-0.5, 0.5))
    return K, R, -R @ C
