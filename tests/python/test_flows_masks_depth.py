"""Flows (every dense matcher), flow files, sparse matches, masks on a user's flow arrays, and
depth (plane sweep, triangulated flow, files) on the shipped pair."""
import cv2
import numpy as np
import pytest

import support  # noqa: F401  (finds the build tree's module when PYTHONPATH does not)
import twoview
from support import SAMPLE

K = np.array([[535.4, 0, 320.1], [0, 539.2, 247.6], [0, 0, 1]])
IMAGE0 = cv2.imread(str(SAMPLE / "rgb0.png"))
IMAGE1 = cv2.imread(str(SAMPLE / "rgb1.png"))
SMALL0, SMALL1 = cv2.resize(IMAGE0, (160, 120)), cv2.resize(IMAGE1, (160, 120))
KS = np.diag([0.25, 0.25, 1.0]) @ K
GT = twoview.Pose.read(SAMPLE / "T_0to1.txt")


def test_registries_list_names_and_help():
    names = {m.name: m for m in twoview.matchers()}
    assert {"dis", "deepflow", "file", "sift"} <= set(names)
    assert names["dis"].type == "flow" and names["sift"].type == "sparse" and names["file"].takes_path
    assert all(m.help for m in twoview.matchers())
    masks = {m.name: m for m in twoview.masks()}
    assert masks["sift"].is_source and not masks["fb"].is_source and "dog" in masks
    assert {"plane-sweep", "triangulate", "file"} <= {d.name for d in twoview.depth_methods()}


# Every classical flow matcher runs on a small pair (model-based ones need a path). 160 x 120:
# OpenCV's PCAFlow corrupts the heap on 64 x 48 images (the `twoview flow` program aborts too).
@pytest.mark.parametrize("name", [m.name for m in twoview.matchers() if m.type == "flow" and not m.takes_path])
def test_every_flow_matcher_gives_hxwx2_float32(name):
    f = twoview.compute_flow(SMALL0, SMALL1, name)
    assert f.flow.shape == (120, 160, 2) and f.flow.dtype == np.float32
    assert np.isfinite(f.flow).mean() > 0.5


def test_flow_recovers_a_known_shift_and_files_round_trip(tmp_path):
    rng = np.random.default_rng(0)
    texture = cv2.GaussianBlur(rng.uniform(0, 255, (120, 160)).astype(np.uint8), (5, 5), 1.5)
    shifted = np.roll(texture, 3, axis=1)  # image 1 = image 0 moved 3 px right
    matcher = twoview.FlowMatcher("dis", refine_iters=5)
    f = matcher.compute(texture, shifted)
    inner = f.flow[20:-20, 20:-20]
    assert abs(np.median(inner[..., 0]) - 3) < 0.1 and abs(np.median(inner[..., 1])) < 0.1
    back = matcher.compute_backward(texture, shifted)
    assert abs(np.median(back.flow[20:-20, 20:-20, 0]) + 3) < 0.1
    gray_float = twoview.compute_flow(texture / 255.0, shifted / 255.0)
    assert abs(np.median(gray_float.flow[20:-20, 20:-20, 0]) - 3) < 0.1
    for ext in ("flo", "pfm", "npy", "png"):
        path = tmp_path / f"flow.{ext}"
        twoview.write_flow(path, f.flow)
        tol = 1 / 64 if ext == "png" else 0
        assert np.allclose(twoview.read_flow(path), f.flow, atol=tol, equal_nan=True)
    conf = rng.uniform(0, 1, (120, 160)).astype(np.float32)
    twoview.write_flow(tmp_path / "f.npy", f.flow)
    twoview.write_confidence(tmp_path / "f.conf.npy", conf)
    both = twoview.read_flow_with_confidence(tmp_path / "f.npy")
    assert np.array_equal(both.confidence, conf)
    with pytest.raises(ValueError, match="nothing.flo"):
        twoview.read_flow(tmp_path / "nothing.flo")
    with pytest.raises(ValueError, match=r"flow: expected an H x W x 2 array, got shape \(120, 160\)"):
        twoview.write_flow(tmp_path / "x.flo", conf)
    with pytest.raises(ValueError, match="unknown parameter 'preset'"):
        twoview.FlowMatcher("dis", preset="fast")
    with pytest.raises(ValueError, match="image1: size"):
        matcher.compute(texture, texture[:100])


def test_sparse_match():
    s = twoview.sparse_match(IMAGE0, IMAGE1, "sift")
    assert s.x0.shape == s.x1.shape and s.x0.shape[0] > 200
    assert s.confidence.shape == (s.x0.shape[0],)
    r = twoview.estimate_relative_pose(s.x0, s.x1, K, K)
    assert r.status == "ok"
    with pytest.raises(ValueError, match="unknown"):
        twoview.sparse_match(IMAGE0, IMAGE1, "surf")


def test_mask_on_a_numpy_flow_gives_the_pipelines_matches_and_pose():
    # A flow computed outside (here DIS, as a network's output would be) through the mask and
    # the estimator gives what pose() gives with the same matcher, mask and seed.
    fwd = twoview.compute_flow(IMAGE0, IMAGE1, "dis").flow
    bwd = twoview.compute_flow(IMAGE0, IMAGE1, "dis", backward=True).flow
    m = twoview.apply_mask(IMAGE0, IMAGE1, fwd, "sift+fb", backward=bwd)
    # (the plain matches: no Lucas-Kanade step, the matcher's own backward flow)
    full = twoview.pose(IMAGE0, IMAGE1, K, K, matcher="dis", mask="sift+fb", refine_matches="none", backward_matcher="")
    assert dict(m.kept_after) == {"sift": full.counts["kept_after_sift"], "fb": full.counts["kept_after_fb"]}
    assert m.num_candidates == 640 * 480 and m.x0.shape == (full.num_matches, 2)
    r = twoview.estimate_relative_pose(m.x0, m.x1, K, K, match_confidence=m.score)
    assert np.array_equal(r.R, full.R) and np.array_equal(r.t, full.t)
    # the backward flow may come from a matcher instead, and from a mask with parameters
    m2 = twoview.apply_mask(IMAGE0, IMAGE1, fwd, "dog:max=500+fb:tau=0.5", matcher="dis")
    assert m2.kept_after[0] == ("dog", 500) and 0 < m2.kept_after[1][1] < 500
    assert m2.parameters.startswith("dog:max=500")


def test_mask_with_confidence_and_errors():
    fwd = twoview.compute_flow(SMALL0, SMALL1).flow
    conf = np.zeros((120, 160), np.float32)
    conf[:, 80:] = 1.0
    m = twoview.apply_mask(SMALL0, SMALL1, fwd, "grid:stride=4+confidence:tau=0.5", confidence=conf)
    assert m.x0.shape[0] > 0 and (m.x0[:, 0] >= 79.5).all()
    assert np.all(m.score == 1.0)
    with pytest.raises(ValueError, match="needs a backward flow"):
        twoview.apply_mask(SMALL0, SMALL1, fwd, "sift+fb")
    with pytest.raises(ValueError, match="unknown"):
        twoview.apply_mask(SMALL0, SMALL1, fwd, "sift+magic")
    with pytest.raises(ValueError, match="flow: size 80x60 differs"):
        twoview.apply_mask(SMALL0, SMALL1, fwd[:60, :80], "grid")
    # a strided flow is copied (test_given_matches.py)
    strided = twoview.apply_mask(SMALL0, SMALL1, np.repeat(fwd, 2, axis=2)[..., ::2], "grid")
    assert np.array_equal(strided.x1, twoview.apply_mask(SMALL0, SMALL1, fwd, "grid").x1)
    with pytest.raises(TypeError, match="flow: expected float values"):
        twoview.apply_mask(SMALL0, SMALL1, fwd.astype(complex), "grid")


def test_plane_sweep_and_triangulated_flow_depth(tmp_path):
    sweep = twoview.estimate_depth(SMALL0, SMALL1, KS, pose=GT, min_depth=3.0, num_hypotheses=32)
    assert sweep.depth.shape == (120, 160) and sweep.depth.dtype == np.float32
    assert len(sweep.hypotheses) == 32 and min(sweep.hypotheses) == pytest.approx(3.0)
    flow = twoview.compute_flow(SMALL0, SMALL1).flow
    tri = twoview.triangulate_flow(flow, KS, pose=GT, max_epipolar_px=2.0)
    valid = np.isfinite(tri.depth) & np.isfinite(sweep.depth)
    assert valid.mean() > 0.3
    # two methods, one scene: their median depths agree within 30 %
    ratio = np.median(tri.depth[valid]) / np.median(sweep.depth[valid])
    assert 0.7 < ratio < 1.3
    # a user's depth array through files and the 'file' method
    twoview.write_depth(tmp_path / "d.npy", tri.depth)
    assert np.array_equal(twoview.read_depth(tmp_path / "d.npy"), tri.depth, equal_nan=True)
    from_file = twoview.estimate_depth(SMALL0, SMALL1, KS, pose=GT, method=f"file:{tmp_path / 'd.npy'}")
    assert np.array_equal(from_file.depth, tri.depth, equal_nan=True)
    s = twoview.sparse_match(IMAGE0, IMAGE1)
    dmin = twoview.min_depth_from_matches(s.x0, s.x1, K, K, GT.normalized())
    assert 1 < dmin.d_min < dmin.median_sparse_depth and dmin.triangulated_points > 50
    with pytest.raises(ValueError, match="min_depth: must be positive"):
        twoview.estimate_depth(SMALL0, SMALL1, KS, pose=GT)
    with pytest.raises(ValueError, match="max_epipolar_px: must be positive"):
        twoview.triangulate_flow(flow, KS, pose=GT, max_epipolar_px=0)
    with pytest.raises(ValueError, match="unknown depth format"):
        twoview.write_depth(tmp_path / "d.tif", tri.depth)


def test_confidence_and_ground_truth_depth_files(tmp_path):
    conf = np.linspace(0, 1, 12, dtype=np.float32).reshape(3, 4)
    twoview.write_confidence(tmp_path / "c.pfm", conf)
    assert np.array_equal(twoview.read_confidence(tmp_path / "c.pfm"), conf)
    raw = np.array([[0, 5000], [10000, 2500]], np.uint16)  # TUM depth PNG: metres * 5000, 0 unknown
    cv2.imwrite(str(tmp_path / "d.png"), raw)
    depth = twoview.read_ground_truth_depth(tmp_path / "d.png", "tum-png")
    assert np.isnan(depth[0, 0]) and np.allclose(depth[[0, 1, 1], [1, 0, 1]], [1.0, 2.0, 0.5])
    with pytest.raises(ValueError, match="format"):
        twoview.read_ground_truth_depth(tmp_path / "d.png", "jpeg")
    assert twoview.FlowMatcher("dis-fast").spec == "dis-fast"


def test_opencv_input_errors_are_value_errors():
    tiny = np.zeros((6, 6), np.uint8)
    # OpenCV's own check, or the library's size check for the matcher where it runs first
    with pytest.raises(ValueError, match="OpenCV rejected the input|needs at least"):
        twoview.compute_flow(tiny, tiny, "dis")


# Images below a matcher's minimum are refused before OpenCV runs (PCAFlow corrupts the heap on
# small images, dense RLOF allocates without bound): one ValueError naming the matcher's minimum.
@pytest.mark.parametrize("name,side", [("pcaflow", 48), ("rlof", 24), ("dis", 16)])
def test_images_below_a_matchers_minimum_are_refused(name, side):
    small = cv2.resize(IMAGE0, (side, side))
    with pytest.raises(ValueError, match=f"matcher '{name}[a-z-]*' needs at least"):
        twoview.compute_flow(small, small, name)
    flow = np.zeros((side, side, 2), np.float32)
    with pytest.raises(ValueError, match="needs at least"):
        twoview.apply_mask(small, small, flow, "grid+fb", matcher=name)


def test_write_flow_to_a_device_or_fifo_writes_in_place(tmp_path):
    """A device or FIFO is written in place (renaming over it would replace it by a file); a
    full device is an error naming the path, and a truncated JPEG is refused."""
    import os
    import stat
    import threading

    flow = np.zeros((4, 5, 2), np.float32)
    full = tmp_path / "full.flo"
    try:
        os.mknod(full, stat.S_IFCHR | 0o666, os.makedev(1, 7))
    except PermissionError:
        pytest.skip("no mknod here")
    with pytest.raises(ValueError, match=r"full\.flo.*No space left on device"):
        twoview.write_flow(full, flow)
    assert stat.S_ISCHR(os.stat(full).st_mode)
    fifo = tmp_path / "fifo.flo"
    os.mkfifo(fifo)
    got = {}
    reader = threading.Thread(target=lambda: got.update(data=open(fifo, "rb").read()))
    reader.start()
    twoview.write_flow(fifo, flow)
    reader.join(10)
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)
    assert got["data"][:4] == b"PIEH" and len(got["data"]) == 12 + flow.size * 4
    image = cv2.imread(str(SAMPLE / "rgb0.png"))
    ok, jpeg = cv2.imencode(".jpg", image)
    (tmp_path / "cut.jpg").write_bytes(jpeg.tobytes()[: len(jpeg) // 2])
    with pytest.raises(ValueError, match=r"image0 .*cut\.jpg: truncated JPEG"):
        twoview.pose(str(tmp_path / "cut.jpg"), str(SAMPLE / "rgb1.png"),
                     np.array([[500.0, 0, 320], [0, 500, 240], [0, 0, 1]]))


def test_depth_over_the_memory_budget_is_downsampled_with_a_warning():
    # 160 x 120 with 32 planes needs 3.5 MiB of volumes: a 1 MiB budget halves the images
    with pytest.warns(UserWarning, match=r"160x120 with 32 hypotheses needs 4 MiB for plane-sweep.*downsampled to"):
        d = twoview.depth(SMALL0, SMALL1, KS, pose=GT, num_hypotheses=32, method="plane-sweep:budget_mb=1")
    fit = d.json["memory_downsample"]
    assert fit["from"] == [160, 120] and fit["budget_mib"] == 1.0
    assert d.ok and d.depth.shape == (fit["to"][1], fit["to"][0]) and fit["to"][0] < 160
    assert d.memory_downsample == fit
    fits = twoview.depth(SMALL0, SMALL1, KS, pose=GT, num_hypotheses=32)
    assert "memory_downsample" not in fits.json and fits.depth.shape == (120, 160)
