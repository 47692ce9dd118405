#!/usr/bin/python3
"""Builds data/sample/tum_fr3 from the TUM RGB-D fr3/long_office_household frames in
../shared/data (two 1 Hz frames): copies the images and writes the intrinsics and the
ground-truth relative pose T_0to1 (X1 = R X0 + t), interpolating the 100 Hz mocap poses
(linear position, slerp rotation) at the image timestamps."""
import shutil
import sys
from pathlib import Path

import numpy as np

SRC = Path(sys.argv[1] if len(sys.argv) > 1 else "../shared/data/tum_fr3_long_office_household")
DST = Path("data/sample/tum_fr3")
FRAMES = ["1341847981.726650", "1341847982.730674"]


def quat_to_R(q):  # q = (qx, qy, qz, qw)
    x, y, z, w = q / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def slerp(q0, q1, a):
    d = np.dot(q0, q1)
    if d < 0:
        q1, d = -q1, -d
    if d > 0.9995:
        q = q0 + a * (q1 - q0)
        return q / np.linalg.norm(q)
    th = np.arccos(d)
    return (np.sin((1 - a) * th) * q0 + np.sin(a * th) * q1) / np.sin(th)


def pose_at(gt, t):
    i = np.searchsorted(gt[:, 0], t)
    assert 0 < i < len(gt), f"no ground truth around {t}"
    a = (t - gt[i - 1, 0]) / (gt[i, 0] - gt[i - 1, 0])
    p = (1 - a) * gt[i - 1, 1:4] + a * gt[i, 1:4]
    q = slerp(gt[i - 1, 4:8], gt[i, 4:8], a)
    T = np.eye(4)
    T[:3, :3] = quat_to_R(q)
    T[:3, 3] = p
    return T  # camera-to-world


gt = np.loadtxt(SRC / "groundtruth.txt", comments="#")
T_w0, T_w1 = (pose_at(gt, float(f)) for f in FRAMES)
T_0to1 = np.linalg.inv(T_w1) @ T_w0
DST.mkdir(parents=True, exist_ok=True)
for k, f in enumerate(FRAMES):
    shutil.copyfile(SRC / "seq_1hz" / "rgb" / f"{f}.png", DST / f"rgb{k}.png")
(DST / "intrinsics.txt").write_text("535.4,539.2,320.1,247.6\n")
(DST / "T_0to1.txt").write_text("\n".join(" ".join(f"{v:.9f}" for v in row) for row in T_0to1) + "\n")
R = T_0to1[:3, :3]
ang = np.degrees(np.arccos(np.clip((np.trace(R) - 1) / 2, -1, 1)))
print(f"|t| = {np.linalg.norm(T_0to1[:3, 3]):.4f} m, rotation {ang:.3f} deg")
