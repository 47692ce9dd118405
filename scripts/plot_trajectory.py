#!/usr/bin/python3
"""Estimated trajectory against the ground truth, seen from above.

    scripts/plot_trajectory.py --gt gt.txt --est est.txt --format kitti|tum --output traj.png
        [--align none|scale|6dof|7dof] [--max-dt 0.02]

The estimate is aligned as `twoview eval-trajectory` does (Umeyama on the matched positions;
default 7dof). KITTI frames are matched by index (12 numbers a line, or 13 with a leading frame
index), TUM poses by timestamp (nearest within --max-dt). KITTI is drawn in the x-z plane (the
ground plane of the camera frame), TUM in the x-y plane. Needs python3-matplotlib and numpy.
"""
import argparse
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read(path, fmt):
    stamps, positions = [], []
    with open(path) as f:
        for n, text in enumerate(f, 1):
            text = text.strip()
            if not text or text.startswith("#"):
                continue
            v = [float(x) for x in text.replace(",", " ").split()]
            if fmt == "kitti":
                if len(v) not in (12, 13):
                    sys.exit(f"{path}:{n}: expected 12 or 13 numbers")
                o = len(v) - 12
                stamps.append(v[0] if o else len(stamps))
                positions.append([v[o + 3], v[o + 7], v[o + 11]])
            else:
                if len(v) != 8:
                    sys.exit(f"{path}:{n}: expected 8 numbers")
                stamps.append(v[0])
                positions.append(v[1:4])
    return np.array(stamps), np.array(positions)


def associate(gt_t, est_t, fmt, max_dt):
    pairs = []
    if fmt == "kitti":
        index = {int(t): i for i, t in enumerate(gt_t)}
        pairs = [(index[int(t)], j) for j, t in enumerate(est_t) if int(t) in index]
    else:
        for j, t in enumerate(est_t):
            i = int(np.argmin(np.abs(gt_t - t)))
            if abs(gt_t[i] - t) < max_dt:
                pairs.append((i, j))
    return pairs


def umeyama(src, dst, with_scale):
    mu_s, mu_d = src.mean(0), dst.mean(0)
    s, d = src - mu_s, dst - mu_d
    cov = d.T @ s / len(src)
    u, sig, vt = np.linalg.svd(cov)
    sign = np.eye(3)
    if np.linalg.det(u) * np.linalg.det(vt) < 0:
        sign[2, 2] = -1
    r = u @ sign @ vt
    c = np.trace(np.diag(sig) @ sign) / (s ** 2).sum() * len(src) if with_scale else 1.0
    return c, r, mu_d - c * r @ mu_s


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--gt", required=True)
    p.add_argument("--est", required=True)
    p.add_argument("--format", choices=["kitti", "tum"], default="kitti")
    p.add_argument("--align", choices=["none", "scale", "6dof", "7dof"], default="7dof")
    p.add_argument("--max-dt", type=float, default=0.02)
    p.add_argument("--output", required=True)
    args = p.parse_args()

    gt_t, gt_p = read(args.gt, args.format)
    est_t, est_p = read(args.est, args.format)
    pairs = associate(gt_t, est_t, args.format, args.max_dt)
    if len(pairs) < 3:
        sys.exit("fewer than 3 poses in common between the trajectories")
    g = gt_p[[i for i, _ in pairs]]
    e = est_p[[j for _, j in pairs]]
    if args.align == "scale":
        e = e * (g * e).sum() / (e ** 2).sum()
    elif args.align in ("6dof", "7dof"):
        c, r, t = umeyama(e, g, args.align == "7dof")
        e = (c * (r @ e.T)).T + t
    ate = float(np.sqrt(((g - e) ** 2).sum(1).mean()))
    a, b = (0, 2) if args.format == "kitti" else (0, 1)
    fig, ax = plt.subplots(figsize=(6, 6))
    ax.plot(gt_p[:, a], gt_p[:, b], "k-", lw=1.2, label="ground truth")
    ax.plot(e[:, a], e[:, b], "r-", lw=1.0, label=f"estimate ({args.align}, ATE {ate:.3f} m)")
    ax.plot(gt_p[0, a], gt_p[0, b], "ko", ms=4)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("z (m)" if args.format == "kitti" else "y (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.output, dpi=150)
    print(f"wrote {args.output} (ATE {ate:.4f} m over {len(pairs)} poses)")


if __name__ == "__main__":
    main()
