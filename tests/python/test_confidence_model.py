"""The confidence model: exported TorchScript equals the Python module, its features mean what
they say, training lowers the loss, and the AUROC is the Mann-Whitney statistic."""
import numpy as np
import pytest
import torch
import torch.nn.functional as F

import dataset
from metrics import LogisticCalibration, auroc, reliability
from model import ConfidenceFeatures, ConfidenceModel, ConfidenceNet, count_parameters
from train import Batches, train_steps


def inputs(h=40, w=56, seed=0):
    g = torch.Generator().manual_seed(seed)
    gray0 = torch.rand(1, 1, h, w, generator=g) * 255
    gray1 = torch.rand(1, 1, h, w, generator=g) * 255
    fwd = torch.randn(1, 2, h, w, generator=g) * 3
    bwd = torch.randn(1, 2, h, w, generator=g) * 3
    return gray0, gray1, fwd, bwd


def test_scripted_model_matches_python_and_is_small():
    torch.manual_seed(0)
    model = ConfidenceModel(ConfidenceNet()).eval()
    scripted = torch.jit.script(model)
    x = inputs(37, 51)  # sizes that are not multiples of 8
    with torch.no_grad():
        a, b = model(*x), scripted(*x)
    assert a.shape == (1, 1, 37, 51)
    assert torch.allclose(a, b, atol=1e-6)
    assert float(a.min()) >= 0 and float(a.max()) <= 1
    assert count_parameters(model) < 300_000


def test_unknown_flow_gets_probability_zero():
    model = ConfidenceModel(ConfidenceNet()).eval()
    g0, g1, f, b = inputs()
    f[0, :, 5, 7] = float("nan")
    with torch.no_grad():
        p = model(g0, g1, f, b)
    assert p[0, 0, 5, 7] == 0 and torch.isfinite(p).all()


def test_features_of_a_consistent_translation():
    h, w = 32, 48
    ys, xs = torch.meshgrid(torch.arange(h, dtype=torch.float32),
                            torch.arange(w, dtype=torch.float32), indexing="ij")
    gray0 = (100 + 50 * torch.sin(xs / 3) * torch.cos(ys / 4))[None, None]
    # Image 1 = image 0 moved by (2, 1): I1(x + 2, y + 1) = I0(x, y).
    gray1 = (100 + 50 * torch.sin((xs - 2) / 3) * torch.cos((ys - 1) / 4))[None, None]
    fwd = torch.tensor([2.0, 1.0]).view(1, 2, 1, 1).expand(1, 2, h, w).clone()
    bwd = -fwd
    full, half = ConfidenceFeatures()(gray0, gray1, fwd, bwd)
    inner = (slice(None), slice(None), slice(2, h - 4), slice(2, w - 4))
    assert float(full[:, 0:1][inner].max()) < 1e-3       # photometric error
    assert float(full[:, 1:2].max()) < 1e-5              # forward-backward error
    assert float(full[:, 2:3][inner].max()) == 0         # inside image 1
    assert float(full[:, 2, 0, w - 1]) == 1              # x + 2 > w - 0.5: outside
    assert float(half[:, 3:5].abs().max()) < 1e-5        # no flow variation or residual
    # A wrong flow raises the photometric and forward-backward errors.
    full2, _ = ConfidenceFeatures()(gray0, gray1, fwd + 1.5, bwd)
    assert float(full2[:, 0:1][inner].mean()) > 0.5 and float(full2[:, 1:2].min()) > 0.9


def test_training_on_a_tiny_set_lowers_the_loss(tmp_path):
    info = dataset.generate(str(tmp_path), first_seed=3, count=2, width=96, height=64, jobs=1,
                            log=lambda *_: None)
    assert info["count"] == 2
    arrays, _ = dataset.load(str(tmp_path))
    torch.manual_seed(0)
    net = ConfidenceNet()
    fixed = Batches(arrays, 64, np.random.default_rng(0)).sample(4)

    class Fixed:  # the same batch every step: the loss must go down
        def sample(self, n):
            return fixed

    with torch.no_grad():
        before = float(F.binary_cross_entropy_with_logits(net(*fixed[:2]), fixed[2]))
    losses = train_steps(net, Fixed(), steps=60, lr=3e-3, batch_size=4)
    with torch.no_grad():
        after = float(F.binary_cross_entropy_with_logits(net(*fixed[:2]), fixed[2]))
    assert losses[0] == pytest.approx(before, rel=1e-5)
    assert after < 0.7 * before


def test_gradients_match_finite_differences():
    torch.manual_seed(1)
    net = ConfidenceNet(hidden=4).double()
    full = torch.rand(1, 3, 16, 16, dtype=torch.float64)
    half = torch.rand(1, 5, 8, 8, dtype=torch.float64, requires_grad=True)
    assert torch.autograd.gradcheck(lambda h: net(full, h).sum(), (half,), eps=1e-6, atol=1e-5)


def test_auroc_reliability_and_calibration():
    y = np.array([1, 1, 0, 0], bool)
    assert auroc([4, 3, 2, 1], y) == 1.0
    assert auroc([1, 2, 3, 4], y) == 0.0
    assert auroc([1, 1, 1, 1], y) == 0.5
    # One of the four (positive, negative) pairs is misordered.
    assert auroc([4, 2, 3, 1], y) == 0.75
    rows, ece = reliability(np.array([0.05, 0.05, 0.95, 0.95]), np.array([0, 0, 1, 1], bool))
    assert rows[0]["count"] == 2 and rows[9]["observed"] == 1.0 and abs(ece - 0.05) < 1e-12
    rng = np.random.default_rng(0)
    x = rng.normal(size=20000)
    lab = rng.random(20000) < 1 / (1 + np.exp(-(2.0 * x - 0.5)))
    cal = LogisticCalibration().fit(x, lab)
    assert abs(cal.a - 2.0) < 0.1 and abs(cal.b + 0.5) < 0.1
