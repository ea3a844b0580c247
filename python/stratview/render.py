"""A renderer of textured synthetic scenes with exact ground truth (numpy + Pillow).

Scenes are sets of textured rectangles (a ground plane, walls and boxes) with dense, non-repeating
procedural texture so that SIFT finds many distinctive features. Cameras follow COLMAP's
conventions: x_cam = R X + t, pixel = K x_cam / z with the centre of the top-left pixel at
(0.5, 0.5). ``render_dataset`` writes the images and ``ground_truth.json`` (K, R, t per image).

Motions: ``"general"`` (cameras around the scene at varied elevation and distance, constant K),
``"zoom"`` (the same with a focal length that changes along the sequence) and ``"orbit"`` (a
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
            radius = g.uniform(5.0, 7.0) * (0.75 if motion == "zoom" else 1.0)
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
