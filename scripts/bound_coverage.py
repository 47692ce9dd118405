#!/usr/bin/python3
"""Would a constant factor calibrate the pose bounds of a study? For the `ok` lines of each
method (and group): the share of poses whose true error lies inside the 95 % bound (pose, 5
dof: errors.pose_mahalanobis_sq against chi2(5)) once every bound is scaled by each factor k
(the squared distance divided by k^2), the factor that 95 % and 90 % coverage would need,
how many poses are gross (rotation or translation error above --gross-deg: no local bound at
the estimate describes them) and how many carry the two-fold planar ambiguity in `detail`, and
the median normalized error sqrt(d^2 / 5) per range of inlier counts (printed after the table) (a value that grows with
the inliers means errors that are correlated across matches).

usage: scripts/bound_coverage.py RESULTS.jsonl [--factors 1,2,3,5,10] [--group-by motion]
                                 [--gross-deg 15] [--json out.json]
"""
import argparse
import json
import sys

import numpy as np
from scipy.stats import chi2

INLIER_BINS = ((0, 100), (100, 300), (300, 1000), (1000, None))


def summarize(lines, factors, gross_deg):
    """The numbers of one method (and group) from its `ok` study lines."""
    q95 = chi2.ppf(0.95, 5)
    ok = [r for r in lines if r.get("status") == "ok"
          and "pose_mahalanobis_sq" in r.get("errors", {})]
    out = {"lines": len(lines), "ok": len(ok)}
    if not ok:
        return out
    d2 = np.array([r["errors"]["pose_mahalanobis_sq"] for r in ok])
    err = np.array([max(r["errors"]["rotation_deg"], r["errors"]["translation_deg"]) for r in ok])
    inliers = np.array([r.get("num_inliers", 0) for r in ok])
    ambiguous = np.array(["two-fold planar ambiguity" in r.get("detail", "") for r in ok])
    out["in95_by_factor"] = {str(k): float(100 * np.mean(d2 / k ** 2 < q95)) for k in factors}
    out["factor_for_95"] = float(np.sqrt(np.quantile(d2, 0.95) / q95))
    out["factor_for_90"] = float(np.sqrt(np.quantile(d2, 0.90) / q95))
    out["gross"] = int(np.sum(err > gross_deg))
    out["ambiguous"] = int(ambiguous.sum())
    out["ambiguous_gross"] = int(np.sum(ambiguous & (err > gross_deg)))
    out["median_normalized_error_by_inliers"] = {}
    for lo, hi in INLIER_BINS:
        sel = (inliers >= lo) & (inliers < (hi if hi is not None else np.inf))
        if sel.any():
            key = f"{lo}-{hi}" if hi is not None else f"{lo}+"
            out["median_normalized_error_by_inliers"][key] = {
                "poses": int(sel.sum()), "median": float(np.median(np.sqrt(d2[sel] / 5)))}
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("results")
    ap.add_argument("--factors", default="1,2,3,5,10")
    ap.add_argument("--group-by", default="", help="a line field, e.g. motion or dataset")
    ap.add_argument("--gross-deg", type=float, default=15.0)
    ap.add_argument("--json")
    a = ap.parse_args(argv)
    try:
        factors = [float(k) for k in a.factors.split(",")]
    except ValueError:
        raise SystemExit(f"--factors: numbers separated by commas, got '{a.factors}'")
    if not factors or min(factors) <= 0:
        raise SystemExit(f"--factors: every factor must be positive, got '{a.factors}'")
    try:
        with open(a.results) as f:
            lines = [json.loads(line) for line in f if line.strip()]
    except (OSError, json.JSONDecodeError) as e:
        raise SystemExit(f"{a.results}: cannot read the study's lines: {e}")
    groups = {}
    for r in lines:
        key = (r.get("method", ""), str(r.get(a.group_by, "")) if a.group_by else "")
        groups.setdefault(key, []).append(r)
    result = []
    for (method, group), rows in sorted(groups.items()):
        s = summarize(rows, factors, a.gross_deg)
        s["method"], s["group"] = method, group
        result.append(s)
    head = ["method"] + (["group"] if a.group_by else []) + ["ok"] + \
        [f"in95 x{k:g}" for k in factors] + ["factor for 95 %", f"gross > {a.gross_deg:g}°",
                                            "of them ambiguous"]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for s in result:
        if "in95_by_factor" not in s:
            continue
        cells = [s["method"]] + ([s["group"]] if a.group_by else []) + [str(s["ok"])]
        cells += [f"{s['in95_by_factor'][str(k)]:.1f}" for k in factors]
        cells += [f"{s['factor_for_95']:.1f}", str(s["gross"]), str(s["ambiguous_gross"])]
        print("| " + " | ".join(cells) + " |")
    for s in result:
        bins = s.get("median_normalized_error_by_inliers", {})
        if bins:
            label = s["method"] + (f" / {s['group']}" if a.group_by else "")
            print(f"{label}: median sqrt(d^2 / 5) by inliers: " + ", ".join(
                f"{k} {v['median']:.2f} ({v['poses']})" for k, v in bins.items()))
    if a.json:
        with open(a.json, "w") as f:
            json.dump(result, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
