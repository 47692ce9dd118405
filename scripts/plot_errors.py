#!/usr/bin/python3
"""Cumulative error curves per method from study results (twoview study JSONL).

    scripts/plot_errors.py results.jsonl [more.jsonl ...] --output curves.png
        [--metric pose|rotation|translation] [--max-error 20] [--dataset NAME] [--per-dataset]

The y axis is the fraction of pairs whose error is below x; failed pairs (status other than
"ok") never count as below, as in the AUC of `twoview report`. The legend gives each method's
AUC@5/10/20 in percent (--auc), computed as `twoview report` does. Needs python3-matplotlib.
"""
import argparse
import json
import math
import sys
from collections import OrderedDict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

FIELD = {"pose": "pose_deg", "rotation": "rotation_deg", "translation": "translation_deg"}


def read_lines(paths):
    seen = set()
    for path in paths:
        with open(path) as f:
            for n, text in enumerate(f, 1):
                if not text.strip():
                    continue
                try:
                    line = json.loads(text)
                except json.JSONDecodeError as e:
                    sys.exit(f"{path}:{n}: not a JSON result line ({e})")
                key = (line.get("dataset"), line.get("pair"), line.get("method"))
                if key in seen:
                    continue
                seen.add(key)
                yield line


def error_of(line, field):
    errors = line.get("errors")
    if line.get("status") != "ok" or not isinstance(errors, dict) or field not in errors:
        return math.inf
    return float(errors[field])


def pose_auc(errors, thresholds):
    """SuperGlue's pose AUC (as `twoview report`): trapezoidal area under the recall curve up to
    each threshold, divided by it; failures (inf) count as misses. In percent."""
    errors = sorted(errors)
    n = len(errors)
    out = []
    for t in thresholds:
        xs, ys = [0.0], [0.0]
        for i, e in enumerate(errors):
            if e > t:
                break
            xs.append(e)
            ys.append((i + 1) / n)
        xs.append(t)
        ys.append(ys[-1])
        area = sum((xs[k + 1] - xs[k]) * (ys[k + 1] + ys[k]) / 2 for k in range(len(xs) - 1))
        out.append(100.0 * area / t)
    return out


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("results", nargs="+")
    p.add_argument("--output", required=True, help="image file (.png, .pdf, .svg)")
    p.add_argument("--metric", choices=sorted(FIELD), default="pose")
    p.add_argument("--max-error", type=float, default=20.0, help="x-axis limit in degrees")
    p.add_argument("--dataset", help="only this dataset")
    p.add_argument("--per-dataset", action="store_true", help="one panel per dataset")
    p.add_argument("--auc", type=float, nargs="+", default=[5.0, 10.0, 20.0],
                   help="AUC thresholds in degrees shown in the legend (percent, as twoview report)")
    args = p.parse_args()

    groups = OrderedDict()  # (dataset or None) -> method -> errors
    order = {}
    for line in read_lines(args.results):
        if args.dataset and line.get("dataset") != args.dataset:
            continue
        panel = line.get("dataset") if args.per_dataset else None
        method = line.get("method")
        order.setdefault(method, line.get("method_index", len(order)))
        groups.setdefault(panel, {}).setdefault(method, []).append(error_of(line, FIELD[args.metric]))
    if not groups:
        sys.exit("no result lines to plot")

    panels = list(groups)
    fig, axes = plt.subplots(1, len(panels), figsize=(5.5 * len(panels), 4.2), squeeze=False)
    for ax, panel in zip(axes[0], panels):
        for method in sorted(groups[panel], key=lambda m: (order[m], m)):
            errors = sorted(groups[panel][method])
            n = len(errors)
            xs, ys = [0.0], [0.0]
            for i, e in enumerate(errors):
                if math.isinf(e) or e > args.max_error:
                    break
                xs += [e, e]
                ys += [i / n, (i + 1) / n]
            xs.append(args.max_error)
            ys.append(ys[-1])
            auc = pose_auc(errors, args.auc)
            label = "/".join("%.1f" % a for a in auc)
            ax.plot(xs, ys, label=f"{method} (n={n}, AUC@{'/'.join('%g' % t for t in args.auc)} = {label})")
        ax.set_xlim(0, args.max_error)
        ax.set_ylim(0, 1)
        ax.set_xlabel(f"{args.metric} error (deg)")
        ax.set_ylabel("fraction of pairs")
        ax.set_title(panel if panel else (args.dataset or "all datasets"))
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(args.output, dpi=150)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
