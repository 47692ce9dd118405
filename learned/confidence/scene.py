"""Ray casting of textured planes, boxes, a room and a height-field terrain (numpy, float64).

All geometry is in camera-0 coordinates (x right, y down, z forward). Every surface answers
`hit(O, D)`: the distance t along unit directions D from origins O to its first intersection
(inf where the ray misses), and `shade(X, idx)`: texture coordinates (metres) and the unit
normal at hit points X. Radiance is view-independent (Lambertian with one directional light
and an ambient term), so two cameras see the same value at the same surface point: the
renderer's flow is exact wherever the point is visible.
"""
import copy

import numpy as np

EPS = 1e-9
T_MIN = 1e-6  # ignore intersections this close to the ray origin (self-hits)


def _safe_div(a, b):
    b = np.where(np.abs(b) < 1e-300, 1e-300, b)
    return a / b


class Rectangle:
    """Finite (or, with half = inf, infinite) plane through `center` spanned by unit axes a1, a2."""

    def __init__(self, center, a1, a2, half, texture):
        self.c = np.asarray(center, float)
        self.a1 = a1 / np.linalg.norm(a1)
        a2 = a2 - self.a1 * (self.a1 @ a2)
        self.a2 = a2 / np.linalg.norm(a2)
        self.n = np.cross(self.a1, self.a2)
        if self.n @ self.c > 0:  # lit on the side that faces camera 0 (view-independent)
            self.n = -self.n
        self.half = half
        self.texture = texture

    def hit(self, O, D):
        """O: one origin (3,), D: unit directions (N, 3)."""
        proj = D @ np.stack([self.n, self.a1, self.a2], 1)  # (N, 3)
        o = O - self.c
        t = _safe_div(-(o @ self.n), proj[:, 0])
        ok = (np.abs(proj[:, 0]) > EPS) & (t > T_MIN)
        ok &= np.abs(o @ self.a1 + t * proj[:, 1]) <= self.half[0]
        ok &= np.abs(o @ self.a2 + t * proj[:, 2]) <= self.half[1]
        return np.where(ok, t, np.inf)

    def moved(self, R, t):
        """This rectangle after the rigid motion X -> R X + t (texture and lit side go along)."""
        out = copy.copy(self)
        out.c, out.a1, out.a2, out.n = R @ self.c + t, R @ self.a1, R @ self.a2, R @ self.n
        return out

    def bound(self):
        """Bounding sphere (centre, radius); radius inf for an infinite plane."""
        return self.c, float(np.hypot(*self.half))

    def shade(self, X):
        r = X - self.c
        return r @ self.a1, r @ self.a2, np.broadcast_to(self.n, X.shape)


class Box:
    """Oriented box: centre, rotation (columns = box axes in camera 0), half extents. With
    inside=True it is a room seen from within (the far wall of the slab test is hit)."""

    def __init__(self, center, rotation, half, textures, inside=False):
        self.c = np.asarray(center, float)
        self.R = np.asarray(rotation, float)
        self.e = np.asarray(half, float)
        self.textures = textures  # six, one per face (-x, +x, -y, +y, -z, +z)
        self.inside = inside
        self.texture = None

    def moved(self, R, t):
        out = copy.copy(self)
        out.c, out.R = R @ self.c + t, R @ self.R
        return out

    def bound(self):
        return self.c, (np.inf if self.inside else float(np.linalg.norm(self.e)))

    def hit(self, O, D):
        """Slab test, one axis at a time on 1-D arrays (faster than (N, 3) reductions).
        Near / far plane of axis k: (-/+ sign(d_k) e_k - o_k) / d_k."""
        o = (O - self.c) @ self.R  # O: one origin (3,)
        d = D @ self.R
        tmin = np.full(len(D), -np.inf)
        tmax = np.full(len(D), np.inf)
        with np.errstate(divide="ignore", invalid="ignore"):
            for k in range(3):
                inv = 1.0 / d[:, k]
                a = (-self.e[k] - o[k]) * inv
                b = (self.e[k] - o[k]) * inv
                np.maximum(tmin, np.minimum(a, b), out=tmin)
                np.minimum(tmax, np.maximum(a, b), out=tmax)
        if self.inside:
            return np.where((tmax > T_MIN) & (tmin <= tmax + EPS), tmax, np.inf)
        return np.where((tmin <= tmax) & (tmin > T_MIN), tmin, np.inf)

    def face(self, X):
        """Face index 0..5 of points on the surface (the axis where |local| / e is largest)."""
        q = (X - self.c) @ self.R / self.e
        axis = np.abs(q).argmax(axis=1)
        sign = np.take_along_axis(q, axis[:, None], 1)[:, 0] > 0
        return 2 * axis + sign, q * self.e

    def shade_face(self, X, face, local):
        axis = face // 2
        s = np.where(face % 2 == 1, 1.0, -1.0)
        n_local = np.zeros_like(X)
        n_local[np.arange(len(X)), axis] = -s if self.inside else s
        # The two coordinates other than the face's axis.
        other = np.array([[1, 2], [0, 2], [0, 1]])[axis]
        u = np.take_along_axis(local, other[:, :1], 1)[:, 0]
        v = np.take_along_axis(local, other[:, 1:], 1)[:, 0]
        return u, v, n_local @ self.R.T


class Terrain:
    """Height field: points X with n.X - d = h(a1.X, a2.X) are the surface, n.X - d > h is solid
    (n points away from the cameras, e.g. a floor below them). h is a sum of random sinusoids
    with a known bound on its slope, so sphere tracing with step -s / (1 + L) never crosses
    the surface."""

    def __init__(self, rng, n, a1, d, texture, amplitude, wavelength):
        self.n = n / np.linalg.norm(n)
        a1 = a1 - self.n * (self.n @ a1)
        self.a1 = a1 / np.linalg.norm(a1)
        self.a2 = np.cross(self.n, self.a1)
        self.d = d
        self.texture = texture
        k = 4
        self.amp = amplitude * rng.uniform(0.3, 1.0, k) / k
        self.freq = 2 * np.pi / (wavelength * rng.uniform(0.3, 1.5, k))
        ang = rng.uniform(0, 2 * np.pi, k)
        self.dir = np.stack([np.cos(ang), np.sin(ang)], 1)
        self.phase = rng.uniform(0, 2 * np.pi, k)
        self.lipschitz = float(np.sum(self.amp * self.freq))

    def bound(self):
        return None, np.inf

    def _args(self, p, q):
        return self.freq * (p[:, None] * self.dir[:, 0] + q[:, None] * self.dir[:, 1]) + self.phase

    def height(self, p, q):
        return np.sin(self._args(p, q)) @ self.amp

    def gradient(self, p, q):
        g = np.cos(self._args(p, q)) * (self.amp * self.freq)
        return g @ self.dir[:, 0], g @ self.dir[:, 1]

    def _signed(self, X):
        return X @ self.n - self.d - self.height(X @ self.a1, X @ self.a2)

    def hit(self, O, D, t_limit=None, iterations=400):
        """Sphere tracing inside the slab |n.X - d| <= sum|amp| that holds the surface; rays
        that leave it at `t_limit` (the nearest other hit) first are misses."""
        N = len(D)
        top = float(np.abs(self.amp).sum())
        nd = D @ self.n
        no = O @ self.n
        t_in = np.where(nd > EPS, (self.d - top - no) / np.where(nd > EPS, nd, 1), np.inf)
        if no >= self.d - top:
            t_in = np.zeros(N)
        t_out = np.where(nd > EPS, (self.d + top - no) / np.where(nd > EPS, nd, 1), np.inf)
        far = np.minimum(t_out, np.inf if t_limit is None else t_limit)
        t = np.maximum(t_in, 0.0)
        out = np.full(N, np.inf)
        # Sphere tracing to within `near` of the surface (it converges only linearly), then
        # Newton steps (quadratic). A ray where Newton does not converge (one that skims a
        # crest) goes on tracing with a tighter `near`.
        idx = np.nonzero(t < far)[0]
        Da, ta, fa = D[idx], t[idx], far[idx]
        step_scale = 1.0 / (1.0 + self.lipschitz)
        for level, near in enumerate((1e-3, 1e-5, 1e-7)):
            near *= 1.0 + self.lipschitz
            got_i, got_t = [], []
            for it in range(iterations):
                if idx.size == 0:
                    break
                s = self._signed(O + ta[:, None] * Da)
                close = s > -near
                got_i.append(idx[close])
                got_t.append(ta[close])
                ta = ta - s * step_scale
                keep = ~close & (ta < fa)
                idx, Da, ta, fa = idx[keep], Da[keep], ta[keep], fa[keep]
            if not got_i:
                break
            ci, ct = np.concatenate(got_i), np.concatenate(got_t)
            tn, conv = self._newton(O, D[ci], ct, 10 * near * step_scale)
            if level == 2:
                conv[:] = True  # within 1e-7 (1 + L) of the surface: close enough
            out[ci[conv]] = tn[conv]
            # Rays that skim a crest go on tracing from where they were, more tightly.
            idx, ta = ci[~conv], ct[~conv]
            Da, fa = D[idx], far[idx]
        return np.where(out > T_MIN, out, np.inf)

    def _newton(self, O, D, t0, max_travel):
        dn, d1, d2 = D @ self.n, D @ self.a1, D @ self.a2
        t = t0.copy()
        for _ in range(8):
            X = O + t[:, None] * D
            p, q = X @ self.a1, X @ self.a2
            s = X @ self.n - self.d - self.height(p, q)
            gp, gq = self.gradient(p, q)
            ds = dn - gp * d1 - gq * d2
            ok = np.abs(ds) > 1e-12
            t = t + np.clip(np.where(ok, -s / np.where(ok, ds, 1.0), 0.0), -max_travel, max_travel)
        s = self._signed(O + t[:, None] * D)
        return t, (np.abs(s) < 1e-11) & (t >= t0 - 1e-12) & (t - t0 <= max_travel)

    def shade(self, X):
        p, q = X @ self.a1, X @ self.a2
        gp, gq = self.gradient(p, q)
        nrm = self.n[None, :] - gp[:, None] * self.a1 - gq[:, None] * self.a2
        nrm /= np.linalg.norm(nrm, axis=1, keepdims=True)
        return p, q, -nrm  # facing the cameras


class Scene:
    """Surfaces, a light, and the radiance of a ray's first hit."""

    def __init__(self, surfaces, light_dir, ambient):
        self.surfaces = surfaces
        self.light = light_dir / np.linalg.norm(light_dir)
        self.ambient = ambient

    def moved(self, motions):
        """The scene after surfaces k move rigidly: motions = {k: (R, t)}, X -> R X + t."""
        surfaces = [s.moved(*motions[k]) if k in motions else s
                    for k, s in enumerate(self.surfaces)]
        return Scene(surfaces, self.light, self.ambient)

    def cast(self, O, D):
        """Nearest hit distance and surface index for rays from one origin O (3,) along unit
        directions D (N, 3) (inf / -1 where nothing is hit). Bounded surfaces are tested only
        on the rays that pass through their bounding sphere."""
        O = np.asarray(O, float)
        best = np.full(len(D), np.inf)
        which = np.full(len(D), -1)
        terrains = []
        for k, s in enumerate(self.surfaces):
            if isinstance(s, Terrain):
                terrains.append(k)
                continue
            c, r = s.bound()
            if np.isfinite(r):
                v = c - O
                proj = D @ v
                sel = np.nonzero((proj * proj >= v @ v - r * r) & (proj > -r))[0]
                t = s.hit(O, D[sel])
                closer = t < best[sel]
                best[sel[closer]], which[sel[closer]] = t[closer], k
            else:
                t = s.hit(O, D)
                closer = t < best
                best[closer], which[closer] = t[closer], k
        for k in terrains:  # marched last, only up to the nearest analytic hit
            t = self.surfaces[k].hit(O, D, t_limit=best)
            closer = t < best
            best[closer], which[closer] = t[closer], k
        return best, which

    def radiance(self, X, which, D=None, scale=None):
        """Radiance in [0, 1] at hit points X of surfaces `which`. With ray directions D and
        scale = metres per pixel across the ray, textures are band-limited to the footprint
        scale / |cos(incidence)|; without them the exact pattern is used."""
        out = np.zeros(len(X))
        for k, s in enumerate(self.surfaces):
            sel = np.nonzero(which == k)[0]
            if sel.size == 0:
                continue
            Xs = X[sel]
            if isinstance(s, Box):
                face, local = s.face(Xs)
                u, v, nrm = s.shade_face(Xs, face, local)
            else:
                u, v, nrm = s.shade(Xs)
            fp = None
            if D is not None:
                cos = np.abs(np.einsum("ij,ij->i", np.broadcast_to(nrm, Xs.shape), D[sel]))
                fp = scale[sel] / np.maximum(cos, 0.2)
            if isinstance(s, Box):
                alb = np.zeros(sel.size)
                for f in range(6):
                    m = face == f
                    if m.any():
                        alb[m] = s.textures[f].pattern(u[m], v[m], None if fp is None else fp[m])
            else:
                alb = s.texture.pattern(u, v, fp)
            lambert = np.clip(-(nrm @ self.light), 0.0, None)
            out[sel] = alb * (self.ambient + (1.0 - self.ambient) * lambert)
        return out
