#!/usr/bin/python3
"""Do the report's bootstrap intervals cover what they claim? From a study over many pairs (the
population), draws `--samples` random subsets of `--size` pairs without replacement, asks
`twoview report` for each subset's interval of one column (AUC@10 by default) and counts how
often it contains the value over all pairs. A 95 % interval should contain it in about 95 % of
the subsets (sampling without replacement from a finite set makes it a little more often).

usage: scripts/interval_coverage.py RESULTS.jsonl [--method default] [--dataset NAME]
           [--column auc10] [--size 200] [--samples 100] [--seed 0] [--ci 95] [--json out.json]
The `twoview` program: --twoview PATH, else $TWOVIEW_BINARY, else build/bin/twoview.
"""
import argparse
import csv
import io
import json
import os
import pathlib
import subprocess
import sys
import tempfile

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]


def report_interval(twoview, lines, column, ci, seed):
    """(value, lo, hi) of `column` for these result lines, as `twoview report --format csv`."""
    with tempfile.NamedTemporaryFile("w", suffix=".jsonl", delete=False) as f:
        f.writelines(lines)
        path = f.name
    try:
        out = subprocess.run(
            [twoview, "report", path, "--format", "csv", "--columns", column, "--ci", str(ci),
             "--seed", str(seed)], check=True, capture_output=True, text=True).stdout
    finally:
        os.unlink(path)
    rows = list(csv.DictReader(io.StringIO(out)))
    if len(rows) != 1:
        raise SystemExit(f"expected one row of one method and dataset, got {len(rows)}")
    key = next(k for k in rows[0] if k.startswith(column) and not k.endswith(("_lo", "_hi")))
    return float(rows[0][key]), float(rows[0][key + "_lo"]), float(rows[0][key + "_hi"])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("results")
    ap.add_argument("--method", default="default")
    ap.add_argument("--dataset", help="the dataset's name (needed when the file has several)")
    ap.add_argument("--column", default="auc10")
    ap.add_argument("--size", type=int, default=200, help="pairs per subset")
    ap.add_argument("--samples", type=int, default=100, help="subsets")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--ci", type=float, default=95)
    ap.add_argument("--twoview", default=os.environ.get("TWOVIEW_BINARY",
                                                        str(ROOT / "build" / "bin" / "twoview")))
    ap.add_argument("--json", help="write the summary here too")
    a = ap.parse_args(argv)

    lines = []
    datasets = set()
    with open(a.results) as f:
        for line in f:
            r = json.loads(line)
            if r.get("method") != a.method:
                continue
            if a.dataset is not None and r.get("dataset") != a.dataset:
                continue
            datasets.add(r.get("dataset"))
            lines.append(line if line.endswith("\n") else line + "\n")
    if not lines:
        raise SystemExit(f"{a.results}: no line of method '{a.method}'")
    if len(datasets) > 1:
        raise SystemExit(f"{a.results}: several datasets ({', '.join(sorted(datasets))}); "
                         "give --dataset")
    if a.size >= len(lines):
        raise SystemExit(f"--size {a.size}: must be below the {len(lines)} pairs of the method")

    population, _, _ = report_interval(a.twoview, lines, a.column, a.ci, a.seed)
    rng = np.random.default_rng(a.seed)
    covered, widths, misses = 0, [], []
    for s in range(a.samples):
        pick = rng.choice(len(lines), size=a.size, replace=False)
        value, lo, hi = report_interval(a.twoview, [lines[i] for i in sorted(pick)], a.column,
                                        a.ci, a.seed + 1 + s)
        widths.append(hi - lo)
        if lo <= population <= hi:
            covered += 1
        else:
            misses.append({"sample": s, "value": value, "lo": lo, "hi": hi})
    summary = {
        "results": a.results, "method": a.method, "column": a.column, "ci_percent": a.ci,
        "pairs": len(lines), "population_value": population, "size": a.size,
        "samples": a.samples, "seed": a.seed, "coverage": covered / a.samples,
        "mean_width": float(np.mean(widths)), "misses": misses,
    }
    text = json.dumps(summary, indent=2)
    print(text)
    if a.json:
        pathlib.Path(a.json).write_text(text + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
