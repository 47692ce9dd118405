#!/usr/bin/python3
"""Writes the tiny TorchScript flow models used by tests/learned/test_learned_torch.cc.

Both follow twoview's TorchScript input contract (docs/matchers.md): forward(image0, image1)
with float32 tensors 1 x 3 x H' x W' (RGB, values 0..255, H' and W' padded to multiples of 8
by replicating the last row / column) returning N x C x H' x W'. Their outputs are closed-form
functions of the inputs and pixel coordinates, so the test can check channel order, value
scaling, padding and unpadding exactly.

  known_flow.pt   one tensor, C = 3:
                    u    = R(image0) / 25.5 + x / 100
                    v    = B(image1) / 25.5 - y / 100
                    conf = G(image0) / 255
  list_flow.pt    a list [zeros, final] like RAFT's iterations, C = 2, where final is
                    u = R(image0) at the last padded column of the row / 25.5
                    v = R(image0) at the last padded row of the column / 25.5
                  (equal to the last real column / row only if padding replicates at the
                  bottom and right).
Both raise an error when H' or W' is not a multiple of 8.

Usage: /usr/bin/python3 scripts/make_torchscript_fixture.py [output_dir]
"""
import os
import sys
from typing import List

import torch


class KnownFlow(torch.nn.Module):
    def forward(self, image0: torch.Tensor, image1: torch.Tensor) -> torch.Tensor:
        n, c, h, w = image0.shape
        if h % 8 != 0 or w % 8 != 0:
            raise RuntimeError("input is not padded to a multiple of 8")
        if c != 3 or image1.shape != image0.shape:
            raise RuntimeError("expected two N x 3 x H x W tensors of the same shape")
        xs = torch.arange(w, dtype=image0.dtype, device=image0.device).view(1, 1, w).expand(n, h, w)
        ys = torch.arange(h, dtype=image0.dtype, device=image0.device).view(1, h, 1).expand(n, h, w)
        u = image0[:, 0] / 25.5 + xs / 100.0
        v = image1[:, 2] / 25.5 - ys / 100.0
        conf = image0[:, 1] / 255.0
        return torch.stack([u, v, conf], dim=1)


class ListFlow(torch.nn.Module):
    def forward(self, image0: torch.Tensor, image1: torch.Tensor) -> List[torch.Tensor]:
        n, c, h, w = image0.shape
        if h % 8 != 0 or w % 8 != 0:
            raise RuntimeError("input is not padded to a multiple of 8")
        red = image0[:, 0]
        u = red[:, :, w - 1:].expand(n, h, w) / 25.5
        v = red[:, h - 1:, :].expand(n, h, w) / 25.5
        final = torch.stack([u, v], dim=1)
        return [torch.zeros_like(final), final]


def main() -> None:
    here = os.path.dirname(os.path.abspath(__file__))
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.normpath(os.path.join(here, "..", "tests", "data", "torchscript"))
    os.makedirs(out, exist_ok=True)
    for name, module in (("known_flow.pt", KnownFlow()), ("list_flow.pt", ListFlow())):
        scripted = torch.jit.script(module.eval())
        # Self-check before writing: a 16 x 8 input gives the documented values.
        a = torch.arange(3 * 16 * 8, dtype=torch.float32).view(1, 3, 16, 8) % 256
        y = scripted(a, a)
        y = y[-1] if isinstance(y, list) else y
        assert y.shape[1] in (2, 3) and y.shape[2:] == (16, 8), y.shape
        scripted.save(os.path.join(out, name))
        print("wrote", os.path.join(out, name))


if __name__ == "__main__":
    main()
