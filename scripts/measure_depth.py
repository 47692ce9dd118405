#!/usr/bin/python3
"""Dense depth measurement: depth methods vs OpenCV SGBM on the Middlebury stereo pairs
(pose estimated by `twoview pose` and the exact pose R = I, t along x), on TUM fr3 clip pairs
(ground-truth pose, or estimated), and on rendered pairs with occlusions and a known pose.

Every valid ground-truth pixel is scored (`twoview eval-depth`'s default: a pixel the method
leaves empty scores as the median prediction); the valid-pixels-only Abs Rel and the
coverage are printed beside it. Scale: median (Middlebury, rendered; TUM with --tum-scale
median) or the ground-truth baseline |t_gt| (TUM, --tum-scale gt, the paper's protocol).

usage: scripts/measure_depth.py [--twoview build/bin/twoview] [--data ../shared/data]
         [--methods "plane-sweep;triangulate"] [--sets middlebury,tum,rendered] [--json FILE]
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

import cv2
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import sgbm_baseline  # noqa: E402

# name, left, right, GT, disparity divisor, disparity range (data README)
MIDDLEBURY = [("tsukuba", "im3.png", "im4.png", "disp3.pgm", 16, 5, 14),
              ("venus", "im2.png", "im6.png", "disp2.pgm", 8, 3, 19.75),
              ("teddy", "im2.png", "im6.png", "disp2.png", 4, 12.5, 52.75)]
TUM_PAIRS = [(3, 15), (4, 15), (3, 14), (5, 15), (3, 12)]
TUM_INTRINSICS = (535.4, 539.2, 320.1, 247.6)


def quat_to_R(q):  # (qx, qy, qz, qw)
    x, y, z, w = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def slerp(q0, q1, a):
    q0, q1 = np.asarray(q0), np.asarray(q1)
    d = float(q0 @ q1)
    if d < 0:
        q1, d = -q1, -d
    if d > 0.9995:
        q = q0 + a * (q1 - q0)
    else:
        th = math.acos(d)
        q = (math.sin((1 - a) * th) * q0 + math.sin(a * th) * q1) / math.sin(th)
    return q / np.linalg.norm(q)


def tum_relative_pose(gt, ta, tb):
    """T_0to1 = inv(T_w_b) T_w_a from the mocap track (linear position, slerp)."""
    def at(t):
        for (t0, p0, q0), (t1, p1, q1) in zip(gt, gt[1:]):
            if t0 <= t <= t1:
                a = (t - t0) / (t1 - t0)
                return quat_to_R(slerp(q0, q1, a)), np.asarray(p0) + a * (np.asarray(p1) - np.asarray(p0))
        raise ValueError("no ground truth at %f" % t)
    Ra, ca = at(ta)
    Rb, cb = at(tb)
    return Rb.T @ Ra, Rb.T @ (ca - cb)


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        last = (r.stderr.strip().splitlines() or [""])[-1]
        what = "degenerate geometry" if r.returncode == 3 else "failed"
        raise RuntimeError("%s %s (exit %d): %s" % (os.path.basename(cmd[0]) + " " + cmd[1], what, r.returncode, last[-160:]))
    return r.stdout


def write_pose(path, R, t):
    json.dump({"status": "ok", "cam1_from_cam0": {"R": np.asarray(R).tolist(), "t": np.asarray(t).tolist()}},
              open(path, "w"))


def evaluate(tv, pred, gt, gt_args, scale, fb):
    j = json.loads(run([tv, "eval-depth", "--pred", pred, "--gt", gt, "--scale", scale,
                        "--focal-baseline", str(fb)] + gt_args))
    return {"abs_rel": j["abs_rel"], "abs_rel_valid": j["valid_only"]["abs_rel"], "coverage": j["coverage"],
            "a1": j["a1"], "bad_1": j.get("bad_1"), "d1_all": j.get("d1_all")}


def depth_job(a, key, img0, img1, intr, pose, gt, gt_args, scale, fb, method):
    out = os.path.join(a.work, key)
    cmd = [a.twoview, "depth", "--image0", img0, "--image1", img1, "--intrinsics", intr, "--method", method,
           "--output-dir", out, "--pose", pose] + a.depth_args
    run(cmd)
    res = json.load(open(os.path.join(out, "result.json")))
    m = evaluate(a.twoview, os.path.join(out, "depth.pfm"), gt, gt_args, scale, fb)
    m["time_ms"] = res["timings_ms"].get("depth")
    return m


def estimated_pose(a, key, img0, img1, intr):
    path = os.path.join(a.work, key + "_pose_est.json")
    if not os.path.exists(path):
        run([a.twoview, "pose", "--image0", img0, "--image1", img1, "--intrinsics", intr, "--output", path])
    if json.load(open(path)).get("status") != "ok":
        raise RuntimeError("pose estimation: " + json.load(open(path)).get("status", "?"))
    return path


def middlebury(a, rows):
    mb = os.path.join(a.data, "middlebury_stereo")
    for name, l, r, gtf, div, dlo, dhi in MIDDLEBURY:
        d = os.path.join(mb, name)
        img0, img1, gt = os.path.join(d, l), os.path.join(d, r), os.path.join(d, gtf)
        h, w = cv2.imread(img0).shape[:2]
        f = a.focal_factor * w
        intr = "%g,%g,%g,%g" % (f, f, (w - 1) / 2.0, (h - 1) / 2.0)
        gt_args = ["--gt-format", "middlebury-disparity", "--gt-scale", str(div)]
        pair = "middlebury/" + name
        sgbm = os.path.join(a.work, name + "_sgbm.pfm")
        disp = sgbm_baseline.sgbm_disparity(cv2.imread(img0), cv2.imread(img1), dlo, dhi)
        with np.errstate(divide="ignore", invalid="ignore"):
            sgbm_baseline.write_pfm(sgbm, np.where(disp > 0, 1.0 / disp, np.nan).astype(np.float32))
        rows.append((pair, "sgbm (rectified, known range)", evaluate(a.twoview, sgbm, gt, gt_args, "median", 1.0)))
        exact = os.path.join(a.work, name + "_pose_exact.json")
        write_pose(exact, np.eye(3), [-1.0, 0, 0])  # camera 1 to the right: X1 = X0 - (B, 0, 0)
        poses = []
        if "estimated" in a.mb_pose:
            try:
                poses.append(("estimated", estimated_pose(a, name, img0, img1, intr)))
            except RuntimeError as e:
                rows.append((pair, "pose", {"error": str(e)}))
        if "exact" in a.mb_pose:
            poses.append(("exact", exact))
        for pname, pose in poses:
            for i, m in enumerate(a.methods):
                label = "%s (%s pose)" % (m, pname)
                try:
                    rows.append((pair, label, depth_job(a, "%s_%s_%d" % (name, pname, i), img0, img1, intr, pose,
                                                        gt, gt_args, "median", 1.0, m)))
                except RuntimeError as e:
                    rows.append((pair, label, {"error": str(e)}))


def tum(a, rows):
    root = os.path.join(a.data, "tum_fr3_long_office_household")
    clip = os.path.join(root, "clip_30hz_rgbd")
    rgb = [l.split() for l in open(os.path.join(clip, "rgb.txt")) if not l.startswith("#")]
    dep = [l.split() for l in open(os.path.join(clip, "depth.txt")) if not l.startswith("#")]
    gt = []
    for line in open(os.path.join(root, "groundtruth.txt")):
        if line.startswith("#") or not line.strip():
            continue
        v = [float(x) for x in line.split()]
        gt.append((v[0], v[1:4], v[4:8]))
    intr = "%g,%g,%g,%g" % TUM_INTRINSICS
    for i, j in TUM_PAIRS:
        R, t = tum_relative_pose(gt, float(rgb[i][0]), float(rgb[j][0]))
        baseline = float(np.linalg.norm(t))
        img0, img1 = os.path.join(clip, rgb[i][1]), os.path.join(clip, rgb[j][1])
        pair = "tum %d->%d (%.1f cm)" % (i, j, 100 * baseline)
        poses = []
        if "gt" in a.tum_pose:
            p = os.path.join(a.work, "tum_%d_%d_pose_gt.json" % (i, j))
            write_pose(p, R, t)
            poses.append(("gt", p))
        if "estimated" in a.tum_pose:
            try:
                poses.append(("estimated", estimated_pose(a, "tum_%d_%d" % (i, j), img0, img1, intr)))
            except RuntimeError as e:
                rows.append((pair, "pose", {"error": str(e)}))
        scale = "gt:%.9g" % baseline if a.tum_scale == "gt" else "median"
        for pname, pose in poses:
            for k, m in enumerate(a.methods):
                label = "%s (%s pose)" % (m, pname)
                try:
                    rows.append((pair, label, depth_job(a, "tum_%d_%d_%s_%d" % (i, j, pname, k), img0, img1, intr,
                                                        pose, os.path.join(clip, dep[i][1]), ["--gt-format", "tum-png"],
                                                        scale, TUM_INTRINSICS[0] * baseline, m)))
                except RuntimeError as e:
                    rows.append((pair, label, {"error": str(e)}))


def render_scene(seed, w=480, h=360, f=420.0, min_contrast=1.0, noise=2.0):
    """Two views of a textured box room: a slanted back wall, a floor and two boxes in front
    (occlusions on both sides), camera 1 moved sideways and a little forward with a small
    rotation. Each plane's texture contrast is drawn from [min_contrast, 1]; Gaussian noise
    of `noise` gray levels. Returns images, intrinsics, pose (X1 = R X0 + t) and the depth
    of image 0."""
    rng = np.random.default_rng(seed)
    # Planes n^T X = d in camera-0 coordinates with a texture frame (origin, e1, e2).
    planes = [(np.array([0.15, 0.0, -1.0]), -9.0), (np.array([0.0, -1.0, -0.05]), -1.6)]
    for _ in range(2):  # box fronts: small fronto-parallel-ish rectangles
        z = rng.uniform(3.5, 6.0)
        planes.append((np.array([rng.uniform(-0.2, 0.2), 0.0, -1.0]), -z))
    boxes = [None, None] + [(rng.uniform(-1.6, 0.6), rng.uniform(0.7, 1.3), rng.uniform(-1.0, 0.2), rng.uniform(0.6, 1.1))
                            for _ in range(2)]
    tex = []
    for _ in planes:  # multi-scale noise texture per plane
        acc = np.zeros((512, 512), np.float32)
        for cells in (8, 32, 128):
            c = rng.uniform(0, 1, (cells + 2, cells + 2)).astype(np.float32)
            acc += cv2.resize(c, (512, 512), interpolation=cv2.INTER_CUBIC)
        c = rng.uniform(min_contrast, 1.0)
        tex.append(cv2.normalize(acc, None, 128 - 108 * c, 128 + 107 * c, cv2.NORM_MINMAX))
    ang = np.deg2rad(1.5)
    axis = np.array([0.1, 1.0, 0.05]) / np.linalg.norm([0.1, 1.0, 0.05])
    R, _ = cv2.Rodrigues(axis * ang)
    t = np.array([-0.35, 0.03, 0.08])
    K = np.array([[f, 0, (w - 1) / 2.0], [0, f, (h - 1) / 2.0], [0, 0, 1]])

    def render(Rc, tc):  # camera sees X0 = Rc^T (lambda ray - tc)
        ys, xs = np.mgrid[0:h, 0:w].astype(np.float64)
        rays = np.stack([(xs - K[0, 2]) / f, (ys - K[1, 2]) / f, np.ones_like(xs)], -1) @ Rc  # Rc^T ray
        c = -Rc.T @ tc
        best = np.full((h, w), np.inf)
        img = np.zeros((h, w), np.float32)
        z0 = np.full((h, w), np.nan)
        for k, ((n, d), box) in enumerate(zip(planes, boxes)):
            den = rays @ n
            lam = (d - n @ c) / np.where(np.abs(den) < 1e-9, np.nan, den)
            X = c + lam[..., None] * rays
            ok = np.isfinite(lam) & (lam > 0)
            if box is not None:
                x0, wx, y0, wy = box
                ok &= (X[..., 0] > x0) & (X[..., 0] < x0 + wx) & (X[..., 1] > y0) & (X[..., 1] < y0 + wy)
            ok &= lam < best
            e1 = np.cross(n, [0, 1, 0]) if abs(n[1]) < 0.9 else np.cross(n, [1, 0, 0])
            e1 /= np.linalg.norm(e1)
            e2 = np.cross(n / np.linalg.norm(n), e1)
            u = (X @ e1 * 60.0) % 511
            v = (X @ e2 * 60.0) % 511
            val = cv2.remap(tex[k], u.astype(np.float32), v.astype(np.float32), cv2.INTER_LINEAR)
            best = np.where(ok, lam, best)
            img = np.where(ok, val, img)
            z0 = np.where(ok, X[..., 2], z0)
        return img, z0

    i0, depth = render(np.eye(3), np.zeros(3))
    i1, _ = render(R, t)
    noisy = lambda im: np.clip(im + rng.normal(0, noise, im.shape), 0, 255).astype(np.uint8)
    return noisy(i0), noisy(i1), (f, f, (w - 1) / 2.0, (h - 1) / 2.0), R, t, depth.astype(np.float32)


def rendered(a, rows):
    for seed in (1, 2):
        i0, i1, intr, R, t, depth = render_scene(seed)
        key = "rendered_%d" % seed
        p0, p1 = os.path.join(a.work, key + "_0.png"), os.path.join(a.work, key + "_1.png")
        cv2.imwrite(p0, i0)
        cv2.imwrite(p1, i1)
        gt = os.path.join(a.work, key + "_gt.pfm")
        sgbm_baseline.write_pfm(gt, depth)
        pose = os.path.join(a.work, key + "_pose_gt.json")
        write_pose(pose, R, t)
        intr_s = "%g,%g,%g,%g" % intr
        fb = intr[0] * float(np.linalg.norm(t))
        for k, m in enumerate(a.methods):
            label = "%s (gt pose)" % m
            try:
                rows.append(("rendered %d" % seed, label, depth_job(a, "%s_%d" % (key, k), p0, p1, intr_s, pose, gt,
                                                                 ["--gt-format", "pfm"], "median", fb, m)))
            except RuntimeError as e:
                rows.append(("rendered %d" % seed, label, {"error": str(e)}))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--twoview", default=os.path.join(HERE, "..", "build", "bin", "twoview"))
    ap.add_argument("--data", default=os.path.join(HERE, "..", "..", "shared", "data"))
    ap.add_argument("--work", default=None, help="folder for outputs (a new temporary one by default)")
    ap.add_argument("--methods", default="plane-sweep;triangulate", help="`--method` specs separated by ';'")
    ap.add_argument("--sets", default="middlebury,tum,rendered")
    ap.add_argument("--focal-factor", type=float, default=1.0,
                    help="Middlebury has no calibration: f = factor * width (a user's guess)")
    ap.add_argument("--mb-pose", default="estimated,exact", help="Middlebury pose sources")
    ap.add_argument("--tum-pose", default="gt", help="TUM pose sources: gt, estimated or both")
    ap.add_argument("--tum-scale", default="median", choices=["median", "gt"])
    ap.add_argument("--depth-arg", action="append", default=[], dest="depth_args",
                    help="extra argument for `twoview depth` (repeat), e.g. --depth-arg=--refine-pose=rotation")
    ap.add_argument("--json", help="also write every row as JSON here")
    a = ap.parse_args()
    a.methods = [m for m in a.methods.split(";") if m]
    a.work = a.work or tempfile.mkdtemp(prefix="measure_depth_")
    os.makedirs(a.work, exist_ok=True)
    rows = []
    sets = a.sets.split(",")
    if "middlebury" in sets:
        middlebury(a, rows)
    if "tum" in sets:
        tum(a, rows)
    if "rendered" in sets:
        rendered(a, rows)

    print("| pair | method | Abs Rel (every pixel) | Abs Rel (valid px) | coverage | δ<1.25 | bad-1 px | time ms |")
    print("|---|---|---:|---:|---:|---:|---:|---:|")
    means = {}
    for pair, m, r in rows:
        if "error" in r:
            print("| %s | %s | error: %s |||||" % (pair, m, r["error"][:100]))
            continue
        fmt = lambda v, p="%.4f": "-" if v is None else p % v
        print("| %s | %s | %.4f | %.4f | %.3f | %.3f | %s | %s |" % (
            pair, m, r["abs_rel"], r["abs_rel_valid"], r["coverage"], r["a1"], fmt(r.get("bad_1"), "%.3f"),
            fmt(r.get("time_ms"), "%.0f")))
        means.setdefault((pair.split()[0].split("/")[0], m), []).append(r["abs_rel"])
    for (ds, m), v in sorted(means.items()):
        print("mean Abs Rel (every pixel) %s %s: %.4f over %d pairs" % (ds, m, sum(v) / len(v), len(v)))
    if a.json:
        json.dump([{"pair": p, "method": m, **r} for p, m, r in rows], open(a.json, "w"), indent=1)


if __name__ == "__main__":
    sys.exit(main())
