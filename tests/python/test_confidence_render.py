"""The renderer's ground truth is exact: image 1 seen at p + flow(p) shows the surface point
that image 0 shows at p wherever that point is visible, and the occlusion flags are right."""
import cv2
import numpy as np
import pytest

from render import KINDS, cast_pixels, render_pair

W, H = 96, 72


def grid():
    ys, xs = np.mgrid[0:H, 0:W].astype(np.float64)
    return xs.ravel(), ys.ravel()


@pytest.mark.parametrize("seed", [1, 2, 4, 11])
def test_flow_is_exact_where_visible_and_occlusion_is_right(seed):
    p = render_pair(seed, W, H, effects=False)
    scene, cam0, cam1 = p["scene"], p["cam0"], p["cam1"]
    px, py = grid()
    L0, X0, _, _ = cast_pixels(scene, cam0, px, py, filtered=False)
    x1, _ = cam1.project(X0)
    np.testing.assert_allclose(p["flow"].reshape(-1, 2), x1 - np.stack([px, py], 1), atol=1e-3)
    L1, X1, _, _ = cast_pixels(scene, cam1, x1[:, 0], x1[:, 1], filtered=False)
    vis = p["visible"].ravel()
    assert vis.mean() > 0.3
    # The same surface point, hence the same (view-independent) radiance.
    assert np.abs(X1 - X0)[vis].max() < 1e-8
    assert np.abs(L1 - L0)[vis].max() < 1e-9
    # Points inside image 1 but flagged occluded: camera 1 sees something nearer instead.
    inside = (x1[:, 0] >= 0) & (x1[:, 0] <= W - 1) & (x1[:, 1] >= 0) & (x1[:, 1] <= H - 1)
    occluded = inside & ~vis
    d_seen = np.linalg.norm(X1 - cam1.center, axis=1)
    d_point = np.linalg.norm(X0 - cam1.center, axis=1)
    assert np.all(d_seen[occluded] < d_point[occluded])


@pytest.mark.parametrize("seed", [0, 3, 4])
def test_warping_image1_by_the_flow_reproduces_image0(seed):
    p = render_pair(seed, W, H, effects=False)
    i0, i1 = p["image0"].astype(np.float32), p["image1"].astype(np.float32)
    ys, xs = np.mgrid[0:H, 0:W].astype(np.float32)
    # Away from occlusion boundaries (bilinear sampling mixes surfaces there).
    keep = cv2.erode(p["visible"].astype(np.uint8), np.ones((3, 3), np.uint8)) > 0

    def warp_error(flow):
        w = cv2.remap(i1, xs + flow[..., 0], ys + flow[..., 1], cv2.INTER_LINEAR)
        return np.abs(w - i0)[keep]

    exact = warp_error(p["flow"])
    shifted = warp_error(p["flow"] + np.float32([1.0, 0.0]))
    assert np.median(exact) < 0.2
    assert exact.mean() < 0.5 * shifted.mean()


def test_rendering_is_seeded():
    a, b = render_pair(5, W, H), render_pair(5, W, H)
    assert np.array_equal(a["image0"], b["image0"]) and np.array_equal(a["image1"], b["image1"])
    assert np.array_equal(a["flow"], b["flow"])
    c = render_pair(6, W, H)
    assert not np.array_equal(a["image0"], c["image0"])
    assert a["image0"].dtype == np.uint8 and a["image0"].shape == (H, W)


@pytest.mark.parametrize("kind", KINDS)
def test_motion_kinds(kind):
    p = render_pair(21, W, H, kind=kind)
    assert p["kind"] == kind
    t = p["t"]
    c1 = -p["R"].T @ t  # camera 1's centre in camera 0
    if kind == "rotation":
        assert np.linalg.norm(t) == 0
        # No parallax: every point that stays inside image 1 is visible.
        x1 = p["flow"] + np.stack(np.meshgrid(np.arange(W), np.arange(H)), -1)
        inside = (x1[..., 0] >= 0) & (x1[..., 0] <= W - 1) & (x1[..., 1] >= 0) & (x1[..., 1] <= H - 1)
        assert np.all(p["visible"][inside])
    elif kind == "forward":
        assert abs(c1[2]) > 0.9 * np.linalg.norm(c1)
    elif kind == "sideways":
        assert abs(c1[0]) > 0.9 * np.linalg.norm(c1)
    if kind == "planar":
        assert len(p["scene"].surfaces) == 1
