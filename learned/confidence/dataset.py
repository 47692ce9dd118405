"""Training examples: rendered pairs, their DIS-medium flows, the model's features and labels.

One example per seed: render_pair(seed) -> forward and backward DIS-medium flow
(cv2.DISOpticalFlow_create(2), the library and preset of twoview's `dis` matcher) -> the
features of model.ConfidenceFeatures -> label = |forward - true flow| < 1 px.

A set of examples is stored as two float16 memory-mapped arrays (full- and half-resolution
features) and one uint8 array of per-pixel flags (bit 0: the flow is within 1 px, bit 1: the
point is visible in image 1), with a JSON file describing it:

    /usr/bin/python3 learned/confidence/dataset.py --out build/confidence/train \\
        --first-seed 0 --count 400 --jobs 2
"""
import argparse
import hashlib
import json
import multiprocessing
import os
import sys
import time

import cv2
import numpy as np
import torch

from model import FULL_FEATURES, HALF_FEATURES, ConfidenceFeatures
from render import render_pair

CORRECT, VISIBLE = 1, 2
THRESHOLD_PX = 1.0


def code_version():
    """Hash of the files that determine a generated set (renderer, features, labels)."""
    h = hashlib.sha256()
    here = os.path.dirname(os.path.abspath(__file__))
    for name in ("render.py", "scene.py", "textures.py", "model.py", "dataset.py"):
        with open(os.path.join(here, name), "rb") as f:
            h.update(f.read())
    return h.hexdigest()[:16]


def dis_flows(image0, image1):
    """Forward and backward DIS-medium flows (H x W x 2 float32) of two 8-bit gray images."""
    dis = cv2.DISOpticalFlow_create(cv2.DISOPTICAL_FLOW_PRESET_MEDIUM)
    return dis.calc(image0, image1, None), dis.calc(image1, image0, None)


def to_tensors(image0, image1, forward, backward):
    """The exported module's inputs: 1 x 1 x H x W gray levels and 1 x 2 x H x W flows."""
    g = lambda im: torch.from_numpy(np.ascontiguousarray(im, np.float32))[None, None]  # noqa
    f = lambda fl: torch.from_numpy(np.ascontiguousarray(fl.transpose(2, 0, 1), np.float32))[None]  # noqa
    return g(image0), g(image1), f(forward), f(backward)


_FEATURES = ConfidenceFeatures()


def make_example(seed, width, height):
    pair = render_pair(seed, width, height)
    fwd, bwd = dis_flows(pair["image0"], pair["image1"])
    with torch.no_grad():
        full, half = _FEATURES(*to_tensors(pair["image0"], pair["image1"], fwd, bwd))
    err = np.linalg.norm(fwd - pair["flow"], axis=2)
    flags = (err < THRESHOLD_PX).astype(np.uint8) * CORRECT
    flags |= pair["visible"].astype(np.uint8) * VISIBLE
    return (full[0].numpy().astype(np.float16), half[0].numpy().astype(np.float16), flags,
            {"seed": seed, "kind": pair["kind"], "epe": float(err.mean()),
             "correct": float((flags & CORRECT).mean()), "visible": float(pair["visible"].mean())})


def _worker_init():
    torch.set_num_threads(1)
    cv2.setNumThreads(1)


def _job(args):
    return make_example(*args)


def generate(out, first_seed, count, width, height, jobs, log=print):
    """Writes `count` examples (seeds first_seed ...) under directory `out`."""
    os.makedirs(out, exist_ok=True)
    hh, hw = (height + 7) // 8 * 4, (width + 7) // 8 * 4
    full = np.lib.format.open_memmap(os.path.join(out, "full.npy"), "w+", np.float16,
                                     (count, len(FULL_FEATURES), height, width))
    half = np.lib.format.open_memmap(os.path.join(out, "half.npy"), "w+", np.float16,
                                     (count, len(HALF_FEATURES), hh, hw))
    flags = np.lib.format.open_memmap(os.path.join(out, "flags.npy"), "w+", np.uint8,
                                      (count, height, width))
    meta = []
    t0 = time.time()
    args = [(first_seed + i, width, height) for i in range(count)]
    def store(results):
        for i, (f, h, fl, m) in enumerate(results):
            full[i], half[i], flags[i] = f, h, fl
            meta.append(m)
            if (i + 1) % max(1, count // 10) == 0 or i + 1 == count:
                log(f"dataset {out}: {i + 1}/{count} pairs, {time.time() - t0:.0f} s")

    if jobs <= 1:  # in this process (no fork after torch has started its threads)
        store(map(_job, args))
    else:
        with multiprocessing.get_context("fork").Pool(jobs, _worker_init) as pool:
            store(pool.imap(_job, args))
    full.flush(), half.flush(), flags.flush()
    info = {"first_seed": first_seed, "count": count, "width": width, "height": height,
            "full_features": FULL_FEATURES, "half_features": HALF_FEATURES,
            "threshold_px": THRESHOLD_PX, "code": code_version(),
            "seconds": time.time() - t0, "pairs": meta}
    with open(os.path.join(out, "info.json"), "w") as fh:
        json.dump(info, fh, indent=1)
    return info


def load(out):
    """The arrays of a generated set (memory-mapped) and its info."""
    with open(os.path.join(out, "info.json")) as fh:
        info = json.load(fh)
    arrays = {k: np.load(os.path.join(out, k + ".npy"), mmap_mode="r")
              for k in ("full", "half", "flags")}
    return arrays, info


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", required=True)
    ap.add_argument("--first-seed", type=int, default=0)
    ap.add_argument("--count", type=int, default=100)
    ap.add_argument("--width", type=int, default=640)
    ap.add_argument("--height", type=int, default=480)
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args(argv)
    info = generate(a.out, a.first_seed, a.count, a.width, a.height, a.jobs)
    pairs = info["pairs"]
    print(json.dumps({"seconds": round(info["seconds"], 1),
                      "correct": float(np.mean([p["correct"] for p in pairs])),
                      "epe": float(np.mean([p["epe"] for p in pairs]))}))


if __name__ == "__main__":
    sys.exit(main())
