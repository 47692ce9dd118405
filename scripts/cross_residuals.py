#!/usr/bin/python3
"""How well does each pose explain the images? A check that needs no ground truth.

Runs `twoview pose` per pair for every method, keeps each method's inlier matches, and prints
the median Sampson error (px) of every method's inliers under every pose: the ground truth's,
and each method's estimate. A pose that fits the images explains the *other* methods' inliers
(matches it was not fitted to) about as well as their own pose does; where the ground-truth
pose leaves much larger errors on every method's matches than the estimates do, the ground
truth is the less accurate of them, and pose errors against it rank methods by its error.

  /usr/bin/python3 scripts/cross_residuals.py [--sets tum,strecha,sample] \\
      [--methods "default=;sift matching=--matcher sift"] [--twoview build/bin/twoview]

Methods: NAME=ARGS pairs separated by ';', ARGS the `twoview pose` options of the method.
Sets: those of scripts/pose_pairs.py (data root $TWOVIEW_DATA or ../shared/data),
`middlebury` (the stereo pairs of scripts/measure_depth.py: f = width, the exact pose R = I,
t along x as the ground truth) and `sample`, the pair shipped in data/sample/tum_fr3. Prints one table per set; --json FILE
writes the numbers.

--components: which part of the estimate's difference from the ground truth the images ask
for. Per pair and inlier set, the pose R = R_gt Exp(w), t free, is fitted to the inliers
(robust Sampson, scipy) with w free, with each of its components (camera-0 axes x, y, z) held
at 0, and with w = 0; printed are the median Sampson errors and the free fit's w. A component
whose removal leaves the error unchanged is one the images do not constrain.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import cv2
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "scripts"))


def skew(v):
    return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def fundamental(K0, K1, R, t):
    """F of the pose cam1_from_cam0 (X1 = R X0 + t) for pixel coordinates."""
    t = np.asarray(t, float)
    return np.linalg.inv(K1).T @ skew(t / np.linalg.norm(t)) @ R @ np.linalg.inv(K0)


def sampson(F, m):
    """Sampson distance (px) of matches m (N x 4: x0, y0, x1, y1) under F."""
    x0 = np.c_[m[:, 0:2], np.ones(len(m))]
    x1 = np.c_[m[:, 2:4], np.ones(len(m))]
    Fx0, Ftx1 = x0 @ F.T, x1 @ F
    num = np.sum(x1 * Fx0, axis=1)
    return np.abs(num) / np.sqrt(Fx0[:, 0] ** 2 + Fx0[:, 1] ** 2 + Ftx1[:, 0] ** 2 + Ftx1[:, 1] ** 2)


def sample_pair():
    d = os.path.join(ROOT, "data", "sample", "tum_fr3")
    fx, fy, cx, cy = (float(v) for v in open(os.path.join(d, "intrinsics.txt")).read().split(","))
    K = np.array([[fx, 0, cx], [0, fy, cy], [0, 0, 1]])
    T = np.loadtxt(os.path.join(d, "T_0to1.txt")).reshape(4, 4)
    t = T[:3, 3]
    yield dict(id="sample", image0=cv2.imread(os.path.join(d, "rgb0.png")),
               image1=cv2.imread(os.path.join(d, "rgb1.png")), K=K, K1=K.copy(), R=T[:3, :3],
               t=t / np.linalg.norm(t))


def middlebury_pairs():
    """The Middlebury stereo pairs as `scripts/measure_depth.py` uses them: intrinsics guessed
    (f = width, principal point at the centre), the exact pose R = I, t = (-1, 0, 0)."""
    import measure_depth  # noqa: E402  (its pair list)
    import pose_pairs  # noqa: E402  (the data root)
    for name, left, right, *_ in measure_depth.MIDDLEBURY:
        d = os.path.join(pose_pairs.DATA, "middlebury_stereo", name)
        im0, im1 = cv2.imread(os.path.join(d, left)), cv2.imread(os.path.join(d, right))
        if im0 is None or im1 is None:
            sys.exit("cross_residuals: cannot read the Middlebury pair in " + d)
        h, w = im0.shape[:2]
        K = np.array([[w, 0, (w - 1) / 2.0], [0, w, (h - 1) / 2.0], [0, 0, 1]])
        yield dict(id=name, image0=im0, image1=im1, K=K, K1=K.copy(), R=np.eye(3), t=np.array([-1.0, 0, 0]))


def pairs_of(name):
    if name == "sample":
        return sample_pair()
    if name == "middlebury":
        return middlebury_pairs()
    import pose_pairs  # noqa: E402  (reads the data root only when asked)
    return pose_pairs.pairs(name)


def run_method(binary, pair, args, folder):
    """The method's pose (R, t) and inlier matches, or None when it reports no pose."""
    for k in ("image0", "image1"):
        cv2.imwrite(os.path.join(folder, k + ".png"), pair[k])
    K0, K1 = pair["K"], pair.get("K1", pair["K"])
    intr = lambda K: "%.10g,%.10g,%.10g,%.10g" % (K[0, 0], K[1, 1], K[0, 2], K[1, 2])  # noqa: E731
    out, matches = os.path.join(folder, "pose.json"), os.path.join(folder, "matches.npy")
    cmd = [binary, "pose", "--image0", os.path.join(folder, "image0.png"), "--image1",
           os.path.join(folder, "image1.png"), "--intrinsics", intr(K0), "--intrinsics1", intr(K1),
           "--save-matches", matches, "--output", out] + args
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit("cross_residuals: %s failed on %s: %s" % (" ".join(cmd), pair["id"], done.stderr.strip()))
    r = json.load(open(out))
    if r.get("status") != "ok":
        return None
    m = np.load(matches)
    return dict(R=np.array(r["cam1_from_cam0"]["R"]), t=np.array(r["cam1_from_cam0"]["t"]),
                inliers=m[m[:, 4] > 0, :4])


def components(K0, K1, R_gt, t_start, m):
    """Median Sampson error (px) of m under the best pose R_gt Exp(w), t, for w free, each of
    its components held at 0, and w = 0; and the free fit's w in degrees."""
    from scipy.optimize import least_squares
    from scipy.spatial.transform import Rotation
    t0 = np.asarray(t_start, float) / np.linalg.norm(t_start)
    e1 = np.cross(t0, [1.0, 0, 0] if abs(t0[0]) < 0.9 else [0, 1.0, 0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(t0, e1)

    def pose(p, free):
        w = np.zeros(3)
        w[free] = p[:len(free)]
        a, b = p[len(free):]
        return R_gt @ Rotation.from_rotvec(w).as_matrix(), t0 + a * e1 + b * e2

    out = {}
    for name, free in (("free", [0, 1, 2]), ("x held", [1, 2]), ("y held", [0, 2]), ("z held", [0, 1]),
                       ("gt rotation", [])):
        def residuals(p, free=free):
            return sampson(fundamental(K0, K1, *pose(p, free)), m)
        fit = least_squares(residuals, np.zeros(len(free) + 2), loss="cauchy", f_scale=0.5)
        out[name] = float(np.median(residuals(fit.x)))
        if name == "free":
            out["w_deg"] = [float(v) for v in np.degrees(fit.x[:3])]
        if name in ("free", "gt rotation"):  # angle of the fitted t to the ground truth's
            t = pose(fit.x, free)[1]
            out[name + " t_deg"] = float(np.degrees(np.arccos(np.clip(abs(t @ t0) / np.linalg.norm(t), -1, 1))))
    return out


def print_components(set_name, rows):
    names = ["free", "x held", "y held", "z held", "gt rotation"]
    print("\n%s: median Sampson error (px) of the best pose R_gt Exp(w), t with w free or a "
          "component of w held at 0\n" % set_name)
    print("| pair | inliers of | " + " | ".join(names) + " | free w (deg, x y z) | t to gt (deg): free, gt rotation |")
    print("|---|---|" + "---:|" * len(names) + "---|---:|")
    for r in rows:
        c = r["components"]
        print("| %s | %s | %s | %s | %.2f, %.2f |" % (
            r["pair"], r["matches"], " | ".join("%.3f" % c[n] for n in names),
            " ".join("%+.3f" % v for v in c["w_deg"]), c["free t_deg"], c["gt rotation t_deg"]))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sets", default="tum,strecha")
    ap.add_argument("--methods", default="default=;sift matching=--matcher sift")
    ap.add_argument("--twoview", default=os.environ.get("TWOVIEW_BINARY") or os.path.join(ROOT, "build", "bin", "twoview"))
    ap.add_argument("--json", help="write the numbers here")
    ap.add_argument("--components", action="store_true",
                    help="also fit the pose with each rotation component held at the ground truth's")
    a = ap.parse_args()
    if not os.access(a.twoview, os.X_OK):
        sys.exit("cross_residuals: no twoview program at %s (build it, or pass --twoview)" % a.twoview)
    methods = []
    for item in a.methods.split(";"):
        if "=" not in item:
            sys.exit("cross_residuals: --methods wants NAME=ARGS items separated by ';' (got '%s')" % item)
        name, args = item.split("=", 1)
        methods.append((name.strip(), args.split()))
    report = {}
    with tempfile.TemporaryDirectory() as folder:
        for set_name in a.sets.split(","):
            rows = []
            for pair in pairs_of(set_name):
                K0, K1 = pair["K"], pair.get("K1", pair["K"])
                poses = {"ground truth": fundamental(K0, K1, pair["R"], pair["t"])}
                inliers = {}
                for name, args in methods:
                    r = run_method(a.twoview, pair, args, folder)
                    if r is not None:
                        poses[name] = fundamental(K0, K1, r["R"], r["t"])
                        inliers[name] = r["inliers"]
                for source, m in inliers.items():
                    rows.append(dict(pair=pair["id"], matches=source, n=len(m),
                                     median_px={p: float(np.median(sampson(F, m))) for p, F in poses.items()}))
                    if a.components:
                        rows[-1]["components"] = components(K0, K1, pair["R"], pair["t"], m)
                print("%s %s: %s" % (set_name, pair["id"], ", ".join(
                    "%s %d inliers" % (s, len(m)) for s, m in inliers.items()) or "no pose"), file=sys.stderr)
            report[set_name] = rows
            pose_names = ["ground truth"] + [n for n, _ in methods]
            print("\n%s: median Sampson error (px) of each method's inliers under each pose\n" % set_name)
            print("| pair | inliers of | n | " + " | ".join("pose: " + p for p in pose_names) + " |")
            print("|---|---|---:|" + "---:|" * len(pose_names))
            for r in rows:
                cells = ["%.2f" % r["median_px"][p] if p in r["median_px"] else "-" for p in pose_names]
                print("| %s | %s | %d | %s |" % (r["pair"], r["matches"], r["n"], " | ".join(cells)))
            # Medians over pairs: each pose on its own inliers and on the other methods' inliers.
            print("\n| pose | median over pairs, own inliers | other methods' inliers (every method's for the ground truth) |")
            print("|---|---:|---:|")
            for p in pose_names:
                own = [r["median_px"][p] for r in rows if r["matches"] == p and p in r["median_px"]]
                other = [r["median_px"][p] for r in rows if r["matches"] != p and p in r["median_px"]]
                print("| %s | %s | %s |" % (p, "%.2f" % np.median(own) if own else "-",
                                            "%.2f" % np.median(other) if other else "-"))
            if a.components:
                print_components(set_name, rows)
    if a.json:
        with open(a.json, "w") as f:
            json.dump(report, f, indent=1)


if __name__ == "__main__":
    main()
