#!/usr/bin/python3
"""The mask study on one pair with a flow given as numpy arrays, as a learned network would
produce it: which matches of a dense flow should the five-point estimator see?

    PYTHONPATH=build/python /usr/bin/python3 examples/mask_study_numpy_flow.py [PAIR_DIR]

PAIR_DIR holds rgb0.png, rgb1.png, intrinsics.txt (fx,fy,cx,cy) and T_0to1.txt (ground truth);
the default is the shipped TUM pair data/sample/tum_fr3. The flow here comes from OpenCV's DIS
(cv2) to stand in for your network: replace `network_flow` with your model's forward pass
(an H x W x 2 float32 array, pixel (x, y) of image 0 moving to (x + u, y + v)).
"""
import pathlib
import sys

import cv2
import numpy as np

import twoview

MASKS = ["none+random:k=2000", "grid:stride=8", "sift", "sift+fb", "dog+fb", "grid:stride=8+fb"]


def network_flow(image0, image1):
    """Stand-in for a learned flow network: forward and backward flow as numpy arrays."""
    dis = cv2.DISOpticalFlow_create(cv2.DISOPTICAL_FLOW_PRESET_MEDIUM)
    g0, g1 = cv2.cvtColor(image0, cv2.COLOR_BGR2GRAY), cv2.cvtColor(image1, cv2.COLOR_BGR2GRAY)
    return dis.calc(g0, g1, None), dis.calc(g1, g0, None)


def main(pair_dir):
    image0 = cv2.imread(str(pair_dir / "rgb0.png"))
    image1 = cv2.imread(str(pair_dir / "rgb1.png"))
    camera = twoview.Camera.from_string((pair_dir / "intrinsics.txt").read_text().strip())
    gt = twoview.Pose.read(pair_dir / "T_0to1.txt")
    forward, backward = network_flow(image0, image1)
    print(f"flow {forward.shape} {forward.dtype}; ground truth rotation {gt.rotation_deg:.3f} deg")
    print(f"{'mask':<24} {'kept after each component':<34} {'inliers':>8} {'R err':>7} {'t err':>7}")
    rows = []
    for mask in MASKS:
        m = twoview.apply_mask(image0, image1, forward, mask, backward=backward, seed=0)
        score = m.score if len(m.score) else None
        r = twoview.estimate_relative_pose(m.x0, m.x1, camera, camera, match_confidence=score, seed=0)
        e = twoview.pose_errors(gt, r)
        kept = ", ".join(f"{name} {n}" for name, n in m.kept_after)
        print(f"{mask:<24} {kept:<34} {r.num_inliers:>8} {e.rotation_deg:>7.3f} {e.translation_deg:>7.2f}")
        rows.append((mask, r.status, e.rotation_deg, e.translation_deg))
    return rows


if __name__ == "__main__":
    root = pathlib.Path(__file__).resolve().parents[1]
    rows = main(pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else root / "data" / "sample" / "tum_fr3")
    sys.exit(0 if all(status == "ok" for _, status, _, _ in rows) else 1)
