"""Writes tests/data/confidence/: a small rendered pair, its DIS-medium flows and the shipped
model's output on them in Python, which tests/learned/test_learned_confidence_torch.cc compares
with the C++ inference (train.py runs this after every export).

    /usr/bin/python3 learned/confidence/make_fixture.py --model data/models/confidence_dis.pt
"""
import argparse
import os
import sys

import cv2
import numpy as np
import torch

from dataset import dis_flows, to_tensors
from render import render_pair

SEED, WIDTH, HEIGHT = 31337, 76, 52  # neither side a multiple of 8


def write(model_path, out_dir):
    os.makedirs(out_dir, exist_ok=True)
    pair = render_pair(SEED, WIDTH, HEIGHT)
    fwd, bwd = dis_flows(pair["image0"], pair["image1"])
    fwd[3, 5] = np.nan  # an unknown flow value must give probability 0
    model = torch.jit.load(model_path).eval()
    with torch.no_grad():
        prob = model(*to_tensors(pair["image0"], pair["image1"], fwd, bwd))[0, 0].numpy()
    cv2.imwrite(os.path.join(out_dir, "image0.png"), pair["image0"])
    cv2.imwrite(os.path.join(out_dir, "image1.png"), pair["image1"])
    np.save(os.path.join(out_dir, "forward.npy"), fwd.astype(np.float32))
    np.save(os.path.join(out_dir, "backward.npy"), bwd.astype(np.float32))
    np.save(os.path.join(out_dir, "expected.npy"), prob.astype(np.float32))
    return prob


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--model", default="data/models/confidence_dis.pt")
    ap.add_argument("--out", default="tests/data/confidence")
    a = ap.parse_args(argv)
    torch.set_num_threads(1)
    prob = write(a.model, a.out)
    print(f"{a.out}: {prob.shape[1]}x{prob.shape[0]}, probability mean {prob.mean():.4f}")


if __name__ == "__main__":
    sys.exit(main())
