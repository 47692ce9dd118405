"""The learned confidence as a predictor of flow error on real ground truth.

For each set (Middlebury flow pairs, TUM RGB-D clip pairs; rendered validation pairs and two
Middlebury stereo pairs, tsukuba and teddy, that were used to check design choices, as
references) it computes the DIS-medium forward and backward flows, the exported model's
probability and three classical predictors, and reports AUROC for the label
|flow - ground truth| < 1 px (pooled over all pixels with ground truth) and reliability
(expected calibration error, 10 bins). The classical predictors, as errors (lower = better):

  fb          |f(p) + b(p + f(p))|, b the backward flow (bilinear)
  photometric |I0(p) - I1(p + f(p))| (bilinear, gray levels)
  residual    |f(p) - median5x5(f)(p)| (per-component 5 x 5 median: a local flow residual)

For the reliability comparison each classical predictor is turned into a probability by a
logistic fit on log1p(error) over the rendered validation pairs (never on the real sets).

    /usr/bin/python3 learned/confidence/evaluate.py --model data/models/confidence_dis.pt \\
        --data ../shared/data --json docs/learned_eval.json --plot docs/images/learned_reliability.png
"""
import argparse
import json
import os
import sys

import cv2
import numpy as np
import torch

import realdata
from dataset import dis_flows, to_tensors
from metrics import LogisticCalibration, auroc, reliability
from render import render_pair
from train import VAL_FIRST_SEED

PREDICTORS = ("learned", "fb", "photometric", "residual")


def classical_errors(image0, image1, fwd, bwd):
    h, w = image0.shape
    ys, xs = np.mgrid[0:h, 0:w].astype(np.float32)
    mx, my = xs + fwd[..., 0], ys + fwd[..., 1]
    b_at = cv2.remap(bwd, mx, my, cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)
    i1_at = cv2.remap(image1.astype(np.float32), mx, my, cv2.INTER_LINEAR,
                      borderMode=cv2.BORDER_REPLICATE)
    med = np.stack([cv2.medianBlur(np.ascontiguousarray(fwd[..., k]), 5) for k in (0, 1)], -1)
    return {"fb": np.linalg.norm(fwd + b_at, axis=2),
            "photometric": np.abs(image0.astype(np.float32) - i1_at),
            "residual": np.linalg.norm(fwd - med, axis=2)}


def predict(model, image0, image1, fwd, bwd):
    with torch.no_grad():
        return model(*to_tensors(image0, image1, fwd, bwd))[0, 0].numpy()


def collect(model, pairs, stride=1):
    """Per predictor the scores (higher = more likely correct) and the labels, pooled."""
    scores = {k: [] for k in PREDICTORS}
    errors = {k: [] for k in PREDICTORS[1:]}
    labels, names, per_pair = [], [], []
    for ex in pairs:
        fwd, bwd = dis_flows(ex["image0"], ex["image1"])
        known = ex["known"]
        err = np.linalg.norm(fwd - ex["gt"], axis=2)
        lab = (err < 1.0)[known][::stride]
        prob = predict(model, ex["image0"], ex["image1"], fwd, bwd)[known][::stride]
        cl = classical_errors(ex["image0"], ex["image1"], fwd, bwd)
        scores["learned"].append(prob)
        row = {"pair": ex["name"], "pixels": int(lab.size), "correct": float(lab.mean()),
               "epe": float(err[known].mean()), "auroc_learned": auroc(prob, lab)}
        for k, e in cl.items():
            scores[k].append(-e[known][::stride])
            errors[k].append(e[known][::stride])
            row["auroc_" + k] = auroc(-e[known][::stride], lab)
        labels.append(lab)
        names.append(ex["name"])
        per_pair.append(row)
    cat = lambda d: {k: np.concatenate(v) for k, v in d.items()}  # noqa: E731
    return cat(scores), cat(errors), np.concatenate(labels), per_pair


def synthetic_pairs(count, width, height):
    for i in range(count):
        p = render_pair(VAL_FIRST_SEED + i, width, height)
        yield {"name": f"seed{VAL_FIRST_SEED + i}", "image0": p["image0"], "image1": p["image1"],
               "gt": p["flow"], "known": np.ones(p["flow"].shape[:2], bool)}


def summarize(name, scores, errors, labels, per_pair, calib):
    out = {"set": name, "pairs": len(per_pair), "pixels": int(labels.size),
           "correct_rate": float(labels.mean()), "auroc": {}, "ece": {}, "reliability": {},
           "per_pair": per_pair}
    for k in PREDICTORS:
        out["auroc"][k] = auroc(scores[k], labels)
        prob = scores[k] if k == "learned" else calib[k](np.log1p(errors[k]))
        rows, ece = reliability(prob, labels)
        out["ece"][k], out["reliability"][k] = ece, rows
    return out


def plot(results, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    cols = 2
    rows = (len(results) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(5.2 * cols, 4.6 * rows), squeeze=False)
    for ax in axes.ravel()[len(results):]:
        ax.axis("off")
    for ax, res in zip(axes.ravel(), results):
        ax.plot([0, 1], [0, 1], color="0.7", lw=1)
        for k in PREDICTORS:
            rows = [r for r in res["reliability"][k] if r["count"] > 0]
            ax.plot([r["predicted"] for r in rows], [r["observed"] for r in rows], marker="o",
                    ms=3, label=f"{k} (AUROC {res['auroc'][k]:.3f}, ECE {res['ece'][k]:.3f})")
        ax.set_title(f"{res['set']} ({res['pairs']} pairs)")
        ax.set_xlabel("predicted P(error < 1 px)")
        ax.set_ylabel("observed rate")
        ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path, dpi=110)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--model", default="data/models/confidence_dis.pt")
    ap.add_argument("--data", default="../shared/data")
    ap.add_argument("--synthetic", type=int, default=12, help="rendered validation pairs")
    ap.add_argument("--json", help="write the results here")
    ap.add_argument("--plot", help="write the reliability diagrams here (.png)")
    a = ap.parse_args(argv)
    torch.set_num_threads(1)
    model = torch.jit.load(a.model).eval()
    syn = collect(model, synthetic_pairs(a.synthetic, 640, 480), stride=5)
    calib = {k: LogisticCalibration().fit(np.log1p(syn[1][k]), syn[2]) for k in PREDICTORS[1:]}
    results = [summarize("rendered (validation seeds)", *syn, calib)]
    st = collect(model, realdata.middlebury_stereo(os.path.join(a.data, "middlebury_stereo")))
    results.append(summarize("Middlebury stereo (design check)", *st, calib))
    mb = collect(model, realdata.middlebury_flow(os.path.join(a.data, "middlebury_flow")))
    results.append(summarize("Middlebury flow", *mb, calib))
    tum_dir = os.path.join(a.data, "tum_fr3_long_office_household", "clip_30hz_rgbd")
    tum = collect(model, realdata.tum_clip(tum_dir))
    results.append(summarize("TUM fr3 clip", *tum, calib))
    for r in results:
        print(f"{r['set']:34s} pairs {r['pairs']:3d} correct {r['correct_rate']:.3f}  " +
              "  ".join(f"{k} {r['auroc'][k]:.4f}/{r['ece'][k]:.3f}" for k in PREDICTORS))
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"model": a.model, "calibration": {k: [c.a, c.b] for k, c in calib.items()},
                       "results": results}, f, indent=1)
    if a.plot:
        plot(results, a.plot)


if __name__ == "__main__":
    sys.exit(main())
