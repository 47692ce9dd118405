#!/usr/bin/python3
"""Writes two tiny TorchScript depth models for tests/learned/test_depth_io.cc (the contract of
docs/depth.md): const_depth.pt returns, for every pixel, the middle hypothesis as a
1 x 1 x H x W depth map at half resolution; cost_volume.pt returns a 1 x L x H x W cost volume
|l - L/4| (its minimum at hypothesis L/4)."""
import torch


class ConstDepth(torch.nn.Module):
    def forward(self, image0, image1, K0, K1, R, t, hypotheses):
        h, w = image0.shape[2] // 2, image0.shape[3] // 2
        d = hypotheses[0, hypotheses.shape[1] // 2]
        return torch.ones(1, 1, h, w) * d


class CostVolume(torch.nn.Module):
    def forward(self, image0, image1, K0, K1, R, t, hypotheses):
        L = hypotheses.shape[1]
        h, w = image0.shape[2], image0.shape[3]
        idx = torch.arange(L, dtype=torch.float32).view(1, L, 1, 1)
        return (idx - float(L // 4)).abs().expand(1, L, h, w).contiguous()


torch.jit.script(ConstDepth()).save("const_depth.pt")
torch.jit.script(CostVolume()).save("cost_volume.pt")
