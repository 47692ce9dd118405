#!/usr/bin/python3
"""Builds data/sample/tum_fr3 from the TUM RGB-D fr3/long_office_household frames in
../shared/data (two 1 Hz frames): copies the images and writes the intrinsics and the
ground-truth relative pose T_0to1 (X1 = R X0 + t), interpolating the 100 Hz mocap poses
(linear position, slerp rotation) at the image timestamps."""
import shutil
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from pose_pairs import tum_pose  # noqa: E402

SRC = Path(sys.argv[1] if len(sys.argv) > 1 else "../shared/data/tum_fr3_long_office_household")
DST = Path("data/sample/tum_fr3")
FRAMES = ["1341847981.726650", "1341847982.730674"]


def pose_at(gt, t):
    T = tum_pose(gt, t)  # camera-to-world, interpolated as the dataset reader does
    assert T is not None, f"no ground truth around {t}"
    return T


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
