"""Real pose pairs of ../shared/data for analysis scripts, read as the C++ dataset readers do.

pairs(name) yields dicts with image0, image1 (8-bit BGR, resized like --max-size), K (3x3),
R, t (cam1_from_cam0, unit t), depth0 / depth1 (metres, NaN = none) for the TUM clip.
Sets: tum (1 Hz, 9 pairs), clip10 / clip12 (TUM 30 Hz clip, gaps 10 and 12), strecha
(max size 1600), scannet (max size 640).
"""
import glob
import os

import cv2
import numpy as np

# The data root: $TWOVIEW_DATA, else ../shared/data beside the repository.
DATA = os.environ.get("TWOVIEW_DATA") or os.path.join(
    os.path.dirname(os.path.abspath(__file__)), "..", "..", "shared", "data")
TUM_K = np.array([[535.4, 0, 320.1], [0, 539.2, 247.6], [0, 0, 1]])


def quat_to_R(q):  # x, y, z, w
    x, y, z, w = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def slerp(q0, q1, a):
    q0, q1 = np.asarray(q0, float), np.asarray(q1, float)
    d = np.dot(q0, q1)
    if d < 0:
        q1, d = -q1, -d
    if d > 0.9995:
        q = q0 + a * (q1 - q0)
        return q / np.linalg.norm(q)
    th = np.arccos(d)
    return (np.sin((1 - a) * th) * q0 + np.sin(a * th) * q1) / np.sin(th)


def read_list(path):
    out = []
    for line in open(path):
        if line.startswith("#") or not line.strip():
            continue
        tok = line.split()
        out.append((float(tok[0]), tok[1]))
    return sorted(out)


def tum_pose(gt, t, max_gap=0.1):
    stamps = gt[:, 0]
    hi = np.searchsorted(stamps, t)
    if hi == 0 or hi >= len(stamps) or stamps[hi] - stamps[hi - 1] > max_gap:
        return None
    a = (t - stamps[hi - 1]) / (stamps[hi] - stamps[hi - 1])
    p = (1 - a) * gt[hi - 1, 1:4] + a * gt[hi, 1:4]
    q = slerp(gt[hi - 1, 4:8], gt[hi, 4:8], a)
    T = np.eye(4)
    T[:3, :3] = quat_to_R(q)
    T[:3, 3] = p
    return T


def _tum(folder, gap, with_depth):
    base = os.path.join(DATA, "tum_fr3_long_office_household")
    gt = np.loadtxt(os.path.join(base, "groundtruth.txt"), comments="#", delimiter=None)
    rgb = read_list(os.path.join(base, folder, "rgb.txt"))
    depth = read_list(os.path.join(base, folder, "depth.txt")) if with_depth else []
    frames = []
    for stamp, name in rgb:
        T = tum_pose(gt, stamp)
        if T is not None:
            frames.append((stamp, name, T))
    for a in range(len(frames) - gap):
        s0, n0, T0 = frames[a]
        s1, n1, T1 = frames[a + gap]
        T = np.linalg.inv(T1) @ T0
        t = T[:3, 3]
        pair = dict(id=os.path.basename(n0)[:-4] + "__" + os.path.basename(n1)[:-4],
                    image0=cv2.imread(os.path.join(base, folder, n0)),
                    image1=cv2.imread(os.path.join(base, folder, n1)), K=TUM_K.copy(), K1=TUM_K.copy(),
                    R=T[:3, :3], t=t / np.linalg.norm(t), baseline=np.linalg.norm(t))
        if with_depth:
            for k, s in ((0, s0), (1, s1)):
                d = min(depth, key=lambda e: abs(e[0] - s))
                z = cv2.imread(os.path.join(base, folder, d[1]), cv2.IMREAD_UNCHANGED).astype(np.float64) / 5000
                z[z == 0] = np.nan
                pair["depth%d" % k] = z
        yield pair


def _resize(pair, max_size):
    h, w = pair["image0"].shape[:2]
    if max(h, w) <= max_size:
        return pair
    s = max_size / max(h, w)
    size = (int(round(w * s)), int(round(h * s)))
    s = size[0] / w
    for k in ("image0", "image1"):
        pair[k] = cv2.resize(pair[k], size, interpolation=cv2.INTER_AREA)
    S = np.diag([s, s, 1.0])
    for k in ("K", "K1"):
        # Pixel centres at integers: x' = s (x + 0.5) - 0.5.
        Kn = S @ pair[k]
        Kn[0, 2] = s * (pair[k][0, 2] + 0.5) - 0.5
        Kn[1, 2] = s * (pair[k][1, 2] + 0.5) - 0.5
        pair[k] = Kn
    return pair


def _strecha(max_size=1600):
    base = os.path.join(DATA, "strecha_fountain-P11")
    cams = sorted(glob.glob(os.path.join(base, "gt_dense_cameras", "*.camera")))

    def read(path):
        v = np.array(open(path).read().split(), float)
        K = v[:9].reshape(3, 3)
        R = v[12:21].reshape(3, 3)
        C = v[21:24]
        return K, R.T, -R.T @ C

    for a in range(len(cams) - 1):
        K0, R0, t0 = read(cams[a])
        K1, R1, t1 = read(cams[a + 1])
        R = R1 @ R0.T
        t = t1 - R @ t0
        name0 = os.path.basename(cams[a])[:-len(".camera")]
        name1 = os.path.basename(cams[a + 1])[:-len(".camera")]
        pair = dict(id=name0[:-4] + "__" + name1[:-4], image0=cv2.imread(os.path.join(base, "images", name0)),
                    image1=cv2.imread(os.path.join(base, "images", name1)), K=K0, K1=K1, R=R,
                    t=t / np.linalg.norm(t), baseline=np.linalg.norm(t))
        yield _resize(pair, max_size)


def _scannet(max_size=640):
    base = os.path.join(DATA, "scannet_superglue")
    for line in open(os.path.join(base, "pairs_with_gt.txt")):
        tok = line.split()
        if len(tok) < 38:
            continue
        v = np.array(tok[4:], float)
        T = v[18:34].reshape(4, 4)
        t = T[:3, 3]
        pair = dict(id=tok[0][:-4] + "__" + tok[1][:-4], image0=cv2.imread(os.path.join(base, "images", tok[0])),
                    image1=cv2.imread(os.path.join(base, "images", tok[1])), K=v[:9].reshape(3, 3),
                    K1=v[9:18].reshape(3, 3), R=T[:3, :3], t=t / np.linalg.norm(t), baseline=np.linalg.norm(t))
        yield _resize(pair, max_size)


def pairs(name):
    if name == "tum":
        return _tum("seq_1hz", 1, False)
    if name.startswith("clip"):
        return _tum("clip_30hz_rgbd", int(name[4:]), True)
    if name == "strecha":
        return _strecha()
    if name == "scannet":
        return _scannet()
    raise ValueError("unknown set " + name)


def skew(t):
    return np.array([[0, -t[2], t[1]], [t[2], 0, -t[0]], [-t[1], t[0], 0]])


def sampson_px(pair, x0, x1):
    """Sampson distance (pixels, first-order geometric error) of pixel matches under the GT pose."""
    E = skew(pair["t"]) @ pair["R"]
    F = np.linalg.inv(pair["K1"]).T @ E @ np.linalg.inv(pair["K"])
    h0 = np.c_[x0, np.ones(len(x0))]
    h1 = np.c_[x1, np.ones(len(x1))]
    Fx0 = h0 @ F.T
    Ftx1 = h1 @ F
    num = np.sum(h1 * Fx0, axis=1)
    den = Fx0[:, 0] ** 2 + Fx0[:, 1] ** 2 + Ftx1[:, 0] ** 2 + Ftx1[:, 1] ** 2
    return np.abs(num) / np.sqrt(den)


def gt_flow(pair):
    """Ground-truth flow 0 -> 1 from depth0 and the GT pose (metric t = t * baseline); NaN
    where depth is missing."""
    z = pair["depth0"]
    h, w = z.shape
    K = pair["K"]
    xs, ys = np.meshgrid(np.arange(w, dtype=float), np.arange(h, dtype=float))
    X = np.stack([(xs - K[0, 2]) / K[0, 0] * z, (ys - K[1, 2]) / K[1, 1] * z, z], -1)
    X1 = X @ pair["R"].T + pair["t"] * pair["baseline"]
    u = K[0, 0] * X1[..., 0] / X1[..., 2] + K[0, 2] - xs
    v = K[1, 1] * X1[..., 1] / X1[..., 2] + K[1, 2] - ys
    return np.stack([u, v], -1)
