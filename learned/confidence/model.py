"""The match-confidence model: cheap per-pixel features of a flow and a small CNN over them.

The exported TorchScript module (`ConfidenceModel`) takes only raw tensors, so that Python and
C++ compute the same thing:

    forward(gray0, gray1, forward, backward) -> probability
      gray0, gray1   1 x 1 x H x W float32, gray levels 0..255 (OpenCV's BGR2GRAY)
      forward        1 x 2 x H x W float32, flow image 0 -> 1 in pixels (u, v); NaN = unknown
      backward       1 x 2 x H x W float32, flow image 1 -> 0
      probability    1 x 1 x H x W float32 in [0, 1]: P(|forward - true flow| < 1 px);
                     0 where the forward flow is unknown

Any H, W >= 8 works (the features are padded to a multiple of 8 inside and cropped back).
"""
from typing import List, Tuple

import torch
import torch.nn.functional as F
from torch import nn

FULL_FEATURES = ["photo", "fb", "outside"]  # per pixel, at full resolution
HALF_FEATURES = ["photo", "fb", "outside", "flow_variation", "flow_residual"]  # 2x2 means


def _pad8(x: torch.Tensor) -> torch.Tensor:
    """Replicate the last rows / columns up to a multiple of 8 (no copy when already one)."""
    h, w = x.shape[2], x.shape[3]
    hp, wp = (h + 7) // 8 * 8, (w + 7) // 8 * 8
    if hp == h and wp == w:
        return x
    return F.pad(x, [0, wp - w, 0, hp - h], mode="replicate")


def _box3(x: torch.Tensor) -> torch.Tensor:
    """3 x 3 mean with replicated borders, as two 3-tap sums (cheaper than avg_pool2d)."""
    p = F.pad(x, [1, 1, 1, 1], mode="replicate")
    r = p[:, :, :, :-2] + p[:, :, :, 1:-1] + p[:, :, :, 2:]
    return (r[:, :, :-2] + r[:, :, 1:-1] + r[:, :, 2:]) * (1.0 / 9.0)


def _half(x: torch.Tensor) -> torch.Tensor:
    """Means of 2 x 2 blocks (x padded to a multiple of 8 first); strided sums are about 2.5x
    faster than avg_pool2d here."""
    x = _pad8(x)
    return (x[:, :, 0::2, 0::2] + x[:, :, 1::2, 0::2] + x[:, :, 0::2, 1::2] +
            x[:, :, 1::2, 1::2]) * 0.25


def _mag(v: torch.Tensor) -> torch.Tensor:
    """Length of 2-vectors stored as channels 0, 1 (torch.norm over dim 1 is slow)."""
    return torch.sqrt(v[:, 0:1] * v[:, 0:1] + v[:, 1:2] * v[:, 1:2])


def _grad_mag(x: torch.Tensor) -> torch.Tensor:
    p = F.pad(x, [1, 1, 1, 1], mode="replicate")
    gx = 0.5 * (p[:, :, 1:-1, 2:] - p[:, :, 1:-1, :-2])
    gy = 0.5 * (p[:, :, 2:, 1:-1] - p[:, :, :-2, 1:-1])
    return torch.sqrt(gx * gx + gy * gy)


class ConfidenceFeatures(nn.Module):
    """Cheap per-pixel features (no parameters) that describe how consistent the flow is,
    not what the scene looks like (image statistics such as gradient strength or intensity
    encode priors of the training scenes and did not transfer to real images; docs/learned.md).
    Errors are log1p-compressed pixels or gray levels. Returns (full, half):
      full: photometric error |I0(p) - I1(p + f(p))|, forward-backward error
            |f(p) + b(p + f(p))|, and whether p + f(p) leaves image 1, per pixel;
      half: those averaged over 2 x 2 blocks, plus the local flow variation (|grad u| +
            |grad v|) and the flow's residual to its 3 x 3 mean, computed on the 2 x 2-averaged
            flow (height and width padded to a multiple of 8 by replication first)."""

    def forward(self, gray0: torch.Tensor, gray1: torch.Tensor, forward: torch.Tensor,
                backward: torch.Tensor) -> Tuple[torch.Tensor, torch.Tensor]:
        h, w = gray0.shape[2], gray0.shape[3]
        fwd = torch.nan_to_num(forward, nan=0.0, posinf=0.0, neginf=0.0)
        bwd = torch.nan_to_num(backward, nan=0.0, posinf=0.0, neginf=0.0)
        # grid_sample's normalized coordinates (align_corners=True: -1 and 1 are the centres
        # of the first and last pixels).
        gx = torch.linspace(-1.0, 1.0, w, dtype=gray0.dtype, device=gray0.device).view(1, 1, w)
        gy = torch.linspace(-1.0, 1.0, h, dtype=gray0.dtype, device=gray0.device).view(1, h, 1)
        grid = torch.stack([gx + fwd[:, 0] * (2.0 / (w - 1)), gy + fwd[:, 1] * (2.0 / (h - 1))], 3)
        s = F.grid_sample(torch.cat([gray1, bwd], 1), grid, mode="bilinear",
                          padding_mode="border", align_corners=True)
        photo = torch.abs(gray0 - s[:, 0:1])
        fb = _mag(fwd + s[:, 1:3])
        # Half a pixel beyond the first / last pixel centre, in grid units.
        lim = torch.tensor([1.0 + 1.0 / (w - 1), 1.0 + 1.0 / (h - 1)], dtype=gray0.dtype,
                           device=gray0.device)
        outside = (grid.abs() > lim).any(dim=3).unsqueeze(1)
        full = torch.cat([torch.log1p(photo), torch.log1p(fb), outside.to(gray0.dtype)], 1)

        half_full = _half(full)
        f = _half(fwd)
        variation = _grad_mag(f[:, 0:1]) + _grad_mag(f[:, 1:2])
        residual = _mag(f - _box3(f))
        return full, torch.cat([half_full, torch.log1p(variation), torch.log1p(residual)], 1)


class ConfidenceNet(nn.Module):
    """Features -> logits at full resolution: a small CNN on the half-resolution features (two
    3 x 3 convolutions of `hidden` channels, a receptive field of about 12 image pixels; 8
    channels cost 4 ms less than 16 at 640 x 480) gives a logit that is
    upsampled bilinearly, and a per-pixel linear term of the full-resolution features adds the
    detail at each pixel. The context is kept small on purpose: a variant with 1/8-resolution
    dilated context (250 px) fitted the rendered scenes better but ranked real Middlebury
    pixels worse than the forward-backward error alone (docs/learned.md)."""

    def __init__(self, hidden: int = 8):
        super().__init__()
        c = len(HALF_FEATURES)
        self.body = nn.Sequential(nn.Conv2d(c, hidden, 3, 1, 1), nn.ReLU(inplace=True),
                                  nn.Conv2d(hidden, hidden, 3, 1, 1), nn.ReLU(inplace=True),
                                  nn.Conv2d(hidden, 1, 1))
        self.full_pixel = nn.Conv2d(len(FULL_FEATURES), 1, 1)

    def forward(self, full: torch.Tensor, half: torch.Tensor) -> torch.Tensor:
        h, w = full.shape[2], full.shape[3]
        up = F.interpolate(self.body(half), scale_factor=2.0, mode="bilinear", align_corners=False)
        return up[:, :, :h, :w] + self.full_pixel(full)


class ConfidenceModel(nn.Module):
    """The exported module: raw tensors in, probability out (see the module docstring)."""

    def __init__(self, net: ConfidenceNet):
        super().__init__()
        self.features = ConfidenceFeatures()
        self.net = net

    def forward(self, gray0: torch.Tensor, gray1: torch.Tensor, forward: torch.Tensor,
                backward: torch.Tensor) -> torch.Tensor:
        # Known where u and v are finite: (u + v) - (u + v) is 0 there and NaN otherwise (one
        # pass cheaper than isfinite().all()).
        s = forward[:, 0:1] + forward[:, 1:2]
        known = (s - s) == 0
        full, half = self.features(gray0, gray1, forward, backward)
        p = torch.sigmoid(self.net(full, half))
        return torch.where(known, p, torch.zeros_like(p))


def count_parameters(module: nn.Module) -> int:
    return sum(p.numel() for p in module.parameters())
