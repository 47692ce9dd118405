"""Seeded synthetic image pairs with exact ground-truth flow and occlusion.

A scene is a textured room (or, for the planar kind, one large tilted plane) with random
rectangles, boxes and a height-field terrain floor, lit by one directional light. Camera 1
moves by one of the five motion kinds of twoview's synthetic scenes
(geometry/synthetic/synthetic_scene.h): general, forward, sideways, planar, rotation; in some
scenes a few objects also move on their own (as in Middlebury's flow pairs).
Both images are ray-cast at the pixel centres with textures band-limited to the pixel
footprint; then each image gets its own exposure (gain, gamma, bias, vignetting, a smooth
illumination change), blur, noise, 8-bit quantization and sometimes JPEG compression.

The ground truth is geometric: flow(p) = project_1(X(p)) - p for the surface point X(p) seen
at pixel p of image 0 (defined everywhere, as Middlebury's), and `visible` says whether X(p) is
also seen by camera 1 (inside image 1 and not occluded, checked by a ray from camera 1's
centre). No evaluation images are used: everything is procedural.

    pair = render_pair(seed=7)         # dict, see render_pair
"""
import cv2
import numpy as np

from scene import Box, Rectangle, Scene, Terrain
from textures import Texture

KINDS = ("general", "forward", "sideways", "planar", "rotation")


def rotation(axis, angle):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    return cv2.Rodrigues(axis * angle)[0]


def random_rotation(rng, max_angle):
    return rotation(rng.normal(size=3), max_angle * rng.random())


def unit(rng):
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)


class Camera:
    """Pinhole camera; `R`, `t` map camera-0 coordinates to this camera (X = R X0 + t)."""

    def __init__(self, K, R, t, width, height):
        self.K, self.R, self.t = K, np.asarray(R, float), np.asarray(t, float)
        self.width, self.height = width, height
        self.center = -self.R.T @ self.t  # in camera 0

    def rays(self, px, py):
        """Unit directions in camera-0 coordinates through pixels (px, py) (flat arrays)."""
        Kinv = np.linalg.inv(self.K)
        d = np.stack([px, py, np.ones_like(px)], 1) @ Kinv.T @ self.R  # R^T applied per row
        return d / np.linalg.norm(d, axis=1, keepdims=True)

    def project(self, X):
        Xc = X @ self.R.T + self.t
        uvw = Xc @ self.K.T
        return uvw[:, :2] / uvw[:, 2:3], Xc[:, 2]


def make_scene(rng, kind, depth, rich_textures=False):
    """Random surfaces around camera 0, `depth` the typical scene depth (m)."""
    tex = lambda: Texture(rng, rich=rich_textures)  # noqa: E731
    surfaces = []
    if kind == "planar":
        n = rotation(unit(rng), np.radians(30) * rng.random()) @ np.array([0.0, 0.0, 1.0])
        a1 = np.cross(n, unit(rng))
        surfaces.append(Rectangle(depth * n / max(n[2], 0.5), a1, np.cross(n, a1),
                                  (np.inf, np.inf), tex()))
    else:
        yaw = rotation([0, 1, 0], np.radians(rng.uniform(-35, 35)))
        Rroom = yaw @ random_rotation(rng, np.radians(6))
        half = depth * np.array([rng.uniform(0.7, 1.6), rng.uniform(0.4, 0.9), rng.uniform(0.8, 1.6)])
        center = depth * np.array([rng.uniform(-0.3, 0.3), rng.uniform(-0.1, 0.2), 0.0])
        center[2] = depth * rng.uniform(1.2, 2.2) - half[2]  # back wall at about 1.2..2.2 depth
        surfaces.append(Box(center, Rroom, half, [tex() for _ in range(6)], inside=True))
        if rng.random() < 0.5:  # uneven floor above the room's floor
            floor = Rroom[:, 1] @ center + half[1] * rng.uniform(0.5, 0.9)
            surfaces.append(Terrain(rng, Rroom[:, 1], Rroom[:, 0], floor, tex(),
                                    depth * rng.uniform(0.03, 0.25), depth * rng.uniform(0.3, 2.0)))
        for _ in range(int(rng.integers(0, 6))):  # rectangles in front of camera 0
            c = _in_view(rng, depth)
            a1, a2 = unit(rng), unit(rng)
            size = depth * np.exp(rng.uniform(np.log(0.04), np.log(0.6), size=2))
            surfaces.append(Rectangle(c, a1, a2, size, tex()))
        for _ in range(int(rng.integers(0, 6))):
            size = depth * np.exp(rng.uniform(np.log(0.03), np.log(0.35), size=3))
            surfaces.append(Box(_in_view(rng, depth), random_rotation(rng, np.pi), size,
                                [tex() for _ in range(6)]))
    light = np.array([0.0, 0.0, 1.0]) + rng.normal(scale=0.8, size=3)
    return Scene(surfaces, light, ambient=rng.uniform(0.25, 0.7))


def _in_view(rng, depth):
    z = depth * rng.uniform(0.35, 1.3)
    return np.array([rng.uniform(-0.5, 0.5) * z, rng.uniform(-0.35, 0.35) * z, z])


BASELINE = (0.002, 0.1)  # fraction of the scene depth
ROTATION_DEG = (0.05, 8.0)  # range of the rotation's bound


def make_motion(rng, kind, depth, baseline_range=BASELINE, rotation_range_deg=ROTATION_DEG):
    """cam1_from_cam0 (R, t) for a motion kind, as MakeSyntheticScene draws them, with a
    baseline of 0.2..10 % of the scene depth and rotations up to a bound of 0.05..8 degrees
    (both log-uniform, so that small motions, as in video, are as common as large ones; the
    angle is uniform below the bound). Forward and sideways motions keep the bound below 5
    degrees, pure rotations above 1 degree."""
    max_rot = np.radians(np.exp(rng.uniform(np.log(rotation_range_deg[0]),
                                            np.log(rotation_range_deg[1]))))
    baseline = depth * np.exp(rng.uniform(np.log(baseline_range[0]), np.log(baseline_range[1])))
    if kind in ("general", "planar"):
        R, c1 = random_rotation(rng, max_rot), baseline * unit(rng)
    elif kind == "forward":
        R = random_rotation(rng, min(max_rot, np.radians(5)))
        d = np.array([0.05 * rng.normal(), 0.02 * rng.normal(), 1.0]) * rng.choice([-1, 1])
        c1 = baseline * d / np.linalg.norm(d)
    elif kind == "sideways":
        R = random_rotation(rng, min(max_rot, np.radians(5)))
        d = np.array([1.0, 0.02 * rng.normal(), 0.05 * rng.normal()]) * rng.choice([-1, 1])
        c1 = baseline * d / np.linalg.norm(d)
    else:  # rotation
        R, c1 = random_rotation(rng, max(max_rot, np.radians(1))), np.zeros(3)
    return R, -R @ c1


def object_motions(rng, scene, depth):
    """Independent rigid motions of some rectangles and boxes (not the room or the terrain),
    as Middlebury's moving objects: in 40 % of the scenes each such object moves with
    probability 1/2, rotating up to 3 degrees about its centre and translating 0.2..3 % of
    the scene depth. Returns {surface index: (R, t)} for X -> R X + t in camera 0."""
    motions = {}
    if rng.random() >= 0.4:
        return motions
    for k, s in enumerate(scene.surfaces):
        if not np.isfinite(s.bound()[1]) or rng.random() >= 0.5:
            continue
        Rm = random_rotation(rng, np.radians(3.0))
        shift = depth * np.exp(rng.uniform(np.log(0.002), np.log(0.03))) * unit(rng)
        motions[k] = (Rm, s.c - Rm @ s.c + shift)
    return motions


def cast_pixels(scene, cam, px, py, filtered=True):
    """Radiance, hit points and hit distances for pixels (px, py) of `cam` (flat arrays)."""
    D = cam.rays(px, py)
    t, which = scene.cast(cam.center, D)
    tf = np.where(np.isfinite(t), t, 0)
    X = cam.center + tf[:, None] * D
    if filtered:  # metres per pixel across the ray (the pixel's angle shrinks off-axis)
        dz = (D @ cam.R.T)[:, 2]
        L = scene.radiance(X, which, D, tf * dz * dz / cam.K[0, 0])
    else:
        L = scene.radiance(X, which)
    return L, X, t, which


def visible_from(scene, cam, X, static=True):
    """Whether points X (camera 0 coordinates) are seen by `cam`: inside its image and the
    first hit of the ray from its centre (`scene` as at the time of `cam`'s image)."""
    x1, z1 = cam.project(X)
    inside = (z1 > 0) & (x1[:, 0] >= -0.5) & (x1[:, 0] < cam.width - 0.5)
    inside &= (x1[:, 1] >= -0.5) & (x1[:, 1] < cam.height - 0.5)
    if static and not np.any(cam.center):  # pure rotation, static scene: nothing hides
        return inside, x1
    v = X - cam.center
    dist = np.linalg.norm(v, axis=1)
    t, _ = scene.cast(cam.center, v / np.maximum(dist, 1e-12)[:, None])
    return inside & (t >= dist * (1 - 1e-7) - 1e-7), x1


def photometric(rng, L, shape, gain, gamma, bias):
    """Exposure, vignetting, illumination change, blur, noise, quantization, JPEG."""
    h, w = shape
    img = L.reshape(h, w)
    yy, xx = np.mgrid[0:h, 0:w]
    r2 = ((xx - w / 2) ** 2 + (yy - h / 2) ** 2) / (w * w / 4 + h * h / 4)
    img = img * (1 - rng.uniform(0, 0.35) * r2)
    field = cv2.resize(rng.normal(size=(3, 4)), (w, h), interpolation=cv2.INTER_CUBIC)
    img = img * np.exp(rng.uniform(0, 0.06) * field)
    img = 255.0 * np.clip(gain * img, 0, 1.2) ** gamma + bias
    if rng.random() < 0.5:
        img = cv2.GaussianBlur(img, (0, 0), rng.uniform(0.3, 1.2))
    if rng.random() < 0.2:  # short motion blur
        n = int(rng.integers(2, 6))
        k = np.zeros((n, n))
        k[n // 2, :] = 1.0 / n
        k = cv2.warpAffine(k, cv2.getRotationMatrix2D((n / 2 - 0.5, n / 2 - 0.5),
                                                      rng.uniform(0, 180), 1.0), (n, n))
        img = cv2.filter2D(img, -1, k / max(k.sum(), 1e-9))
    sigma = np.exp(rng.uniform(np.log(0.2), np.log(3.0)))
    img = img + rng.normal(scale=sigma, size=img.shape) * np.sqrt(np.clip(img, 1, 255) / 128)
    img = np.clip(np.round(img), 0, 255).astype(np.uint8)
    if rng.random() < 0.2:
        ok, buf = cv2.imencode(".jpg", img, [cv2.IMWRITE_JPEG_QUALITY, int(rng.integers(60, 96))])
        img = cv2.imdecode(buf, cv2.IMREAD_GRAYSCALE)
    return img


def render_pair(seed, width=640, height=480, kind=None, effects=True, baseline_range=BASELINE,
                rotation_range_deg=ROTATION_DEG, texture="smooth"):
    """Renders one pair. Returns a dict: image0, image1 (uint8 H x W gray), flow (float32
    H x W x 2, exact 0 -> 1), visible (bool H x W), depth0 (float32, z in camera 0), depth1
    (float32, z in camera 1 of what image 1 shows), K, R, t (cam1_from_cam0), kind, seed,
    moving (bool H x W, on an independently moving object), motions, and the scenes at both
    times and the cameras (for tests). effects=False gives the radiance images without
    exposure changes, blur, noise or compression (x 255, float). `baseline_range` and
    `rotation_range_deg` are make_motion's ranges (the defaults give the training data's pairs);
    texture="rich" gives textures with detail down to the pixel (textures.Texture)."""
    if texture not in ("smooth", "rich"):
        raise ValueError(f"texture must be smooth or rich, got {texture!r}")
    rng = np.random.default_rng(seed)
    for _attempt in range(20):
        kind_i = kind or KINDS[int(rng.integers(0, len(KINDS)))]
        depth = np.exp(rng.uniform(np.log(1.5), np.log(8.0)))
        f = width * rng.uniform(0.65, 1.1)
        K = np.array([[f, 0, (width - 1) / 2], [0, f, (height - 1) / 2], [0, 0, 1.0]])
        scene = make_scene(rng, kind_i, depth, rich_textures=texture == "rich")
        R, t = make_motion(rng, kind_i, depth, baseline_range, rotation_range_deg)
        cam0 = Camera(K, np.eye(3), np.zeros(3), width, height)
        cam1 = Camera(K, R, t, width, height)
        yy, xx = np.mgrid[0:height, 0:width].astype(float)
        px, py = xx.ravel(), yy.ravel()
        L0, X0, t0, which0 = cast_pixels(scene, cam0, px, py)
        if not np.all(np.isfinite(t0)):
            continue
        motions = object_motions(rng, scene, depth) if kind_i != "planar" else {}
        scene1 = scene.moved(motions)
        X1 = X0.copy()  # the points at the time of image 1, in camera-0 coordinates
        moving = np.isin(which0, list(motions))
        for k, (Rm, tm) in motions.items():
            sel = which0 == k
            X1[sel] = X0[sel] @ Rm.T + tm
        vis, x1 = visible_from(scene1, cam1, X1, static=not motions)
        flow = (x1 - np.stack([px, py], 1)).reshape(height, width, 2)
        mag = np.linalg.norm(flow, axis=2)
        if vis.mean() < 0.3 or np.median(mag) > 150:  # too little overlap / too large
            continue
        L1, X1_seen, t1, _ = cast_pixels(scene1, cam1, px, py)
        if not np.all(np.isfinite(t1)):
            continue
        break
    else:
        raise RuntimeError(f"render_pair(seed={seed}): no valid scene in 20 attempts")
    if effects:
        gain = rng.uniform(0.7, 1.5)
        gamma = rng.uniform(0.8, 1.25)
        bias = rng.uniform(-10, 10)
        image0 = photometric(rng, L0, (height, width), gain, gamma, bias)
        # Exposure changes between the frames: mostly small (video), sometimes large.
        big = rng.random() < 0.2
        image1 = photometric(rng, L1, (height, width),
                             gain * np.exp(rng.normal(0, 0.15 if big else 0.04)),
                             gamma * np.exp(rng.normal(0, 0.05 if big else 0.02)),
                             bias + rng.normal(0, 5 if big else 2))
    else:
        image0 = (255 * L0).reshape(height, width)
        image1 = (255 * L1).reshape(height, width)
    return {"image0": image0, "image1": image1, "flow": flow.astype(np.float32),
            "visible": vis.reshape(height, width),
            "moving": moving.reshape(height, width),
            "depth0": X0[:, 2].reshape(height, width).astype(np.float32),
            "depth1": (X1_seen @ R[2] + t[2]).reshape(height, width).astype(np.float32),
            "K": K, "R": R, "t": t, "kind": kind_i, "seed": seed, "motions": motions,
            "scene": scene, "scene1": scene1, "cam0": cam0, "cam1": cam1}
