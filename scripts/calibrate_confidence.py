#!/usr/bin/python3
"""Calibration of the plane sweep's confidence: on rendered pairs (scripts/measure_depth.py's
box rooms, seeds and texture contrasts other than the measured ones) the fraction of pixels
whose match in image 1 lies within 1 px of the true match, per bin of the raw feature
(peak ratio of accepted pixels; filled pixels as one class). Prints the table that
learned/depth/sweep_confidence.cc holds, and with --check the reliability of the shipped
calibration on the Middlebury pairs (exact pose) and the TUM clip pairs (ground-truth pose).

usage: scripts/calibrate_confidence.py [--twoview build/bin/twoview] [--check]
"""
import argparse
import os
import subprocess
import sys
import tempfile

import cv2
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import measure_depth as md  # noqa: E402
import sgbm_baseline  # noqa: E402

EDGES = [0.0, 0.01, 0.02, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.8, 1.01]
SEEDS = range(100, 112)


def sweep(tv, work, key, img0, img1, intr, pose, method):
    out = {}
    for name, spec in (("filled", method), ("holes", method + ",fill=none")):
        d = os.path.join(work, "%s_%s" % (key, name))
        subprocess.run([tv, "depth", "--image0", img0, "--image1", img1, "--intrinsics", intr, "--pose", pose,
                        "--method", spec, "--output-dir", d], check=True, capture_output=True)
        out[name] = (sgbm_baseline.read_pfm(os.path.join(d, "depth.pfm")),
                     sgbm_baseline.read_pfm(os.path.join(d, "confidence.pfm")))
    return out


def match_error(depth, gt_depth, K, R, t):
    """Pixel distance in image 1 between the matches of depth and gt_depth (same units)."""
    h, w = depth.shape
    ys, xs = np.mgrid[0:h, 0:w].astype(np.float64)
    rays = np.stack([(xs - K[0, 2]) / K[0, 0], (ys - K[1, 2]) / K[1, 1], np.ones_like(xs)], -1)
    def project(z):
        X1 = (rays * z[..., None]) @ R.T + t
        return np.stack([K[0, 0] * X1[..., 0] / X1[..., 2] + K[0, 2], K[1, 1] * X1[..., 1] / X1[..., 2] + K[1, 2]], -1)
    return np.linalg.norm(project(depth) - project(gt_depth), axis=-1)


def collect(res, err, valid_gt, feats, hits):
    depth, conf = res["filled"]
    holes, raw = res["holes"]
    known = valid_gt & np.isfinite(depth) & np.isfinite(err)
    accepted = known & np.isfinite(holes)
    feats.append(np.where(accepted, raw, -1.0)[known])  # -1: filled
    hits.append((err <= 1.0)[known])
    return conf[known]


def table(feats, hits):
    f, h = np.concatenate(feats), np.concatenate(hits)
    rows = [("filled", (f < 0).sum(), h[f < 0].mean() if (f < 0).any() else float("nan"))]
    for lo, hi in zip(EDGES, EDGES[1:]):
        m = (f >= lo) & (f < hi)
        rows.append(("[%.3f, %.3f)" % (lo, hi), m.sum(), h[m].mean() if m.any() else float("nan")))
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--twoview", default=os.path.join(HERE, "..", "build", "bin", "twoview"))
    ap.add_argument("--data", default=os.path.join(HERE, "..", "..", "shared", "data"))
    ap.add_argument("--method", default="plane-sweep:conf=peak")
    ap.add_argument("--check", action="store_true", help="reliability of the shipped confidence on real pairs")
    a = ap.parse_args()
    work = tempfile.mkdtemp(prefix="calibrate_confidence_")
    feats, hits = [], []
    for seed in SEEDS:
        i0, i1, intr, R, t, depth = md.render_scene(seed, min_contrast=0.15, noise=1.0 + (seed % 4))
        p0, p1 = os.path.join(work, "%d_0.png" % seed), os.path.join(work, "%d_1.png" % seed)
        cv2.imwrite(p0, i0)
        cv2.imwrite(p1, i1)
        pose = os.path.join(work, "%d_pose.json" % seed)
        md.write_pose(pose, R, t)
        res = sweep(a.twoview, work, str(seed), p0, p1, "%g,%g,%g,%g" % intr, pose, a.method)
        K = np.array([[intr[0], 0, intr[2]], [0, intr[1], intr[3]], [0, 0, 1]])
        b = float(np.linalg.norm(t))
        err = match_error(res["filled"][0] * b, depth, K, R, t)
        collect(res, err, np.isfinite(depth), feats, hits)
    print("rendered pairs (seeds %d..%d): P(match error <= 1 px) per feature bin" % (SEEDS[0], SEEDS[-1]))
    for name, n, p in table(feats, hits):
        print("  %-16s n=%8d  %.3f" % (name, n, p))
    if a.check:
        check(a, work)


def reliability(name, conf, hit):
    print("%s: mean confidence %.3f, fraction within 1 px %.3f" % (name, conf.mean(), hit.mean()))
    for lo, hi in [(0, 0.2), (0.2, 0.4), (0.4, 0.6), (0.6, 0.8), (0.8, 1.01)]:
        m = (conf >= lo) & (conf < hi)
        if m.sum() > 100:
            print("  confidence [%.1f, %.1f): n=%7d  mean %.3f  within 1 px %.3f" % (lo, hi, m.sum(), conf[m].mean(), hit[m].mean()))


def check(a, work):
    method = a.method.replace("conf=peak", "conf=calibrated")
    confs, hitss = [], []
    for name, l, r, gtf, div, _, _ in md.MIDDLEBURY:
        d = os.path.join(a.data, "middlebury_stereo", name)
        img0 = os.path.join(d, l)
        h, w = cv2.imread(img0).shape[:2]
        intr = "%g,%g,%g,%g" % (w, w, (w - 1) / 2.0, (h - 1) / 2.0)
        pose = os.path.join(work, name + "_pose.json")
        md.write_pose(pose, np.eye(3), [-1.0, 0, 0])
        res = sweep(a.twoview, work, name, img0, os.path.join(d, r), intr, pose, method)
        g = cv2.imread(os.path.join(d, gtf), cv2.IMREAD_UNCHANGED).astype(np.float64) / div
        depth, conf = res["filled"]
        ok = (g > 0) & np.isfinite(depth)
        err = np.abs(w / depth - g)  # exact pose, f = width: disparity = f / depth at unit baseline
        confs.append(conf[ok])
        hitss.append((err <= 1.0)[ok])
    reliability("Middlebury (exact pose)", np.concatenate(confs), np.concatenate(hitss))
    # TUM clip pairs, ground-truth pose.
    root = os.path.join(a.data, "tum_fr3_long_office_household")
    clip = os.path.join(root, "clip_30hz_rgbd")
    rgb = [l.split() for l in open(os.path.join(clip, "rgb.txt")) if not l.startswith("#")]
    dep = [l.split() for l in open(os.path.join(clip, "depth.txt")) if not l.startswith("#")]
    gt = []
    for line in open(os.path.join(root, "groundtruth.txt")):
        if not line.startswith("#") and line.strip():
            v = [float(x) for x in line.split()]
            gt.append((v[0], v[1:4], v[4:8]))
    K = np.array([[535.4, 0, 320.1], [0, 539.2, 247.6], [0, 0, 1]])
    confs, hitss = [], []
    for i, j in md.TUM_PAIRS:
        R, t = md.tum_relative_pose(gt, float(rgb[i][0]), float(rgb[j][0]))
        pose = os.path.join(work, "tum_%d_%d_pose.json" % (i, j))
        md.write_pose(pose, R, t)
        res = sweep(a.twoview, work, "tum_%d_%d" % (i, j), os.path.join(clip, rgb[i][1]), os.path.join(clip, rgb[j][1]),
                    "535.4,539.2,320.1,247.6", pose, method)
        g = cv2.imread(os.path.join(clip, dep[i][1]), cv2.IMREAD_UNCHANGED).astype(np.float64) / 5000.0
        depth, conf = res["filled"]
        b = float(np.linalg.norm(t))
        ok = (g > 0) & np.isfinite(depth)
        err = match_error(depth * b, np.where(g > 0, g, 1.0), K, R, t)
        confs.append(conf[ok])
        hitss.append((err <= 1.0)[ok])
    reliability("TUM clip (ground-truth pose)", np.concatenate(confs), np.concatenate(hitss))


if __name__ == "__main__":
    main()
