#!/usr/bin/python3
"""A small baseline study from Python: our estimator against OpenCV's findEssentialMat
baselines on a few pairs, run by the study runner, summarised as a table and plotted as a
cumulative pose-error curve with matplotlib.

    PYTHONPATH=build/python /usr/bin/python3 examples/baseline_study.py [OUT_DIR]

The pairs: the shipped TUM pair (data/sample/tum_fr3) as a `list` dataset. Point `DATASETS`
at your own data (any type of twoview.datasets(): tum, kitti, pairs, strecha, ...) for a real
study. Writes OUT_DIR/study.yaml, OUT_DIR/results.jsonl, OUT_DIR/errors.png.
"""
import pathlib
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import twoview  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]
SAMPLE = ROOT / "data" / "sample" / "tum_fr3"
METHODS = [
    "{name: ours, matcher: dis, mask: sift+fb}",
    "{name: ours-dog, matcher: dis, mask: dog+fb}",
    "{name: opencv-ransac, baseline: opencv-ransac, matcher: sift}",
    "{name: opencv-magsac, baseline: opencv-magsac, matcher: sift}",
]


def write_config(out):
    T = " ".join((SAMPLE / "T_0to1.txt").read_text().split())
    fx_fy_cx_cy = (SAMPLE / "intrinsics.txt").read_text().strip().replace(",", " ")
    (out / "pairs.txt").write_text(f"rgb0.png rgb1.png {fx_fy_cx_cy} {T}\n")
    config = out / "study.yaml"
    config.write_text(
        "name: baseline_example\n"
        "datasets:\n"
        f"  - {{name: tum-sample, type: list, path: {out / 'pairs.txt'}, images: {SAMPLE}}}\n"
        "methods:\n" + "".join(f"  - {m}\n" for m in METHODS))
    return config


def plot(lines, path):
    fig, ax = plt.subplots(figsize=(5, 3.5))
    for method in dict.fromkeys(l["method"] for l in lines):
        # SuperGlue's pair error (max of R and t errors); failures count as 180 deg
        errors = np.sort([l["errors"]["pose_deg"] if l["status"] == "ok" and "errors" in l else 180.0
                          for l in lines if l["method"] == method])
        ax.step(np.concatenate([[0], errors]), np.arange(len(errors) + 1) / len(errors), where="post", label=method)
    ax.set_xlabel("pose error (deg)")
    ax.set_ylabel("fraction of pairs")
    ax.set_xlim(0, 10)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=100)


def main(out):
    out.mkdir(parents=True, exist_ok=True)
    config = write_config(out)
    results = out / "results.jsonl"
    results.unlink(missing_ok=True)
    summary = twoview.run_study(config, results, jobs=2)
    print(f"ran {summary.ran} jobs, {summary.not_ok} not ok, {summary.errors} errors")
    print(twoview.report(results))
    lines = twoview.read_results(results)
    plot(lines, out / "errors.png")
    print(f"plot: {out / 'errors.png'}")
    return 0 if summary.errors == 0 and summary.ran == len(METHODS) else 1


if __name__ == "__main__":
    sys.exit(main(pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else pathlib.Path(tempfile.mkdtemp())))
