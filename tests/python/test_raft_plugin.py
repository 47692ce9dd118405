"""torchvision's RAFT (random weights: Debian ships the architecture only) exported by
scripts/export_raft.py runs through the TorchScript flow plug-in, and the plug-in feeds it what
it expects: its flow equals the scripted model called here on the same input (RGB in [0, 255],
edge-padded to a multiple of 8, the last of RAFT's flows, cropped back)."""
import importlib.util
import pathlib

import cv2
import numpy as np
import pytest

import support  # noqa: F401  (finds the build tree's module when PYTHONPATH does not)
import twoview
from support import SAMPLE

torch = None  # imported by the fixture once the build is known to run TorchScript models

ROOT = pathlib.Path(__file__).resolve().parents[2]


def export_script():
    spec = importlib.util.spec_from_file_location("export_raft", ROOT / "scripts" / "export_raft.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def raft(tmp_path_factory):
    # A build without libtorch says so for any model, before torch is imported here (the
    # sanitizer build has none).
    probe = np.zeros((64, 64, 3), np.uint8)  # RAFT needs 1/8 of a side >= 8 (its pyramid)
    try:
        twoview.compute_flow(probe, probe, "torchscript:/nonexistent/model.pt")
    except ValueError as e:
        if "without libtorch" in str(e):
            pytest.skip(str(e))
    global torch
    torch = pytest.importorskip("torch")
    pytest.importorskip("torchvision")
    path = tmp_path_factory.mktemp("raft") / "raft_small.pt"
    model = export_script().export(str(path), "raft_small", updates=4, seed=0)
    return path, model


def test_plugin_flow_is_the_models_flow_on_the_same_input(raft):
    path, model = raft
    # 212 x 150: not multiples of 8, so the plug-in pads to 216 x 152.
    img0 = cv2.resize(cv2.imread(str(SAMPLE / "rgb0.png")), (212, 150), interpolation=cv2.INTER_AREA)
    img1 = cv2.resize(cv2.imread(str(SAMPLE / "rgb1.png")), (212, 150), interpolation=cv2.INTER_AREA)
    got = twoview.compute_flow(img0, img1, f"torchscript:{path}").flow
    assert got.shape == (150, 212, 2) and got.dtype == np.float32

    def tensor(bgr):
        rgb = cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)
        padded = cv2.copyMakeBorder(rgb, 0, 152 - 150, 0, 216 - 212, cv2.BORDER_REPLICATE)
        return torch.from_numpy(padded.astype(np.float32)).permute(2, 0, 1)[None]

    with torch.no_grad():
        flows = model(tensor(img0), tensor(img1))
    expected = flows[-1][0].permute(1, 2, 0).numpy()[:150, :212]
    assert np.isfinite(expected).all() and np.isfinite(got).all()
    assert np.abs(got - expected).max() < 1e-3 * max(1.0, np.abs(expected).max())
    # Not the first of RAFT's flows: the plug-in takes the last one.
    first = flows[0][0].permute(1, 2, 0).numpy()[:150, :212]
    assert np.abs(got - first).max() > 1e-3


def test_raft_runs_through_the_pose_pipeline(raft):
    path, _ = raft
    img0 = cv2.resize(cv2.imread(str(SAMPLE / "rgb0.png")), (160, 120), interpolation=cv2.INTER_AREA)
    img1 = cv2.resize(cv2.imread(str(SAMPLE / "rgb1.png")), (160, 120), interpolation=cv2.INTER_AREA)
    K = np.array([[535.4 / 4, 0, 320.1 / 4], [0, 539.2 / 4, 247.6 / 4], [0, 0, 1]])
    flow = twoview.compute_flow(img0, img1, f"torchscript:{path}").flow
    back = twoview.compute_flow(img1, img0, f"torchscript:{path}").flow
    # Random weights: the flow means nothing, but it goes through the whole pipeline in memory.
    r = twoview.pose(img0, img1, K, flow=flow, backward_flow=back)
    assert r.status in ("ok", "degenerate", "failed")
