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


def points_at_time1(p, X0, which0):
    X1 = X0.copy()
    for k, (Rm, tm) in p["motions"].items():
        X1[which0 == k] = X0[which0 == k] @ Rm.T + tm
    return X1


@pytest.mark.parametrize("seed", [1, 2, 3, 4, 11])
def test_flow_is_exact_where_visible_and_occlusion_is_right(seed):
    p = render_pair(seed, W, H, effects=False)
    cam0, cam1 = p["cam0"], p["cam1"]
    px, py = grid()
    L0, X0, _, which0 = cast_pixels(p["scene"], cam0, px, py, filtered=False)
    X1 = points_at_time1(p, X0, which0)
    x1, _ = cam1.project(X1)
    np.testing.assert_allclose(p["flow"].reshape(-1, 2), x1 - np.stack([px, py], 1), atol=1e-3)
    L1, X1_seen, _, which1 = cast_pixels(p["scene1"], cam1, x1[:, 0], x1[:, 1], filtered=False)
    vis = p["visible"].ravel()
    static = ~p["moving"].ravel()
    assert vis.mean() > 0.3
    # Camera 1 sees the same surface point there; on static surfaces also the same
    # (view-independent) radiance (a moving object turns, so its shading may change).
    assert np.abs(X1_seen - X1)[vis].max() < 1e-8
    assert np.all(which1[vis] == which0[vis])
    assert np.abs(L1 - L0)[vis & static].max() < 1e-9
    # Points inside image 1 but flagged occluded: camera 1 sees something nearer instead.
    inside = (x1[:, 0] >= 0) & (x1[:, 0] <= W - 1) & (x1[:, 1] >= 0) & (x1[:, 1] <= H - 1)
    occluded = inside & ~vis
    d_seen = np.linalg.norm(X1_seen - cam1.center, axis=1)
    d_point = np.linalg.norm(X1 - cam1.center, axis=1)
    assert np.all(d_seen[occluded] < d_point[occluded])


def test_some_objects_move_on_their_own():
    p = render_pair(3, W, H, effects=False)  # a scene with moving objects (seed chosen so)
    assert p["motions"] and p["moving"].any()
    # Their flow is not the camera's: the rigid flow of the static points differs there.
    px, py = grid()
    _, X0, _, _ = cast_pixels(p["scene"], p["cam0"], px, py, filtered=False)
    rigid, _ = p["cam1"].project(X0)
    rigid_flow = (rigid - np.stack([px, py], 1)).reshape(H, W, 2)
    diff = np.linalg.norm(p["flow"] - rigid_flow, axis=2)
    assert diff[p["moving"]].max() > 0.5 and diff[~p["moving"]].max() < 1e-3


@pytest.mark.parametrize("seed", [0, 3, 8])
def test_warping_image1_by_the_flow_reproduces_image0(seed):
    p = render_pair(seed, W, H, effects=False)
    i0, i1 = p["image0"].astype(np.float32), p["image1"].astype(np.float32)
    ys, xs = np.mgrid[0:H, 0:W].astype(np.float32)
    # Static surfaces (a moving object's shading changes as it turns), away from occlusion
    # boundaries (bilinear sampling mixes surfaces there).
    static = p["visible"] & ~p["moving"]
    keep = cv2.erode(static.astype(np.uint8), np.ones((3, 3), np.uint8)) > 0

    def warp_error(flow):
        w = cv2.remap(i1, xs + flow[..., 0], ys + flow[..., 1], cv2.INTER_LINEAR)
        return np.abs(w - i0)[keep]

    exact = warp_error(p["flow"])
    shifted = warp_error(p["flow"] + np.float32([1.0, 1.0]))
    # Bilinear resampling of fine texture leaves small differences, not more.
    assert (exact < 1.0).mean() > 0.8
    assert exact.mean() < 0.35 * shifted.mean()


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
        # No parallax: every static point that stays inside image 1 is visible.
        x1 = p["flow"] + np.stack(np.meshgrid(np.arange(W), np.arange(H)), -1)
        inside = (x1[..., 0] >= 0) & (x1[..., 0] <= W - 1) & (x1[..., 1] >= 0) & (x1[..., 1] <= H - 1)
        if not p["motions"]:
            assert np.all(p["visible"][inside])
    elif kind == "forward":
        assert abs(c1[2]) > 0.9 * np.linalg.norm(c1)
    elif kind == "sideways":
        assert abs(c1[0]) > 0.9 * np.linalg.norm(c1)
    if kind == "planar":
        assert len(p["scene"].surfaces) == 1
