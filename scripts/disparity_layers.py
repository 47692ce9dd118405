#!/usr/bin/python3
"""Disparity errors in pixels, per ground-truth depth layer, on the Middlebury pairs.

Reads what `scripts/measure_depth.py --sets middlebury --mb-pose exact --work DIR` left in
DIR (the depth maps of each method with the exact pose, and OpenCV SGBM's), turns each depth
back into a disparity in pixels (f * |t| / depth: the exact pose has |t| = 1, f from the
run's result.json) and prints, for every ground-truth disparity value that covers at least
2000 pixels, the median signed error of each method and the share of pixels within 0.25 px.
No scaling is involved, so this separates a method's disparity errors from what the median
scaling of Abs Rel does with them (tsukuba's ground truth is integer disparities in large
fronto-parallel layers).

  /usr/bin/python3 scripts/measure_depth.py --sets middlebury --mb-pose exact --work DIR
  /usr/bin/python3 scripts/disparity_layers.py --work DIR [--data ../shared/data]
"""
import argparse
import glob
import json
import os
import sys

import cv2
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import measure_depth  # noqa: E402  (the pair list)
import sgbm_baseline  # noqa: E402  (read_pfm)


def layers(gt, disparities, min_pixels=2000):
    """Rows (layer, pixels, {method: (median error px, share within 0.25 px)})."""
    valid = gt > 0
    step = 0.5 if np.any(np.abs(gt[valid] - np.round(gt[valid])) > 0.01) else 1.0
    key = np.round(gt / step) * step
    rows = []
    for value in np.unique(key[valid]):
        sel = valid & (key == value)
        if sel.sum() < min_pixels:
            continue
        cells = {}
        for name, d in disparities.items():
            e = d[sel] - gt[sel]
            e = e[np.isfinite(e)]
            cells[name] = (float(np.median(e)), float(np.mean(np.abs(e) < 0.25))) if len(e) else (np.nan, 0.0)
        rows.append((float(value), int(sel.sum()), cells))
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--work", required=True, help="the --work folder of a measure_depth.py run")
    ap.add_argument("--data", default=os.path.join(HERE, "..", "..", "shared", "data"))
    a = ap.parse_args()
    found = False
    for name, _, _, gtf, div, _, _ in measure_depth.MIDDLEBURY:
        gt_path = os.path.join(a.data, "middlebury_stereo", name, gtf)
        gt = cv2.imread(gt_path, cv2.IMREAD_UNCHANGED)
        if gt is None:
            sys.exit("disparity_layers: cannot read the ground truth " + gt_path)
        gt = gt.astype(np.float64) / div
        disparities, scales = {}, {}
        valid = gt > 0
        for folder in sorted(glob.glob(os.path.join(a.work, name + "_exact_*"))):
            result = json.load(open(os.path.join(folder, "result.json")))
            f = result["intrinsics"]["camera0"][0]
            baseline = float(np.linalg.norm(result["cam1_from_cam0"]["t"]))
            depth = sgbm_baseline.read_pfm(os.path.join(folder, "depth.pfm")).astype(np.float64)
            with np.errstate(divide="ignore", invalid="ignore"):
                disparities[result["method"]["spec"]] = f * baseline / depth
                # Abs Rel's median scaling (ground-truth depth = 1 / disparity) against the
                # exact scale 1 / (f |t|): where they differ, every pixel's depth is off by it.
                known = valid & np.isfinite(depth) & (depth > 0)
                scales[result["method"]["spec"]] = np.median(1 / gt[known]) / np.median(depth[known]) * f * baseline
        sgbm = os.path.join(a.work, name + "_sgbm.pfm")
        if os.path.exists(sgbm):
            with np.errstate(divide="ignore", invalid="ignore"):
                disparities["sgbm"] = 1.0 / sgbm_baseline.read_pfm(sgbm).astype(np.float64)  # 1 / disparity
        if not disparities:
            continue
        found = True
        names = list(disparities)
        print("\n%s: median disparity error (px) per ground-truth layer; share within 0.25 px\n" % name)
        print("| layer (px) | pixels | " + " | ".join(names) + " |")
        print("|---:|---:|" + "---:|" * len(names))
        for value, n, cells in layers(gt, disparities):
            print("| %.1f | %d | %s |" % (value, n, " | ".join("%+.3f (%.2f)" % cells[m] for m in names)))
        for m, ratio in scales.items():
            print("\n%s: Abs Rel's median scale is %.4f x the exact one" % (m, ratio))
    if not found:
        sys.exit("disparity_layers: no exact-pose depth maps in " + a.work +
                 " (run scripts/measure_depth.py --sets middlebury --mb-pose exact --work DIR first)")


if __name__ == "__main__":
    main()
