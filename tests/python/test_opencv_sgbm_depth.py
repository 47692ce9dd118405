"""The opencv-sgbm depth method from Python: a textured plane seen with an exact disparity, forward
motion as a status, bad poses as errors, and the bad-N rates of eval_depth counting holes."""
import numpy as np
import pytest

import support  # noqa: F401  (finds the build tree's module when PYTHONPATH does not)
import twoview

F = 200.0
K = np.array([[F, 0, 159.5], [0, F, 119.5], [0, 0, 1]])


def plane_pair(disparity=10, width=320, height=240, seed=3):
    """A fronto-parallel textured plane seen by a camera shifted by one baseline to the right: every
    pixel moves `disparity` px to the left, so depth at unit baseline is F / disparity."""
    import cv2
    rng = np.random.default_rng(seed)
    texture = cv2.GaussianBlur(rng.uniform(0, 255, (height, width + disparity)).astype(np.float32), (0, 0), 1.0)
    texture = cv2.normalize(texture, None, 0, 255, cv2.NORM_MINMAX).astype(np.uint8)
    return np.ascontiguousarray(texture[:, :width]), np.ascontiguousarray(texture[:, disparity:disparity + width])


SIDEWAYS = twoview.Pose(np.eye(3), np.array([-1.0, 0.0, 0.0]))


def test_a_plane_at_the_exact_disparity():
    image0, image1 = plane_pair()
    d = twoview.depth(image0, image1, K, pose=SIDEWAYS, method="opencv-sgbm", min_depth=10.0)
    assert d.status == "ok" and d.method["name"] == "opencv-sgbm"
    known = np.isfinite(d.depth)
    # the left 32 columns (SGBM's disparity range) stay unknown, nothing else much
    assert 0.8 < known.mean() < 0.95
    assert not known[:, :16].any()
    assert np.median(d.depth[known]) == pytest.approx(F / 10, rel=0.01)
    assert np.mean(np.abs(d.depth[known] - F / 10) / (F / 10)) < 0.01
    assert d.counts["holes"] == (~known).sum() and d.counts["num_disparities"] == 32
    # the same estimator directly, with its own keys
    e = twoview.estimate_depth(image0, image1, K, pose=SIDEWAYS, method="opencv-sgbm", min_depth=10.0,
                               mode="3way", block=3)
    assert e.unusable == "" and "mode=3way,block=3" in e.parameters
    assert np.median(e.depth[np.isfinite(e.depth)]) == pytest.approx(F / 10, rel=0.01)
    # through the pipeline, the keys in the spec
    p = twoview.depth(image0, image1, K, pose=SIDEWAYS, method="opencv-sgbm:mode=3way", min_depth=10.0)
    assert p.status == "ok" and "mode=3way" in p.method["parameters"]
    # bad-N rates count every hole as bad: exactly the unknown fraction here
    gt = np.full(image0.shape, F / 10, np.float32)
    m = twoview.eval_depth(d.depth, gt, focal_baseline=F)
    assert m.bad_1 == pytest.approx(1 - known.mean(), abs=0.01)
    assert m.bad_1 >= 1 - m.coverage - 1e-12
    v = twoview.eval_depth(d.depth, gt, focal_baseline=F, holes="skip")
    assert v.bad_1 < 0.01


def test_forward_motion_is_a_status_and_bad_poses_are_errors():
    image0, image1 = plane_pair(width=160, height=120)
    forward = twoview.Pose(np.eye(3), np.array([0.0, 0.0, -1.0]))
    d = twoview.depth(image0, image1, K, pose=forward, method="opencv-sgbm", min_depth=10.0)
    assert d.status == "failed" and "epipole lies inside image 0" in d.detail
    e = twoview.estimate_depth(image0, image1, K, pose=forward, method="opencv-sgbm", min_depth=10.0)
    assert "epipole" in e.unusable and np.isnan(e.depth).all()
    with pytest.raises(ValueError, match="non-finite"):
        twoview.estimate_depth(image0, image1, K, pose=twoview.Pose(np.eye(3), np.array([np.nan, 0, 0])),
                               method="opencv-sgbm", min_depth=10.0)
    with pytest.raises(ValueError, match="pose"):
        twoview.depth(image0, image1, K, pose=twoview.Pose(np.eye(3), np.zeros(3)), method="opencv-sgbm")
    with pytest.raises(TypeError):
        twoview.depth(image0, image1, K, method="opencv-sgbm")  # no pose
    with pytest.raises(ValueError, match="block must be odd"):
        twoview.estimate_depth(image0, image1, K, pose=SIDEWAYS, method="opencv-sgbm", min_depth=10.0, block=4)
    assert "opencv-sgbm" in [m.name for m in twoview.depth_methods()]
