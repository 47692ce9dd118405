#!/usr/bin/python3
"""Why do flow matches lose to SIFT matches on TUM? Per pair and match source: match count,
spatial spread, Sampson error under the ground-truth pose (px; includes the GT's own error),
and on the TUM 30 Hz clip the end-point error against the flow that depth + GT pose give.

  /usr/bin/python3 scripts/analyze_flow_matches.py [--sets tum,strecha,clip10] [--sources a,b]

Sources: dis@sift+lkfb (LK forward from the DIS flow, LK backward, round trip < 1 px), sift-match (cv::SIFT + ratio 0.8), dis@sift+fb (DIS medium at cv::SIFT locations,
forward-backward < 1 px), dis@sift+fb+lk (the same refined by pyramidal Lucas-Kanade started
at the flow), dis0@sift+fb (DIS with finest scale 0), deepflow@sift+fb, dis@grid+fb (every 8th pixel).
"""
import argparse
import sys
import os

import cv2
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import pose_pairs  # noqa: E402


def gray(im):
    return cv2.cvtColor(im, cv2.COLOR_BGR2GRAY)


def dis(g0, g1, finest=None):
    d = cv2.DISOpticalFlow_create(cv2.DISOPTICAL_FLOW_PRESET_MEDIUM)
    if finest is not None:
        d.setFinestScale(finest)
    return d.calc(g0, g1, None)


def fb_error(fwd, bwd, p):
    f = _sample(fwd, p)
    q = p + f
    b = _sample(bwd, q)
    return np.linalg.norm(f + b, axis=1), q


def _sample(flow, p):
    map_x = p[:, 0].astype(np.float32).reshape(1, -1)
    map_y = p[:, 1].astype(np.float32).reshape(1, -1)
    return cv2.remap(flow, map_x, map_y, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT,
                     borderValue=(np.nan, np.nan)).reshape(-1, 2)


def sift_locations(g, n=2000):
    k = cv2.SIFT_create(n).detect(g, None)
    k = sorted(k, key=lambda kp: -kp.response)
    pts, seen = [], set()
    for kp in k:
        key = (round(kp.pt[0], 3), round(kp.pt[1], 3))
        if key in seen:
            continue
        seen.add(key)
        pts.append(kp.pt)
        if len(pts) >= n:
            break
    return np.array(pts, float)


def sift_matches(g0, g1):
    s = cv2.SIFT_create(8000)
    k0, d0 = s.detectAndCompute(g0, None)
    k1, d1 = s.detectAndCompute(g1, None)
    m = cv2.BFMatcher(cv2.NORM_L2).knnMatch(d0, d1, 2)
    x0, x1 = [], []
    for a in m:
        if len(a) == 2 and a[0].distance < 0.8 * a[1].distance:
            x0.append(k0[a[0].queryIdx].pt)
            x1.append(k1[a[0].trainIdx].pt)
    return np.array(x0), np.array(x1)


def lk_refine(g0, g1, x0, x1, win=21, level=2):
    p1, st, _ = cv2.calcOpticalFlowPyrLK(g0, g1, x0.astype(np.float32).reshape(-1, 1, 2),
                                         x1.astype(np.float32).reshape(-1, 1, 2).copy(),
                                         winSize=(win, win), maxLevel=level,
                                         flags=cv2.OPTFLOW_USE_INITIAL_FLOW,
                                         criteria=(cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 30, 0.01))
    p1 = p1.reshape(-1, 2).astype(float)
    ok = st.ravel() == 1
    return p1, ok


def flow_source(pair, cache, name):
    g0, g1 = cache["g0"], cache["g1"]
    key = name.split("@")[0]
    if key not in cache:
        if key == "dis":
            cache[key] = (dis(g0, g1), dis(g1, g0))
        elif key == "dis0":
            cache[key] = (dis(g0, g1, 0), dis(g1, g0, 0))
        elif key == "deepflow":
            df = cv2.optflow.createOptFlow_DeepFlow()
            cache[key] = (df.calc(g0, g1, None), df.calc(g1, g0, None))
    fwd, bwd = cache[key]
    mask = name.split("@")[1]
    if mask.startswith("sift"):
        if "sift_loc" not in cache:
            cache["sift_loc"] = sift_locations(g0)
        p = cache["sift_loc"]
    elif mask.startswith("grid"):
        h, w = g0.shape
        ys, xs = np.mgrid[0:h:8, 0:w:8]
        p = np.c_[xs.ravel(), ys.ravel()].astype(float)
    if mask.endswith("+lkfb"):
        # Forward: LK started at the forward flow; backward: LK from there back to image 0.
        # Kept when the round trip returns within 1 px (Kalal et al.'s forward-backward error).
        q0 = p + _sample(fwd, p)
        fin = np.isfinite(q0).all(axis=1)
        p, q0 = p[fin], q0[fin]
        q, ok1 = lk_refine(g0, g1, p, q0)
        pb, ok2 = lk_refine(g1, g0, q, p)
        ok = ok1 & ok2 & (np.linalg.norm(pb - p, axis=1) < 1.0)
        return p[ok], q[ok]
    e, q = fb_error(fwd, bwd, p)
    ok = e < 1.0
    x0, x1 = p[ok], q[ok]
    if mask.endswith("+lk"):
        x1r, okr = lk_refine(g0, g1, x0, x1)
        x0, x1 = x0[okr], x1r[okr]
    return x0, x1


def spread(x0, shape):
    # Share of 8x8 cells of the image that hold a match.
    h, w = shape
    cells = set(zip((x0[:, 0] * 8 // w).astype(int), (x0[:, 1] * 8 // h).astype(int)))
    return len(cells) / 64.0


def epe_gt(pair, x0, x1):
    gt = pose_pairs.gt_flow(pair)
    f = _sample(gt.astype(np.float32), x0)
    e = np.linalg.norm(x0 + f - x1, axis=1)
    return e[np.isfinite(e)]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sets", default="tum,strecha,clip10")
    ap.add_argument("--sources", default="sift-match,dis@sift+fb,dis@sift+fb+lk,dis@grid+fb,dis0@sift+fb")
    args = ap.parse_args()
    sources = args.sources.split(",")
    for set_name in args.sets.split(","):
        print("## " + set_name)
        print("| pair | source | matches | cells | Sampson median | < 0.5 px | < 1 px | EPE median |")
        print("|---|---|---|---|---|---|---|---|")
        agg = {s: [] for s in sources}
        for pair in pose_pairs.pairs(set_name):
            cache = {"g0": gray(pair["image0"]), "g1": gray(pair["image1"])}
            for s in sources:
                if s == "sift-match":
                    x0, x1 = sift_matches(cache["g0"], cache["g1"])
                else:
                    x0, x1 = flow_source(pair, cache, s)
                d = pose_pairs.sampson_px(pair, x0, x1)
                epe = epe_gt(pair, x0, x1) if "depth0" in pair else np.array([np.nan])
                row = (len(x0), spread(x0, cache["g0"].shape), np.median(d), np.mean(d < 0.5), np.mean(d < 1),
                       np.median(epe) if len(epe) else np.nan)
                agg[s].append(row)
                print("| %s | %s | %d | %.2f | %.3f | %.2f | %.2f | %.3f |" % ((pair["id"][-17:], s) + row))
        print("\nmeans over pairs:")
        for s in sources:
            a = np.array(agg[s], float)
            print("| mean | %s | %.0f | %.2f | %.3f | %.2f | %.2f | %.3f |" % ((s,) + tuple(np.nanmean(a, axis=0))))
        print()


if __name__ == "__main__":
    main()
