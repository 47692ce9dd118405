#!/usr/bin/python3
"""Calibration of the pose uncertainty on synthetic scenes: the fraction of estimates whose true
error lies inside the 68.27 % (1 sigma) and 95 % bounds of their own covariance, against the
chi-square quantiles with 3 (rotation), 2 (translation direction) and 5 (pose) degrees of
freedom. Grid: motion kinds x noise 0.25-2 px x outliers 0-50 % x 30-2000 matches, `--reps`
scenes per cell from `--seed` on (a different seed is a different set of scenes: choose on one,
confirm on another). The RANSAC threshold and the loss scale follow the noise as a user sets
them (max(1, 2 sigma) px); the rest are the defaults of twoview.estimate_relative_pose.

usage: scripts/pose_calibration.py [--kinds general,forward,sideways] [--reps 3] [--seed 0]
                                   [--uncertainty analytic] [--plot out.png] [--json out.json]
Needs the built module on PYTHONPATH (build/python); --plot needs python3-matplotlib.
"""
import argparse
import itertools
import json
import sys

import numpy as np

import twoview

# chi-square quantiles: dof -> (68.27 %, 95 %)
QUANTILES = {3: (3.5267, 7.8147), 2: (2.2958, 5.9915), 5: (5.8876, 11.0705)}
NOISES = [0.25, 0.5, 1.0, 2.0]
OUTLIERS = [0.0, 0.25, 0.5]
MATCHES = [30, 100, 300, 2000]


def log_so3(R):
    """Rotation vector of R (radians)."""
    c = np.clip((np.trace(R) - 1) / 2, -1, 1)
    angle = np.arccos(c)
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    if angle < 1e-12:
        return w / 2
    if np.pi - angle < 1e-6:  # near pi: the axis from the symmetric part
        A = (R + np.eye(3)) / 2
        axis = A[np.argmax(np.diag(A))]
        return angle * axis / np.linalg.norm(axis)
    return angle * w / (2 * np.sin(angle))


def mahalanobis(result, gt):
    """Squared Mahalanobis distances (rotation, translation, pose) of the true error, in the
    tangent coordinates of geometry/refine/pose_covariance.h."""
    u = result.uncertainty
    C = np.array(u["covariance"])
    B = np.array(u["translation_basis"])
    R = np.array(result.R)
    t = np.array(result.t).ravel()
    t /= np.linalg.norm(t)
    tg = np.array(gt.t).ravel()
    tg /= np.linalg.norm(tg)
    if tg @ t < 0:
        tg = -tg
    w = log_so3(np.array(gt.R) @ R.T)
    p = B.T @ tg
    b = np.arctan2(np.linalg.norm(p), tg @ t) * p / max(np.linalg.norm(p), 1e-300)
    e = np.r_[w, b]
    inv = np.linalg.pinv
    return (w @ inv(C[:3, :3]) @ w, b @ inv(C[3:, 3:]) @ b, e @ inv(C) @ e)


def run(kinds, reps, seed0, uncertainty):
    rows = []
    seed = seed0
    for kind, noise, outliers, n in itertools.product(kinds, NOISES, OUTLIERS, MATCHES):
        for _ in range(reps):
            seed += 1
            s = twoview.synthetic_scene(scene=kind, noise_px=noise, outlier_ratio=outliers,
                                        num_points=n, seed=seed)
            thr = max(1.0, 2 * noise)
            r = twoview.estimate_relative_pose(s["x0"], s["x1"], s["camera0"], s["camera1"],
                                               seed=seed, threshold_px=thr, loss_scale_px=thr,
                                               uncertainty=uncertainty)
            row = {"kind": kind, "noise_px": noise, "outlier_ratio": outliers, "matches": n,
                   "seed": seed, "status": r.status}
            if r.status == "ok" and r.uncertainty:
                d = mahalanobis(r, s["gt_cam1_from_cam0"])
                row.update(rotation_sq=d[0], translation_sq=d[1], pose_sq=d[2],
                           sigma_rotation_deg=r.sigma_rotation_deg,
                           sigma_translation_deg=r.sigma_translation_deg)
            rows.append(row)
    return rows


def coverage(rows):
    """(68 %, 95 %) coverage in percent for rotation, translation, pose, over the ok rows."""
    ok = [r for r in rows if "pose_sq" in r]
    out = {}
    for key, dof in (("rotation", 3), ("translation", 2), ("pose", 5)):
        d = np.array([r[key + "_sq"] for r in ok])
        out[key] = tuple(100.0 * np.mean(d <= q) if len(d) else float("nan")
                         for q in QUANTILES[dof])
    return out, len(ok)


def table(rows, by):
    lines = ["| %s | ok | rotation 68/95 | translation 68/95 | pose 68/95 |" % by,
             "|---|---:|---:|---:|---:|"]
    for value in sorted({r[by] for r in rows}, key=lambda v: (isinstance(v, str), v)):
        cov, n = coverage([r for r in rows if r[by] == value])
        lines.append("| %s | %d | %.0f / %.0f | %.0f / %.0f | %.0f / %.0f |" % (
            value, n, *cov["rotation"], *cov["translation"], *cov["pose"]))
    cov, n = coverage(rows)
    lines.append("| all | %d | %.1f / %.1f | %.1f / %.1f | %.1f / %.1f |" % (
        n, *cov["rotation"], *cov["translation"], *cov["pose"]))
    return "\n".join(lines)


def plot(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from math import erf, exp, sqrt, pi

    def chi2_cdf(x, dof):  # dof 2, 3, 5 in closed form
        if dof == 2:
            return 1 - exp(-x / 2)
        z = sqrt(x)
        g = 2 * (1 - 0.5 * (1 + erf(z / sqrt(2))))  # P(|N| > z)
        phi = sqrt(2 / pi) * exp(-x / 2)
        if dof == 3:
            return 1 - g - phi * z
        return 1 - g - phi * (z + z ** 3 / 3)  # dof 5

    ok = [r for r in rows if "pose_sq" in r]
    levels = np.linspace(0.01, 0.99, 50)
    fig, ax = plt.subplots(figsize=(4.5, 4.5))
    for key, dof in (("rotation", 3), ("translation", 2), ("pose", 5)):
        d = np.sort([r[key + "_sq"] for r in ok])
        expected = [chi2_cdf(x, dof) for x in d]
        observed = np.arange(1, len(d) + 1) / len(d)
        ax.plot(expected, observed, label="%s (%d dof)" % (key, dof))
    ax.plot(levels, levels, "k:", label="calibrated")
    ax.set_xlabel("nominal coverage (chi-square)")
    ax.set_ylabel("observed coverage")
    ax.set_title("pose uncertainty, %d synthetic estimates" % len(ok))
    ax.legend(loc="lower right")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--kinds", default="general,forward,sideways")
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--uncertainty", default="analytic")
    ap.add_argument("--plot")
    ap.add_argument("--json")
    a = ap.parse_args()
    rows = run(a.kinds.split(","), a.reps, a.seed, a.uncertainty)
    for by in ("kind", "noise_px", "outlier_ratio", "matches"):
        print(table(rows, by), end="\n\n")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(rows, f)
    if a.plot:
        plot(rows, a.plot)
    return 0


if __name__ == "__main__":
    sys.exit(main())
