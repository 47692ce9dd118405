"""Matches given as arrays: pose(..., flow=F, backward_flow=B, flow_confidence=C) runs exactly what
matcher="file:F.flo" runs on the same flow in files (bit for bit), pose(..., matches=(x0, x1))
what a sparse matcher's matches go through, depth(..., flow=F) what
method="triangulate:flow=file:F.flo" does; the mask scores and non-contiguous arrays."""
import math
import os
import pathlib

import cv2
import numpy as np
import pytest

import support  # noqa: F401  (finds the build tree's module when PYTHONPATH does not)
import twoview
from support import SAMPLE

K = np.array([[535.4, 0, 320.1], [0, 539.2, 247.6], [0, 0, 1]])
IMAGE0 = cv2.imread(str(SAMPLE / "rgb0.png"))
IMAGE1 = cv2.imread(str(SAMPLE / "rgb1.png"))
GT = twoview.Pose.read(SAMPLE / "T_0to1.txt")
STRECHA = pathlib.Path(os.environ.get("TWOVIEW_DATA", "/work/shared/data")) / "strecha_fountain-P11"

# What differs between the two routes by design: the matcher's name and parameters (and the
# times).
NAMED = {"matcher", "matcher_parameters", "timings_ms", "total"}


def same_numbers(a, b, path=""):
    """Every number, string and flag of two JSON objects equal (NaN equals NaN), except NAMED."""
    if isinstance(a, dict):
        assert set(a) == set(b), path
        for k in a:
            if k not in NAMED:
                same_numbers(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list):
        assert len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            same_numbers(x, y, f"{path}[{i}]")
    elif isinstance(a, float) and isinstance(b, float) and math.isnan(a):
        assert math.isnan(b), path
    else:
        assert a == b, f"{path}: {a!r} != {b!r}"


def same_matches(a, b):
    for key in ("x0", "x1", "inliers", "sampson_px", "confidence"):
        assert np.array_equal(getattr(a, key), getattr(b, key), equal_nan=True), key


def flows(image0, image1, matcher="dis"):
    return (twoview.compute_flow(image0, image1, matcher).flow,
            twoview.compute_flow(image0, image1, matcher, backward=True).flow)


def both_routes(tmp_path, image0, image1, cam0, cam1, fwd, bwd, conf=None, **options):
    twoview.write_flow(tmp_path / "f.flo", fwd)
    twoview.write_flow(tmp_path / "f.bwd.flo", bwd)
    if conf is not None:
        twoview.write_confidence(tmp_path / "f.conf.npy", conf)
    # what the arrays become through the files (.flo keeps float32 exactly)
    assert np.array_equal(twoview.read_flow(tmp_path / "f.flo"), fwd, equal_nan=True)
    from_file = twoview.pose(image0, image1, cam0, cam1, matcher=f"file:{tmp_path / 'f.flo'}", **options)
    from_arrays = twoview.pose(image0, image1, cam0, cam1, flow=fwd, backward_flow=bwd, flow_confidence=conf, **options)
    return from_file, from_arrays


@pytest.mark.parametrize("options", [
    {},                                                   # the pipeline's defaults: dog+fb, fallback
    {"mask": "sift+fb", "refine_matches": "lk", "seed": 3},  # Lucas-Kanade on the flow's matches
    {"fallback_below": 0.99},                             # the sparse fallback replaces the flow's matches
    {"mask": "grid:stride=8+fb+confidence:tau=0.2", "dense_refine": "grid+fb", "max_size": 0},
    {"backward_matcher": "dis-fast"},                     # the backward flow computed instead
])
def test_pose_from_flow_arrays_equals_the_file_route_bit_for_bit(tmp_path, options):
    fwd, bwd = flows(IMAGE0, IMAGE1)
    conf = np.exp(-np.linalg.norm(fwd - np.median(fwd, axis=(0, 1)), axis=2) / 20).astype(np.float32)
    a, b = both_routes(tmp_path, IMAGE0, IMAGE1, K, K, fwd, bwd, conf, gt_pose=GT, **options)
    assert a.status == "ok" and a.num_inliers > 100
    same_numbers(a.json, b.json)
    same_matches(a.matches, b.matches)
    assert np.array_equal(a.R, b.R) and np.array_equal(a.t, b.t) and np.array_equal(a.F, b.F)
    assert b.json["method"]["matcher"] == "arrays" and a.json["method"]["matcher"] == "file"
    if options.get("fallback_below") == 0.99:
        assert b.counts["fallback"] == 1 and b.counts["fallback_matches"] > 100
    else:
        assert b.counts["fallback"] == 0


def scaled_K(K, s):
    return np.array([[s * K[0, 0], 0, s * (K[0, 2] + 0.5) - 0.5], [0, s * K[1, 1], s * (K[1, 2] + 0.5) - 0.5], [0, 0, 1]])


@pytest.mark.skipif(not (STRECHA / "images").is_dir(), reason="no Strecha data")
def test_pose_from_flow_arrays_on_strecha_0_1(tmp_path):
    pair = next(iter(twoview.load_dataset({"type": "strecha", "path": str(STRECHA)})))
    # 1024 x 683 (a third of 3072 x 2048), as a network would take them
    s = 1 / 3
    small = [cv2.resize(cv2.imread(str(p)), (1024, 683), interpolation=cv2.INTER_AREA) for p in (pair.image0, pair.image1)]
    cam0 = twoview.Camera.from_K(scaled_K(pair.camera0.K, s), 1024, 683)
    cam1 = twoview.Camera.from_K(scaled_K(pair.camera1.K, s), 1024, 683)
    fwd, bwd = flows(*small)
    a, b = both_routes(tmp_path, small[0], small[1], cam0, cam1, fwd, bwd, gt_pose=pair.pose)
    assert a.status == "ok" and a.errors["pose_deg"] < 5
    same_numbers(a.json, b.json)
    same_matches(a.matches, b.matches)


def test_depth_from_flow_arrays_equals_the_file_route(tmp_path):
    small0, small1 = cv2.resize(IMAGE0, (320, 240)), cv2.resize(IMAGE1, (320, 240))
    ks = np.diag([0.5, 0.5, 1.0]) @ K
    fwd = twoview.compute_flow(small0, small1).flow
    twoview.write_flow(tmp_path / "f.flo", fwd)
    a = twoview.depth(small0, small1, ks, pose=GT, method=f"triangulate:flow=file:{tmp_path / 'f.flo'},max_epipolar_px=2")
    b = twoview.depth(small0, small1, ks, pose=GT, flow=fwd, method="triangulate:max_epipolar_px=2")
    c = twoview.depth(small0, small1, ks, pose=GT, flow=fwd)  # triangulate is the default with a flow
    assert a.ok and np.isfinite(a.depth).mean() > 0.3
    assert np.array_equal(a.depth, b.depth, equal_nan=True) and np.array_equal(a.confidence, b.confidence)
    assert b.method["name"] == "triangulate" and b.method["parameters"].startswith("flow=arrays")
    assert c.method["parameters"] == "flow=arrays,max_epipolar_px=3,min_angle_deg=0.05"
    same_numbers({k: v for k, v in a.json.items() if k != "method"}, {k: v for k, v in b.json.items() if k != "method"})
    with pytest.raises(ValueError, match="method: `flow` is the flow of method 'triangulate'"):
        twoview.depth(small0, small1, ks, pose=GT, flow=fwd, method="plane-sweep")
    with pytest.raises(ValueError, match="leave its flow= out"):
        twoview.depth(small0, small1, ks, pose=GT, flow=fwd, method="triangulate:flow=dis")
    with pytest.raises(ValueError, match=r"flow: size 160x120 differs from the images' \(320x240"):
        twoview.depth(small0, small1, ks, pose=GT, flow=fwd[::2, ::2])


def test_pose_from_sparse_match_arrays_equals_the_sparse_matcher():
    s = twoview.sparse_match(IMAGE0, IMAGE1, "sift")
    a = twoview.pose(IMAGE0, IMAGE1, K, K, matcher="sift", gt_pose=GT)
    b = twoview.pose(IMAGE0, IMAGE1, K, K, matches=(s.x0, s.x1), scores=s.confidence, gt_pose=GT)
    assert a.status == "ok" and b.json["method"]["matcher"] == "arrays"
    for key in ("R", "t", "E", "F", "inliers"):
        assert np.array_equal(getattr(a, key), getattr(b, key)), key
    assert a.num_inliers == b.num_inliers and a.errors == b.errors
    # the matches of the input pixels follow max_size to the working pixels
    c = twoview.pose(IMAGE0, IMAGE1, K, K, matches=(s.x0, s.x1), max_size=320, gt_pose=GT)
    assert c.status == "ok" and c.errors["pose_deg"] < 3 * max(a.errors["pose_deg"], 1)
    assert np.allclose(c.matches.x0, s.x0, atol=1e-9)
    # the estimator on the same matches with the pipeline's stability check
    r = twoview.estimate_relative_pose(s.x0, s.x1, K, K, match_confidence=s.confidence, stability_resamples=10)
    assert np.array_equal(r.R, b.R) and np.array_equal(r.t, b.t)


def test_given_matches_are_checked_naming_the_keyword():
    fwd = np.zeros((480, 640, 2), np.float32)
    x = np.zeros((10, 2))
    bad = [
        (dict(flow=fwd[..., :1]), ValueError, r"flow: expected an H x W x 2 array, got shape \(480, 640, 1\)"),
        (dict(flow=fwd.astype(complex)), TypeError, "flow: expected float values"),
        (dict(flow=np.where(np.arange(2) == 0, np.inf, fwd).astype(np.float32)), ValueError, r"flow: infinite value at pixel \(x=0, y=0\)"),
        (dict(flow=fwd[:240]), ValueError, r"flow: size 640x240 differs from the images' \(640x480"),
        (dict(flow=fwd, backward_flow=fwd[:, :10]), ValueError, r"backward_flow: size 10x480 differs from flow's"),
        (dict(flow=fwd, flow_confidence=np.full((480, 640), np.nan, np.float32)), ValueError, r"flow_confidence: non-finite value at pixel \(x=0, y=0\)"),
        (dict(flow=fwd, flow_confidence=np.ones((48, 64), np.float32)), ValueError, "flow_confidence: size 64x48 differs from flow's"),
        (dict(backward_flow=fwd), ValueError, r"backward_flow: needs the forward flow \(`flow`\)"),
        (dict(flow_confidence=fwd[..., 0]), ValueError, r"flow_confidence: needs the forward flow"),
        (dict(flow=fwd, backward_flow=fwd, confidence=2.0), ValueError, r"confidence: must be in \(0, 1\)"),
        (dict(flow=fwd, matcher="dis"), ValueError, "matcher: the matches come from `flow`"),
        (dict(flow=fwd), ValueError, "backward_flow: the forward-backward check of the mask needs the backward flow"),
        (dict(flow=fwd, backward_flow=fwd, baseline="opencv-ransac"), ValueError, "flow: a baseline runs its own matching"),
        (dict(flow=fwd, matches=(x, x)), ValueError, "matches: give a flow"),
        (dict(matches=x), TypeError, r"matches: expected a pair \(x0, x1\)"),
        (dict(matches=(x, x[:5])), ValueError, "matches.0., matches.1.: must hold the same number"),
        (dict(matches=(x, np.where(np.arange(10)[:, None] == 3, np.nan, x))), ValueError, r"matches\[1\]: non-finite value in row 3"),
        (dict(matches=(x, x), scores=np.ones(9)), ValueError, "scores: expected an array of 10 numbers"),
        (dict(matches=(x, x), mask="sift"), ValueError, "mask: the matches come from `matches`"),
        (dict(scores=np.ones(3)), ValueError, "scores: needs the matches"),
    ]
    for kwargs, error, message in bad:
        with pytest.raises(error, match=message):
            twoview.pose(IMAGE0, IMAGE1, K, K, **kwargs)


def test_mask_scores_are_nan_without_a_score_and_work_as_match_confidence():
    fwd, bwd = flows(IMAGE0, IMAGE1)
    for spec in ("sift", "grid:stride=16"):
        m = twoview.apply_mask(IMAGE0, IMAGE1, fwd, spec)
        assert m.score.shape == (m.x0.shape[0],) and np.isnan(m.score).all()
        a = twoview.estimate_relative_pose(m.x0, m.x1, K, K, match_confidence=m.score)
        b = twoview.estimate_relative_pose(m.x0, m.x1, K, K)
        assert a.status == "ok" and np.array_equal(a.R, b.R) and np.array_equal(a.t, b.t)
    scored = twoview.apply_mask(IMAGE0, IMAGE1, fwd, "sift+fb", backward=bwd)
    assert np.isfinite(scored.score).all() and (scored.score > 0).all()
    partly = scored.score.copy()
    partly[2] = np.nan
    with pytest.raises(ValueError, match="match_confidence: non-finite value at index 2"):
        twoview.estimate_relative_pose(scored.x0, scored.x1, K, K, match_confidence=partly)


def test_non_contiguous_arrays_are_copied_not_refused():
    rgb = IMAGE0[:, :, ::-1]                        # a BGR <-> RGB view
    strided0, strided1 = IMAGE0[::2, ::2], IMAGE1[::2, ::2]
    a = twoview.compute_flow(rgb, IMAGE1[:, :, ::-1]).flow
    b = twoview.compute_flow(np.ascontiguousarray(rgb), np.ascontiguousarray(IMAGE1[:, :, ::-1])).flow
    assert np.array_equal(a, b)
    c = twoview.compute_flow(strided0, strided1).flow
    assert np.array_equal(c, twoview.compute_flow(strided0.copy(), strided1.copy()).flow)
    gray_t = np.ascontiguousarray(cv2.cvtColor(IMAGE0, cv2.COLOR_BGR2GRAY).T).T  # Fortran order
    assert twoview.compute_flow(gray_t, cv2.cvtColor(IMAGE1, cv2.COLOR_BGR2GRAY)).flow.shape == (480, 640, 2)
    small0, small1 = cv2.resize(IMAGE0, (160, 120)), cv2.resize(IMAGE1, (160, 120))
    fwd = twoview.compute_flow(small0, small1).flow
    wide = np.repeat(fwd, 2, axis=2)[..., ::2]  # every other channel of (u, u, v, v)
    assert not wide.flags.c_contiguous and np.array_equal(wide, fwd)
    m1 = twoview.apply_mask(small0, small1, wide, "grid:stride=4")
    m2 = twoview.apply_mask(small0, small1, fwd, "grid:stride=4")
    assert np.array_equal(m1.x1, m2.x1)
    r1 = twoview.pose(small0[:, :, ::-1], small1[:, :, ::-1], np.diag([0.25, 0.25, 1]) @ K, flow=wide,
                      backward_flow=twoview.compute_flow(small0, small1, backward=True).flow[::1, ::1])
    assert r1.status in ("ok", "degenerate")
