"""Procedural textures for the synthetic renderer: albedo as a function of 2D surface
coordinates (metres), optionally band-limited to a pixel footprint so that a single ray per
pixel gives an anti-aliased image.

Every texture is a pattern p(u, v) in [0, 1] mixed between two albedos. Patterns: fractal value
noise, oriented gratings, checkerboards, thresholded noise (blobs), and nearly flat surfaces
(the aperture problem). Band-limiting: an octave or grating whose period is shorter than about
two footprints fades to its mean, and a sharp step is smoothed over one footprint. With
footprint = 0 a texture is an exact function of (u, v), which the renderer's exactness test
uses.
"""
import numpy as np

TABLE = 256  # value-noise lattice period (cells)


def _smooth(t):
    return t * t * (3.0 - 2.0 * t)


class ValueNoise:
    """Value noise on a periodic lattice of random values, smoothstep-interpolated."""

    def __init__(self, rng):
        self.flat = rng.random(TABLE * TABLE)

    def __call__(self, x, y):
        ix, iy = np.floor(x), np.floor(y)
        fx, fy = _smooth(x - ix), _smooth(y - iy)
        i0 = ix.astype(np.int64) & (TABLE - 1)
        j0 = (iy.astype(np.int64) & (TABLE - 1)) * TABLE
        i1 = (i0 + 1) & (TABLE - 1)
        j1 = (j0 + TABLE) & (TABLE * TABLE - 1)
        t = self.flat
        a00, a01 = t[j0 + i0], t[j0 + i1]
        a10, a11 = t[j1 + i0], t[j1 + i1]
        a = a00 + fx * (a01 - a00)
        return a + fy * (a10 + fx * (a11 - a10) - a)


def _fade(freq, footprint):
    """Weight of a component of `freq` cycles/m seen with `footprint` m per pixel: 1 well below
    Nyquist, 0 above it (a component finer than about two pixels becomes its mean)."""
    if footprint is None:
        return 1.0
    return np.clip(2.0 - 4.0 * freq * footprint, 0.0, 1.0)


class Texture:
    """A random procedural texture; call with surface coordinates u, v (metres) and the pixel
    footprint (metres per pixel at each point, or None for the exact, unfiltered pattern)."""

    KINDS = ("noise", "grating", "checker", "blobs", "flat")

    def __init__(self, rng, kind=None, rich=False):
        """rich=False: the learned confidence's training textures (smooth, often low in detail).
        rich=True: detail down to the pixel and sharp edges more often, as in real photographs
        (corners for keypoint detectors); a pose benchmark's textures."""
        if rich:
            self._init_rich(rng, kind)
            return
        self.kind = kind or rng.choice(self.KINDS, p=[0.4, 0.15, 0.15, 0.2, 0.1])
        self.noise = ValueNoise(rng)
        self.albedo = np.sort(rng.uniform(0.03, 0.97, 2))
        if self.kind == "flat":  # low contrast: textureless surfaces with faint detail
            mid = rng.uniform(0.15, 0.85)
            self.albedo = mid + np.array([-1.0, 1.0]) * rng.uniform(0.0, 0.03)
        self.base_freq = np.exp(rng.uniform(np.log(1.0), np.log(60.0)))  # cycles per metre
        self.octaves = int(rng.integers(2, 6))
        self.persistence = rng.uniform(0.35, 0.75)
        self.angle = rng.uniform(0, np.pi)
        self.offsets = rng.uniform(0, TABLE, (8, 2))
        self.gratings = [(rng.uniform(0, np.pi), np.exp(rng.uniform(np.log(0.5), np.log(30.0))),
                          rng.uniform(0, 2 * np.pi)) for _ in range(int(rng.integers(1, 4)))]
        self.sharpness = np.exp(rng.uniform(np.log(2.0), np.log(60.0)))  # of blob edges
        self.detail = rng.uniform(0.0, 0.3)  # fine noise added to structured patterns

    def _init_rich(self, rng, kind):
        self.kind = kind or rng.choice(self.KINDS, p=[0.3, 0.1, 0.2, 0.35, 0.05])
        self.noise = ValueNoise(rng)
        self.albedo = np.sort(rng.uniform(0.03, 0.97, 2))
        if self.albedo[1] - self.albedo[0] < 0.25:  # contrast of a printed or painted surface
            self.albedo = np.clip(self.albedo.mean() + np.array([-0.15, 0.15]), 0.0, 1.0)
        if self.kind == "flat":
            mid = rng.uniform(0.15, 0.85)
            self.albedo = mid + np.array([-1.0, 1.0]) * rng.uniform(0.02, 0.06)
        self.base_freq = np.exp(rng.uniform(np.log(2.0), np.log(40.0)))
        self.octaves = int(rng.integers(5, 9))  # the finest octaves fade at the pixel footprint
        self.persistence = rng.uniform(0.55, 0.85)
        self.angle = rng.uniform(0, np.pi)
        self.offsets = rng.uniform(0, TABLE, (8, 2))
        self.gratings = [(rng.uniform(0, np.pi), np.exp(rng.uniform(np.log(1.0), np.log(40.0))),
                          rng.uniform(0, 2 * np.pi)) for _ in range(int(rng.integers(2, 4)))]
        self.sharpness = np.exp(rng.uniform(np.log(10.0), np.log(100.0)))
        self.detail = rng.uniform(0.2, 0.5)
        # Many octaves average out: a larger gain keeps the noise's contrast near a photograph's.
        self.noise_gain = rng.uniform(4.0, 8.0)

    def _fractal(self, u, v, footprint, freq, octaves, persistence):
        c, s = np.cos(self.angle), np.sin(self.angle)
        ru, rv = c * u - s * v, s * u + c * v
        total = np.zeros_like(u)
        norm = 0.0
        amp = 1.0
        for k in range(octaves):
            w = amp * _fade(freq, footprint)
            ox, oy = self.offsets[k % len(self.offsets)]
            n = self.noise(ru * freq + ox, rv * freq + oy)
            total += w * (n - 0.5)
            norm += amp
            amp *= persistence
            freq *= 2.0
        return total / norm  # about [-0.5, 0.5], zero-mean

    def _step(self, x, footprint, scale):
        """Smoothed unit step of x (in units where one pattern period is 1)."""
        if footprint is None:
            return (x > 0).astype(np.float64)
        width = np.maximum(footprint * scale, 1e-9)
        return np.clip(0.5 + x / (2.0 * width), 0.0, 1.0)

    def pattern(self, u, v, footprint=None):
        f = self.base_freq
        if self.kind in ("noise", "flat"):
            gain = getattr(self, "noise_gain", 1.6)
            p = 0.5 + gain * self._fractal(u, v, footprint, f, self.octaves, self.persistence)
        elif self.kind == "grating":
            p = np.zeros_like(u)
            for ang, freq, phase in self.gratings:
                arg = 2 * np.pi * freq * (np.cos(ang) * u + np.sin(ang) * v) + phase
                p += _fade(freq, footprint) * np.sin(arg)
            p = 0.5 + 0.5 * p / len(self.gratings)
        elif self.kind == "checker":
            c, s = np.cos(self.angle), np.sin(self.angle)
            x, y = (c * u - s * v) * f, (s * u + c * v) * f
            # Product of two square waves; each edge smoothed over the footprint.
            sx = self._step(np.sin(np.pi * x) / np.pi, footprint, f)
            sy = self._step(np.sin(np.pi * y) / np.pi, footprint, f)
            p = sx * sy + (1 - sx) * (1 - sy)
            p = p * _fade(f, footprint) + 0.5 * (1 - _fade(f, footprint))
        else:  # blobs: thresholded low-frequency noise with edges of random sharpness
            n = self._fractal(u, v, footprint, f, 2, 0.5)
            edge = 1.0 / self.sharpness
            if footprint is not None:
                edge = np.maximum(edge, footprint * f)
            p = 1.0 / (1.0 + np.exp(-np.clip(n / edge, -50, 50)))
        if self.detail > 0 and self.kind not in ("noise", "flat"):
            p = p + self.detail * self._fractal(u, v, footprint, 4 * f, 2, 0.5)
        p = np.clip(p, 0.0, 1.0)
        return self.albedo[0] + (self.albedo[1] - self.albedo[0]) * p
