"""Trains the match-confidence model on rendered pairs and exports it as TorchScript.

One command makes the data, trains, validates and exports (what `make train-confidence`
runs):

    /usr/bin/python3 learned/confidence/train.py --work build/confidence \\
        --output data/models/confidence_dis.pt --log data/models/confidence_dis.log

Seeded throughout: the same arguments give the same data and the same weights (on the same
torch build and thread count). Training pairs use seeds 0 .. train_pairs - 1, validation pairs
seeds 1000000 ...; no evaluation-set image is used.
"""
import argparse
import json
import os
import platform
import subprocess
import sys
import time

import numpy as np
import torch
import torch.nn.functional as F

import dataset
import make_fixture
from metrics import auroc
from model import ConfidenceModel, ConfidenceNet, count_parameters

VAL_FIRST_SEED = 1_000_000


class Batches:
    """Random aligned crops (full- and half-resolution features, labels) of a generated set."""

    def __init__(self, arrays, crop, rng):
        self.full, self.half, self.flags = arrays["full"], arrays["half"], arrays["flags"]
        self.crop, self.rng = crop, rng

    def sample(self, n):
        N, _, H, W = self.full.shape
        c = self.crop
        full, half, lab = [], [], []
        for _ in range(n):
            i = int(self.rng.integers(N))
            y = 8 * int(self.rng.integers((H - c) // 8 + 1))
            x = 8 * int(self.rng.integers((W - c) // 8 + 1))
            full.append(np.asarray(self.full[i, :, y:y + c, x:x + c], np.float32))
            half.append(np.asarray(self.half[i, :, y // 2:(y + c) // 2, x // 2:(x + c) // 2], np.float32))
            lab.append(np.asarray(self.flags[i, y:y + c, x:x + c] & dataset.CORRECT, np.float32))
        t = lambda a: torch.from_numpy(np.stack(a))  # noqa: E731
        return t(full), t(half), t(lab)[:, None]


def train_steps(net, batches, steps, lr, batch_size, log=None, log_every=100):
    """Adam with a cosine learning-rate decay on binary cross-entropy; returns the losses."""
    opt = torch.optim.Adam(net.parameters(), lr=lr)
    sched = torch.optim.lr_scheduler.LambdaLR(
        opt, lambda s: 0.5 * (1 + np.cos(np.pi * min(s, steps) / max(steps, 1))))
    losses = []
    net.train()
    t0 = time.time()
    for step in range(steps):
        full, half, lab = batches.sample(batch_size)
        loss = F.binary_cross_entropy_with_logits(net(full, half), lab)
        opt.zero_grad()
        loss.backward()
        opt.step()
        sched.step()
        losses.append(float(loss))
        if log and ((step + 1) % log_every == 0 or step + 1 == steps):
            log(f"step {step + 1}/{steps} loss {np.mean(losses[-log_every:]):.4f} "
                f"lr {sched.get_last_lr()[0]:.2e} {time.time() - t0:.0f} s")
    net.eval()
    return losses


def evaluate(net, arrays, max_pairs=None):
    """Validation loss and AUROC of the model and of the forward-backward error alone."""
    full_all, half_all, flags_all = arrays["full"], arrays["half"], arrays["flags"]
    n = len(full_all) if max_pairs is None else min(max_pairs, len(full_all))
    probs, fbs, labs, losses = [], [], [], []
    with torch.no_grad():
        for i in range(n):
            full = torch.from_numpy(np.asarray(full_all[i:i + 1], np.float32))
            half = torch.from_numpy(np.asarray(half_all[i:i + 1], np.float32))
            lab = torch.from_numpy(np.asarray(flags_all[i:i + 1] & dataset.CORRECT, np.float32))
            logit = net(full, half)[:, 0]
            losses.append(float(F.binary_cross_entropy_with_logits(logit, lab)))
            sub = slice(None, None, 7)  # every 7th pixel keeps the AUROC cheap
            probs.append(torch.sigmoid(logit).numpy().ravel()[sub])
            fbs.append(-full[:, 1].numpy().ravel()[sub])  # log1p(fb), negated: higher = better
            labs.append(lab.numpy().ravel()[sub] > 0.5)
    p, fb, y = np.concatenate(probs), np.concatenate(fbs), np.concatenate(labs)
    return {"loss": float(np.mean(losses)), "auroc": auroc(p, y), "auroc_fb": auroc(fb, y),
            "positive_rate": float(y.mean()), "pairs": n}


def export(net, path):
    model = torch.jit.script(ConfidenceModel(net).eval())
    tmp = path + ".tmp"
    model.save(tmp)
    os.replace(tmp, path)
    return model


def load_uptime():
    try:
        return subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()
    except OSError:
        return "unknown"


def ensure_dataset(path, first_seed, count, width, height, jobs, log):
    """Generates the set unless `path` holds one made with the same arguments and code."""
    info_path = os.path.join(path, "info.json")
    if os.path.isfile(info_path):
        with open(info_path) as f:
            info = json.load(f)
        if (info["first_seed"], info["count"], info["width"], info["height"],
                info.get("code")) == (first_seed, count, width, height, dataset.code_version()):
            log(f"dataset {path}: reusing {count} pairs")
            return dataset.load(path)[0]
    dataset.generate(path, first_seed, count, width, height, jobs, log)
    return dataset.load(path)[0]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--work", default="build/confidence", help="folder for the generated data")
    ap.add_argument("--output", default="data/models/confidence_dis.pt")
    ap.add_argument("--log", default="data/models/confidence_dis.log")
    ap.add_argument("--train-pairs", type=int, default=360)
    ap.add_argument("--val-pairs", type=int, default=32)
    ap.add_argument("--width", type=int, default=640)
    ap.add_argument("--height", type=int, default=480)
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--batch", type=int, default=8)
    ap.add_argument("--crop", type=int, default=256)
    ap.add_argument("--lr", type=float, default=2e-3)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--fixture", default="tests/data/confidence",
                    help="folder of the C++/Python agreement fixture ('' = none)")
    ap.add_argument("--jobs", type=int, default=2, help="processes that render the data")
    # One torch thread: on the shared 2-core machine two OpenMP threads made a training step
    # 2.5x slower in wall time and 9x in CPU time (spinning at barriers) than one.
    ap.add_argument("--threads", type=int, default=1, help="torch threads for training")
    a = ap.parse_args(argv)

    os.makedirs(os.path.dirname(os.path.abspath(a.log)), exist_ok=True)
    logf = open(a.log + ".tmp", "w")

    def log(msg):
        line = f"[{time.strftime('%H:%M:%S')}] {msg}"
        print(line, flush=True)
        logf.write(line + "\n")
        logf.flush()

    t0 = time.time()
    log("command: /usr/bin/python3 " + " ".join(sys.argv))
    log(f"torch {torch.__version__}, numpy {np.__version__}, python {platform.python_version()}, "
        f"{os.cpu_count()} cpus; load: {load_uptime()}")
    torch.manual_seed(a.seed)
    torch.set_num_threads(a.threads)
    train = ensure_dataset(os.path.join(a.work, "train"), 0, a.train_pairs, a.width, a.height,
                           a.jobs, log)
    val = ensure_dataset(os.path.join(a.work, "val"), VAL_FIRST_SEED, a.val_pairs, a.width,
                         a.height, a.jobs, log)
    log(f"data ready after {time.time() - t0:.0f} s; load: {load_uptime()}")
    net = ConfidenceNet()
    log(f"parameters: {count_parameters(net)}")
    log(f"before training: {json.dumps(evaluate(net, val, 10))}")
    t1 = time.time()
    train_steps(net, Batches(train, a.crop, np.random.default_rng(a.seed)), a.steps, a.lr,
                a.batch, log)
    log(f"trained in {time.time() - t1:.0f} s; load: {load_uptime()}")
    log(f"validation: {json.dumps(evaluate(net, val))}")
    export(net, a.output)
    log(f"exported {a.output} ({os.path.getsize(a.output)} bytes); total {time.time() - t0:.0f} s")
    if a.fixture:
        make_fixture.write(a.output, a.fixture)
        log(f"C++/Python agreement fixture written to {a.fixture}")
    logf.close()
    os.replace(a.log + ".tmp", a.log)


if __name__ == "__main__":
    sys.exit(main())
