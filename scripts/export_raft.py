#!/usr/bin/python3
"""Exports torchvision's RAFT as a TorchScript flow model for `--matcher torchscript:MODEL.pt`
and twoview.compute_flow / twoview.pose(matcher=...). The plug-in calls the model as
model(image0, image1) on 1 x 3 x H x W float RGB in [0, 255], padded (edge replicated) at the
bottom and right to a multiple of 8, and reads the last tensor of a list or tuple of flows
(RAFT returns one per update) as 1 x 2 x H x W pixels. RAFT wants its input in [-1, 1]: the
wrapper below does that conversion inside the scripted module. The same wrapper exports your
own trained network: load its weights (--weights, a state dict) before scripting.

usage: scripts/export_raft.py OUT.pt [--model raft_small|raft_large] [--weights STATE.pth]
                              [--updates 12] [--seed 0]
Without --weights the weights are random (torchvision ships the architecture, not the
weights, in Debian): the model then runs but its flow is meaningless.
Needs python3-torchvision.
"""
import argparse
import sys

import torch
from torchvision.models import optical_flow


class RaftForTwoview(torch.nn.Module):
    """RAFT on the plug-in's input convention: RGB in [0, 255] -> [-1, 1]."""

    def __init__(self, raft: torch.nn.Module, updates: int):
        super().__init__()
        self.raft = raft
        self.updates = updates

    def forward(self, image0: torch.Tensor, image1: torch.Tensor):
        return self.raft(image0 / 127.5 - 1.0, image1 / 127.5 - 1.0,
                         num_flow_updates=self.updates)


def export(out, model="raft_small", weights=None, updates=12, seed=0):
    torch.manual_seed(seed)
    raft = getattr(optical_flow, model)(weights=None)
    if weights:
        raft.load_state_dict(torch.load(weights, map_location="cpu"))
    scripted = torch.jit.script(RaftForTwoview(raft.eval(), updates).eval())
    scripted.save(out)
    return scripted


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out")
    ap.add_argument("--model", default="raft_small", choices=["raft_small", "raft_large"])
    ap.add_argument("--weights", help="state dict of the model (torch.save(model.state_dict()))")
    ap.add_argument("--updates", type=int, default=12, help="RAFT's iterative flow updates")
    ap.add_argument("--seed", type=int, default=0, help="of the random weights")
    a = ap.parse_args(argv)
    export(a.out, a.model, a.weights, a.updates, a.seed)
    print(f"wrote {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
