#!/usr/bin/python3
"""Compares two `twoview study` results files row for row (tests/slurm/run_slurm_test.sh).

    compare_results.py MERGED.jsonl LOCAL.jsonl [--expect-rows N]

Rows are matched by their key (dataset, pair, method), not by position: the order of the lines
depends on which worker finished first. Both files must hold the same keys, each once, and
every row must be equal to its partner in every field except the wall-clock times, which no
two runs share:
    time_ms      the job's wall time (top level)
    timings_ms   the per-stage wall times (matcher, mask, ransac, ...; top level)
Everything else is compared exactly, floats included (status, detail, params, errors,
cam1_from_cam0, num_matches, num_inliers, ransac_iterations, counts, resolved, ...): the same
job with the same seed gives the same numbers whatever shard or process ran it.
Exit status 0 when the files agree, 1 otherwise (with the first differences).
"""

import argparse
import collections
import json
import sys

IGNORED = ("time_ms", "timings_ms")


def load(path):
    rows = {}
    with open(path, encoding="utf-8") as f:
        for number, text in enumerate(f, 1):
            if not text.endswith("\n"):
                sys.exit(f"{path}:{number}: last line has no newline (a cut-off write)")
            try:
                row = json.loads(text)
            except json.JSONDecodeError as e:
                sys.exit(f"{path}:{number}: not a JSON line ({e})")
            try:
                key = (row["dataset"], row["pair"], row["method"])
            except (KeyError, TypeError):
                sys.exit(f"{path}:{number}: no dataset, pair or method")
            if key in rows:
                sys.exit(f"{path}:{number}: {key} is there twice (lines {rows[key][0]} and {number})")
            rows[key] = (number, row)
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("merged")
    parser.add_argument("local")
    parser.add_argument("--expect-rows", type=int, help="the number of rows both must hold")
    args = parser.parse_args()
    merged, local = load(args.merged), load(args.local)

    problems = []
    only_merged = sorted(set(merged) - set(local))
    only_local = sorted(set(local) - set(merged))
    if only_merged:
        problems.append(f"{len(only_merged)} keys only in {args.merged}, e.g. {only_merged[0]}")
    if only_local:
        problems.append(f"{len(only_local)} keys only in {args.local}, e.g. {only_local[0]}")
    if args.expect_rows is not None and len(local) != args.expect_rows:
        problems.append(f"{args.local} has {len(local)} rows, expected {args.expect_rows}")

    differing = collections.Counter()
    examples = []
    for key in sorted(set(merged) & set(local)):
        (n_a, a), (n_b, b) = merged[key], local[key]
        fields = sorted(
            f for f in set(a) | set(b) if f not in IGNORED and a.get(f, "<absent>") != b.get(f, "<absent>")
        )
        for f in fields:
            differing[f] += 1
        if fields and len(examples) < 5:
            f = fields[0]
            examples.append(
                f"{key}: {', '.join(fields)} differ; {f}: {json.dumps(a.get(f))[:200]} "
                f"({args.merged}:{n_a}) vs {json.dumps(b.get(f))[:200]} ({args.local}:{n_b})"
            )
    if differing:
        problems.append(
            "rows differ in "
            + ", ".join(f"{f} ({n} rows)" for f, n in differing.most_common())
            + "; first ones:\n  "
            + "\n  ".join(examples)
        )

    if problems:
        print("compare_results: the files differ:\n- " + "\n- ".join(problems), file=sys.stderr)
        return 1
    statuses = collections.Counter(row["status"] for _, row in local.values())
    methods = collections.Counter(row["method"] for _, row in local.values())
    print(
        f"compare_results: {len(local)} rows equal row for row (keys, status, detail, params, errors, "
        f"poses, counts; ignored: {', '.join(IGNORED)}); status "
        + ", ".join(f"{s} {n}" for s, n in sorted(statuses.items()))
        + "; methods "
        + ", ".join(f"{m} {n}" for m, n in sorted(methods.items()))
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
