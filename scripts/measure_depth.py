#!/usr/bin/python3
"""Acceptance measurement of issue 4: plane sweep vs triangulated flow (median scaling) on
the Middlebury stereo pairs (pose estimated, intrinsics guessed) and on TUM fr3 clip pairs
several frames apart (ground-truth pose, interpolated). Prints a Markdown table.

usage: scripts/measure_depth.py [--twoview build/bin/twoview] [--data ../shared/data] [--work DIR]
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

METHODS = ["plane-sweep", "triangulate"]


def quat_to_R(q):  # (qx, qy, qz, qw)
    x, y, z, w = q
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]


def slerp(q0, q1, a):
    d = sum(a_ * b_ for a_, b_ in zip(q0, q1))
    if d < 0:
        q1, d = [-v for v in q1], -d
    if d > 0.9995:
        q = [u + a * (v - u) for u, v in zip(q0, q1)]
    else:
        th = math.acos(d)
        s0, s1 = math.sin((1 - a) * th) / math.sin(th), math.sin(a * th) / math.sin(th)
        q = [s0 * u + s1 * v for u, v in zip(q0, q1)]
    n = math.sqrt(sum(v * v for v in q))
    return [v / n for v in q]


def read_gt(path):
    rows = []
    for line in open(path):
        if line.startswith("#") or not line.strip():
            continue
        v = [float(x) for x in line.split()]
        rows.append((v[0], v[1:4], v[4:8]))
    return rows


def pose_at(gt, t):  # camera-to-world (R, c), linear position + slerp
    for (t0, p0, q0), (t1, p1, q1) in zip(gt, gt[1:]):
        if t0 <= t <= t1:
            a = (t - t0) / (t1 - t0)
            return quat_to_R(slerp(q0, q1, a)), [u + a * (v - u) for u, v in zip(p0, p1)]
    raise ValueError("no ground truth at %f" % t)


def relative(gt, ta, tb):  # T_0to1 = inv(T_w_b) T_w_a: X1 = Rb^T (Ra X0 + ca - cb)
    Ra, ca = pose_at(gt, ta)
    Rb, cb = pose_at(gt, tb)
    R = [[sum(Rb[k][i] * Ra[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
    t = [sum(Rb[k][i] * (ca[k] - cb[k]) for k in range(3)) for i in range(3)]
    return R, t


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError("%s failed (%d): %s" % (" ".join(cmd), r.returncode, r.stderr.strip()))
    return r.stdout


def depth_and_eval(tv, work, name, method, img0, img1, intr, pose_json, gt, gt_args, fb,
                   extra=()):
    """Runs `twoview depth` and `eval-depth`; for triangulate also on the pixels the plane
    sweep kept (equal coverage, key "same_pixels")."""
    out = os.path.join(work, "%s_%s" % (name, method))
    cmd = [tv, "depth", "--image0", img0, "--image1", img1, "--intrinsics", intr, "--method", method,
           "--output-dir", out]
    if pose_json:
        cmd += ["--pose", pose_json]
    run(cmd + list(extra))
    res = json.load(open(os.path.join(out, "result.json")))
    m = json.loads(run([tv, "eval-depth", "--pred", os.path.join(out, "depth.pfm"), "--gt", gt,
                        "--scale", "median", "--focal-baseline", str(fb)] + gt_args))
    m["time_ms"] = res["timings_ms"]["depth"]
    other = os.path.join(work, "%s_plane-sweep" % name, "depth.pfm")
    if method != "plane-sweep" and os.path.exists(other):
        m["same_pixels"] = json.loads(run([tv, "eval-depth", "--pred", os.path.join(out, "depth.pfm"),
                                           "--gt", gt, "--scale", "median", "--focal-baseline", str(fb),
                                           "--same-pixels-as", other] + gt_args))
    return m


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser()
    ap.add_argument("--twoview", default=os.path.join(here, "..", "build", "bin", "twoview"))
    ap.add_argument("--data", default=os.path.join(here, "..", "..", "shared", "data"))
    ap.add_argument("--work", default=tempfile.mkdtemp(prefix="measure_depth_"))
    ap.add_argument("--focal-factor", type=float, default=1.2,
                    help="Middlebury has no calibration: f = factor * width")
    ap.add_argument("--refine-pose", default="none", choices=["none", "rotation", "full"],
                    help="`twoview depth --refine-pose` for the TUM pairs (ground-truth pose polished on the images)")
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    rows = []

    # Middlebury: rectified, pose estimated by `twoview depth` itself; GT disparity d, depth
    # = 1 / d up to scale, so --focal-baseline 1 gives bad-N in disparity pixels.
    mb = os.path.join(a.data, "middlebury_stereo")
    for name, l, r, gt, s in [("tsukuba", "im3.png", "im4.png", "disp3.pgm", 16),
                              ("venus", "im2.png", "im6.png", "disp2.pgm", 8),
                              ("teddy", "im2.png", "im6.png", "disp2.png", 4)]:
        d = os.path.join(mb, name)
        w = int(run(["python3", "-c", "import struct,sys;f=open(sys.argv[1],'rb');f.read(16);"
                     "print(struct.unpack('>I',f.read(4))[0])", os.path.join(d, l)]))
        f = a.focal_factor * w
        intr = "%g,%g,%g,%g" % (f, f, (w - 1) / 2.0, 0)  # cy fixed below
        h = int(run(["python3", "-c", "import struct,sys;f=open(sys.argv[1],'rb');f.read(20);"
                     "print(struct.unpack('>I',f.read(4))[0])", os.path.join(d, l)]))
        intr = "%g,%g,%g,%g" % (f, f, (w - 1) / 2.0, (h - 1) / 2.0)
        for m in METHODS:
            try:
                rows.append(("middlebury/" + name, m, depth_and_eval(
                    a.twoview, a.work, name, m, os.path.join(d, l), os.path.join(d, r), intr, None,
                    os.path.join(d, gt), ["--gt-format", "middlebury-disparity", "--gt-scale", str(s)], 1.0)))
            except (RuntimeError, OSError) as e:
                rows.append(("middlebury/" + name, m, {"error": str(e)}))

    # TUM fr3 clip: frames 3..15 have ground truth; pairs 9..12 frames apart.
    tum = os.path.join(a.data, "tum_fr3_long_office_household")
    clip = os.path.join(tum, "clip_30hz_rgbd")
    rgb = [l.split() for l in open(os.path.join(clip, "rgb.txt")) if not l.startswith("#")]
    dep = [l.split() for l in open(os.path.join(clip, "depth.txt")) if not l.startswith("#")]
    gt = read_gt(os.path.join(tum, "groundtruth.txt"))
    intr = "535.4,539.2,320.1,247.6"
    for i, j in [(3, 15), (4, 15), (3, 14), (5, 15), (3, 12)]:
        R, t = relative(gt, float(rgb[i][0]), float(rgb[j][0]))
        pose = os.path.join(a.work, "tum_%d_%d_pose.json" % (i, j))
        json.dump({"status": "ok", "cam1_from_cam0": {"R": R, "t": t}}, open(pose, "w"))
        baseline = math.sqrt(sum(v * v for v in t))
        for m in METHODS:
            try:
                rows.append(("tum %d->%d (%.1f cm)" % (i, j, 100 * baseline), m, depth_and_eval(
                    a.twoview, a.work, "tum_%d_%d" % (i, j), m, os.path.join(clip, rgb[i][1]),
                    os.path.join(clip, rgb[j][1]), intr, pose, os.path.join(clip, dep[i][1]),
                    ["--gt-format", "tum-png"], 535.4 * baseline, ["--refine-pose", a.refine_pose])))
            except (RuntimeError, OSError) as e:
                rows.append(("tum %d->%d" % (i, j), m, {"error": str(e)}))

    print("| pair | method | Abs Rel | δ<1.25 | bad-1 px | bad-2 px | D1-all | coverage | time ms |")
    print("|---|---|---|---|---|---|---|---|---|")
    sums = {}
    for pair, m, r in rows:
        if "error" in r:
            print("| %s | %s | error: %s |||||||" % (pair, m, r["error"][:80]))
            continue
        print("| %s | %s | %.4f | %.4f | %.4f | %.4f | %.4f | %.3f | %.0f |" % (
            pair, m, r["abs_rel"], r["a1"], r["bad_1"], r["bad_2"], r["d1_all"], r["coverage"], r["time_ms"]))
        key = (pair.split()[0].split("/")[0], m)
        sums.setdefault(key, []).append(r["abs_rel"])
        if "same_pixels" in r:
            s = r["same_pixels"]
            print("| %s | %s on plane-sweep pixels | %.4f | %.4f | %.4f | %.4f | %.4f | %.3f | |" % (
                pair, m, s["abs_rel"], s["a1"], s["bad_1"], s["bad_2"], s["d1_all"], s["coverage"]))
            sums.setdefault((key[0], m + " (plane-sweep pixels)"), []).append(s["abs_rel"])
    for (ds, m), v in sorted(sums.items()):
        print("mean Abs Rel %s %s: %.4f over %d pairs" % (ds, m, sum(v) / len(v), len(v)))


if __name__ == "__main__":
    sys.exit(main())
