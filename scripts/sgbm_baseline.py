#!/usr/bin/python3
"""OpenCV StereoSGBM on a rectified pair, written as a depth map of the left image up to scale
(depth = FB / disparity, FB = --focal-baseline, 1 by default), NaN where SGBM gives no
disparity; `twoview eval-depth` then scores it like any other prediction.

The settings are OpenCV's own sample (samples/python/stereo_match.py) at block size 5:
P1 = 8 * 3 * 5^2, P2 = 32 * 3 * 5^2 on the colour image, uniqueness 10 %, speckle window 100 at
range 32, left-right tolerance 1 px, MODE_SGBM; the disparity search covers the pair's known
range [--min-disp, --max-disp] (rounded outwards, length a multiple of 16 as SGBM needs).

usage: scripts/sgbm_baseline.py --left L.png --right R.png --min-disp 5 --max-disp 14 --output depth.pfm
"""
import argparse
import math
import sys

import cv2
import numpy as np


def write_pfm(path, image):
    """Grayscale PFM, little endian, rows bottom to top (the format's order)."""
    h, w = image.shape
    with open(path, "wb") as f:
        f.write(b"Pf\n%d %d\n-1\n" % (w, h))
        f.write(np.flipud(image.astype("<f4")).tobytes())


def read_pfm(path):
    """A PFM (one channel, either byte order) as float32, first row at the top."""
    with open(path, "rb") as f:
        f.readline()
        w, h = map(int, f.readline().split())
        scale = float(f.readline())
        d = np.frombuffer(f.read(), "<f4" if scale < 0 else ">f4").reshape(h, w)
    return np.flipud(d).copy()


def sgbm_disparity(left, right, min_disp, max_disp, block=5, mode=cv2.STEREO_SGBM_MODE_SGBM):
    lo = int(math.floor(min_disp))
    num = int(math.ceil((math.ceil(max_disp) + 1 - lo) / 16.0)) * 16
    channels = 1 if left.ndim == 2 else left.shape[2]
    sgbm = cv2.StereoSGBM_create(minDisparity=lo, numDisparities=num, blockSize=block,
                                 P1=8 * channels * block * block, P2=32 * channels * block * block,
                                 disp12MaxDiff=1, uniquenessRatio=10, speckleWindowSize=100,
                                 speckleRange=32, mode=mode)
    disp = sgbm.compute(left, right).astype(np.float32) / 16.0  # fixed point, 4 fractional bits
    disp[disp < lo] = np.nan  # SGBM marks unknown pixels with minDisparity - 1
    return disp


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--left", required=True)
    ap.add_argument("--right", required=True)
    ap.add_argument("--min-disp", type=float, required=True, help="smallest disparity of the scene (px)")
    ap.add_argument("--max-disp", type=float, required=True, help="largest disparity of the scene (px)")
    ap.add_argument("--focal-baseline", type=float, default=1.0, help="depth = FB / disparity")
    ap.add_argument("--block", type=int, default=5)
    ap.add_argument("--mode", default="sgbm", choices=["sgbm", "hh", "3way"])
    ap.add_argument("--output", required=True, help="depth PFM")
    a = ap.parse_args()
    left, right = cv2.imread(a.left, cv2.IMREAD_COLOR), cv2.imread(a.right, cv2.IMREAD_COLOR)
    if left is None or right is None:
        sys.exit("sgbm_baseline: cannot read %s" % (a.left if left is None else a.right))
    if left.shape != right.shape:
        sys.exit("sgbm_baseline: images differ in size")
    if not 0 <= a.min_disp <= a.max_disp:
        sys.exit("sgbm_baseline: need 0 <= --min-disp <= --max-disp")
    mode = {"sgbm": cv2.STEREO_SGBM_MODE_SGBM, "hh": cv2.STEREO_SGBM_MODE_HH,
            "3way": cv2.STEREO_SGBM_MODE_SGBM_3WAY}[a.mode]
    disp = sgbm_disparity(left, right, a.min_disp, a.max_disp, a.block, mode)
    with np.errstate(divide="ignore", invalid="ignore"):
        depth = np.where(disp > 0, a.focal_baseline / disp, np.nan).astype(np.float32)
    write_pfm(a.output, depth)
    print("sgbm: %d x %d, %.1f %% of the pixels have a disparity" % (
        depth.shape[1], depth.shape[0], 100.0 * np.isfinite(depth).mean()))


if __name__ == "__main__":
    main()
