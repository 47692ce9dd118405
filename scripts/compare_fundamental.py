#!/usr/bin/python3
"""The fundamental matrix by twoview's loop (twoview.find_fundamental: 7-point samples,
reweighted 8-point refit, LO-RANSAC) against cv2.findFundamentalMat(USAC_MAGSAC) on the same
SIFT matches of real pairs, with the same threshold (Sampson, px) and confidence. Per pair:
the median Sampson error of both estimates over the same matches (the union of their inliers),
the pose of E = K1^T F K0 by cv2.recoverPose for both (one decomposition for both) against the
ground truth, and the time of each call (median of --repeat runs, in the same process, the
two methods' calls alternating).

usage: scripts/compare_fundamental.py --data-root DATA [--sets tum,strecha] [--repeat 5]
                                      [--threshold 1.0] [--simd-target best] [--json out.json]
--simd-target: the best instruction set twoview's kernels may use (twoview.simd_targets(), e.g.
AVX2 or SSE4 to measure a CPU without AVX-512); the table's first line names the one used.
Needs the built module on PYTHONPATH (build/python).
"""
import argparse
import json
import os
import sys
import time

import cv2
import numpy as np

import twoview

SETS = {
    "tum": {"type": "tum", "path": "tum_fr3_long_office_household/seq_1hz"},
    "strecha": {"type": "strecha", "path": "strecha_fountain-P11"},
}
MAX_SIDE = 1600  # as the pose studies read Strecha


def sift_matches(path0, path1, scale):
    sift = cv2.SIFT_create(nfeatures=8000)
    imgs = []
    for p in (path0, path1):
        im = cv2.imread(p, cv2.IMREAD_GRAYSCALE)
        if scale != 1.0:
            im = cv2.resize(im, None, fx=scale, fy=scale, interpolation=cv2.INTER_AREA)
        imgs.append(im)
    k0, d0 = sift.detectAndCompute(imgs[0], None)
    k1, d1 = sift.detectAndCompute(imgs[1], None)
    pairs = cv2.BFMatcher(cv2.NORM_L2).knnMatch(d0, d1, k=2)
    good = [m for m, n in (p for p in pairs if len(p) == 2) if m.distance < 0.8 * n.distance]
    x0 = np.array([k0[m.queryIdx].pt for m in good], np.float64)
    x1 = np.array([k1[m.trainIdx].pt for m in good], np.float64)
    return x0, x1


def sampson_px(F, x0, x1):
    h0 = np.c_[x0, np.ones(len(x0))]
    h1 = np.c_[x1, np.ones(len(x1))]
    Fx0 = h0 @ F.T
    Ftx1 = h1 @ F
    num = np.sum(h1 * Fx0, 1)
    den = Fx0[:, 0] ** 2 + Fx0[:, 1] ** 2 + Ftx1[:, 0] ** 2 + Ftx1[:, 1] ** 2
    return np.abs(num) / np.sqrt(den)


def pose_errors(F, K0, K1, x0, x1, inliers, gt):
    """Rotation and translation-direction errors (deg) of recoverPose(K1^T F K0)."""
    E = K1.T @ F @ K0
    n0 = cv2.undistortPoints(x0[inliers].reshape(-1, 1, 2), K0, None)
    n1 = cv2.undistortPoints(x1[inliers].reshape(-1, 1, 2), K1, None)
    _, R, t, _ = cv2.recoverPose(E, n0, n1, np.eye(3))
    rvec, _ = cv2.Rodrigues(R.T @ gt.R)  # the angle without arccos's loss near 0
    tg = gt.t / np.linalg.norm(gt.t)
    te = t.ravel() / np.linalg.norm(t)
    angle_t = np.arctan2(np.linalg.norm(np.cross(te, tg)), float(te @ tg))
    return float(np.degrees(np.linalg.norm(rvec))), float(np.degrees(angle_t))


def timed(fns, repeat):
    """Each function's last output and median time in ms; the calls alternate (one of each per
    round), so a change of clock speed or load during the run reaches both alike."""
    times, outs = [[] for _ in fns], [None] * len(fns)
    for _ in range(repeat):
        for k, fn in enumerate(fns):
            t0 = time.perf_counter()
            outs[k] = fn()
            times[k].append((time.perf_counter() - t0) * 1e3)
    return outs, [float(np.median(t)) for t in times]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--data-root", required=True)
    ap.add_argument("--sets", default="tum,strecha")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--threshold", type=float, default=1.0)
    ap.add_argument("--simd-target", default="best")
    ap.add_argument("--json")
    a = ap.parse_args(argv)
    try:
        twoview.use_simd_target(a.simd_target)
    except ValueError as e:
        raise SystemExit(f"--simd-target: {e}")
    rows = []
    for name in a.sets.split(","):
        if name not in SETS:
            raise SystemExit(f"--sets: unknown set '{name}' (known: {', '.join(SETS)})")
        entry = dict(SETS[name], path=os.path.join(a.data_root, SETS[name]["path"]))
        for pair in twoview.load_dataset(entry):
            side = max(pair.camera0.width, pair.camera0.height)
            scale = min(1.0, MAX_SIDE / side)
            S = np.diag([scale, scale, 1.0])
            # Pixel centres: x' + 0.5 = s (x + 0.5).
            S[0, 2] = S[1, 2] = 0.5 * scale - 0.5
            K0, K1 = S @ pair.camera0.K, S @ pair.camera1.K
            x0, x1 = sift_matches(pair.image0, pair.image1, scale)
            (ours, (F_cv, mask)), (t_ours, t_cv) = timed(
                [lambda: twoview.find_fundamental(x0, x1, K0, K1, threshold_px=a.threshold,
                                                  confidence=0.9999, seed=0),
                 lambda: cv2.findFundamentalMat(x0, x1, cv2.USAC_MAGSAC, a.threshold, 0.9999,
                                                10000)], a.repeat)
            row = {"set": name, "pair": pair.id, "matches": len(x0),
                   "time_ms": {"twoview": t_ours, "usac_magsac": t_cv}}
            inl_cv = mask.ravel().astype(bool) if mask is not None else np.zeros(len(x0), bool)
            union = ours.inliers | inl_cv
            for key, F, inl in (("twoview", ours.F, ours.inliers), ("usac_magsac", F_cv, inl_cv)):
                if F is None or F.shape != (3, 3) or inl.sum() < 5:
                    row[key] = {"ok": False}
                    continue
                r, t = pose_errors(F, K0, K1, x0, x1, inl, pair.pose)
                row[key] = {"ok": True, "inliers": int(inl.sum()),
                            "median_sampson_union_px": float(np.median(sampson_px(F, x0[union], x1[union]))),
                            "rotation_deg": r, "translation_deg": t}
            rows.append(row)
            print(json.dumps(row), file=sys.stderr)
    print(f"twoview's SIMD kernels: {twoview.active_simd_target()}")
    print(f"| set | pairs | method | median Sampson px (same matches) | rot deg | trans deg | time ms | time / USAC_MAGSAC |")
    print("|---|---|---|---|---|---|---|---|")
    summary = {}
    for name in a.sets.split(","):
        rs = [r for r in rows if r["set"] == name]
        for key in ("twoview", "usac_magsac"):
            ok = [r[key] for r in rs if r[key]["ok"]]
            med = lambda k: float(np.median([o[k] for o in ok])) if ok else float("nan")
            t = float(np.median([r["time_ms"][key] for r in rs]))
            ratio = float(np.median([r["time_ms"][key] / r["time_ms"]["usac_magsac"] for r in rs]))
            summary[f"{name}/{key}"] = {"pairs": len(rs), "ok": len(ok),
                                        "median_sampson_union_px": med("median_sampson_union_px"),
                                        "rotation_deg": med("rotation_deg"),
                                        "translation_deg": med("translation_deg"),
                                        "time_ms": t, "time_ratio": ratio}
            s = summary[f"{name}/{key}"]
            print(f"| {name} | {len(rs)} | {key} | {s['median_sampson_union_px']:.3f} | "
                  f"{s['rotation_deg']:.3f} | {s['translation_deg']:.3f} | {t:.2f} | {ratio:.2f}x |")
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"rows": rows, "summary": summary, "loadavg": os.getloadavg()}, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
