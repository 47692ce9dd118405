"""Real flow ground truth for the evaluation (never for training): Middlebury flow pairs and
TUM RGB-D clip pairs, whose flow follows from the depth of image 0 and the motion-capture
poses (formats: ../shared/data/README.md).

Each reader yields dicts: name, image0, image1 (8-bit gray as OpenCV's BGR2GRAY gives),
gt (H x W x 2 float32 flow 0 -> 1), known (bool H x W, where the ground truth exists).
"""
import os

import cv2
import numpy as np
from scipy.spatial.transform import Rotation, Slerp

# TUM's published fr3 calibration (fr3 images are already undistorted).
TUM_FR3_K = np.array([[535.4, 0, 320.1], [0, 539.2, 247.6], [0, 0, 1.0]])
TUM_DEPTH_SCALE = 5000.0  # 16-bit value / 5000 = metres
TUM_CLIP_GAPS = (4, 8)    # frame gaps of the clip pairs (30 Hz: 1-2 mm per frame)


def read_flo(path):
    with open(path, "rb") as f:
        magic = np.fromfile(f, np.float32, 1)
        if magic.size != 1 or abs(magic[0] - 202021.25) > 1e-3:
            raise ValueError(f"{path}: not a Middlebury .flo file")
        w, h = np.fromfile(f, np.int32, 2)
        data = np.fromfile(f, np.float32, 2 * w * h)
    if data.size != 2 * w * h:
        raise ValueError(f"{path}: truncated")
    return data.reshape(h, w, 2)


def gray(path):
    img = cv2.imread(path, cv2.IMREAD_COLOR)
    if img is None:
        raise ValueError(f"{path}: cannot be read")
    return cv2.cvtColor(img, cv2.COLOR_BGR2GRAY)


def middlebury_flow(root):
    for name in sorted(os.listdir(root)):
        d = os.path.join(root, name)
        if not os.path.isfile(os.path.join(d, "flow10.flo")):
            continue
        gt = read_flo(os.path.join(d, "flow10.flo"))
        known = (np.abs(gt) < 1e9).all(axis=2)
        yield {"name": name, "image0": gray(os.path.join(d, "frame10.png")),
               "image1": gray(os.path.join(d, "frame11.png")),
               "gt": np.where(known[..., None], gt, 0).astype(np.float32), "known": known}


def _stamped(path):
    out = []
    for line in open(path):
        if line.startswith("#") or not line.strip():
            continue
        parts = line.split()
        out.append((float(parts[0]), parts[1:]))
    return out


class Trajectory:
    """TUM ground truth (camera-to-world), interpolated: linear position, slerp rotation,
    between samples at most `max_gap` s apart."""

    def __init__(self, path, max_gap=0.05):
        rows = [(t, [float(v) for v in vals]) for t, vals in _stamped(path)]
        self.t = np.array([r[0] for r in rows])
        self.p = np.array([r[1][:3] for r in rows])
        self.slerp = Slerp(self.t, Rotation.from_quat([r[1][3:7] for r in rows]))
        self.max_gap = max_gap

    def pose(self, stamp):
        i = np.searchsorted(self.t, stamp)
        if i == 0 or i >= len(self.t) or self.t[i] - self.t[i - 1] > self.max_gap:
            return None
        a = (stamp - self.t[i - 1]) / (self.t[i] - self.t[i - 1])
        T = np.eye(4)
        T[:3, :3] = self.slerp([stamp]).as_matrix()[0]
        T[:3, 3] = (1 - a) * self.p[i - 1] + a * self.p[i]
        return T


def flow_from_depth(depth, K, T_1_from_0):
    """Flow of image 0 given its depth (m, 0 = unknown) and the motion to camera 1."""
    h, w = depth.shape
    ys, xs = np.mgrid[0:h, 0:w].astype(np.float64)
    rays = np.stack([xs, ys, np.ones_like(xs)], -1) @ np.linalg.inv(K).T
    X0 = rays * depth[..., None]
    X1 = X0 @ T_1_from_0[:3, :3].T + T_1_from_0[:3, 3]
    uvw = X1 @ K.T
    known = (depth > 0) & (uvw[..., 2] > 1e-6)
    x1 = uvw[..., :2] / np.where(known, uvw[..., 2], 1.0)[..., None]
    flow = x1 - np.stack([xs, ys], -1)
    return np.where(known[..., None], flow, 0).astype(np.float32), known


def tum_clip(clip_dir, groundtruth=None, gaps=TUM_CLIP_GAPS, max_dt=0.02):
    """Pairs (i, i + gap) of the clip's frames that have a pose and a depth map."""
    groundtruth = groundtruth or os.path.join(os.path.dirname(clip_dir.rstrip("/")),
                                              "groundtruth.txt")
    traj = Trajectory(groundtruth)
    rgb = _stamped(os.path.join(clip_dir, "rgb.txt"))
    depth = _stamped(os.path.join(clip_dir, "depth.txt"))
    dstamps = np.array([d[0] for d in depth])
    frames = []
    for stamp, (name,) in rgb:
        T = traj.pose(stamp)
        k = int(np.argmin(np.abs(dstamps - stamp)))
        if T is None or abs(dstamps[k] - stamp) > max_dt:
            continue
        frames.append((stamp, os.path.join(clip_dir, name), os.path.join(clip_dir, depth[k][1][0]), T))
    for gap in gaps:
        for i in range(len(frames) - gap):
            s0, im0, d0, T0 = frames[i]
            s1, im1, _, T1 = frames[i + gap]
            z = cv2.imread(d0, cv2.IMREAD_UNCHANGED).astype(np.float64) / TUM_DEPTH_SCALE
            gt, known = flow_from_depth(z, TUM_FR3_K, np.linalg.inv(T1) @ T0)
            yield {"name": f"{s0:.6f}__{s1:.6f}", "gap": gap, "image0": gray(im0),
                   "image1": gray(im1), "gt": gt, "known": known}


# Middlebury stereo scenes used only to check design choices (never for training, and not an
# evaluation set of the confidence): Venus is left out because the Middlebury flow set has a
# Venus pair too. (folder, left, right, disparity, divisor)
STEREO_SCENES = (("tsukuba", "im3.png", "im4.png", "disp3.pgm", 16.0),
                 ("teddy", "im2.png", "im6.png", "disp2.png", 4.0))


def middlebury_stereo(root):
    """Rectified pairs as flow: left -> right is (-d, 0); known where the disparity is."""
    for name, left, right, disp, div in STEREO_SCENES:
        d = os.path.join(root, name)
        if not os.path.isdir(d):
            continue
        disp_img = cv2.imread(os.path.join(d, disp), cv2.IMREAD_UNCHANGED).astype(np.float32)
        if disp_img.ndim == 3:
            disp_img = disp_img[..., 0]
        known = disp_img > 0
        gt = np.stack([-disp_img / div, np.zeros_like(disp_img)], -1)
        yield {"name": name, "image0": gray(os.path.join(d, left)),
               "image1": gray(os.path.join(d, right)), "gt": gt.astype(np.float32),
               "known": known}
