"""Every key of the synthetic scenes' options table is a keyword of twoview.synthetic_scene
(the Python side of tests/experiments/test_option_surfaces.cc: an option is two edits)."""
import pytest

import support  # noqa: F401  (finds the build tree's module when PYTHONPATH does not)
import twoview


def test_every_synthetic_scene_key_is_a_keyword():
    table = twoview.options("synthetic_scene")
    assert len(table) >= 14
    for info in table:
        kwargs = {"num_points": 20, info.key: info.default}
        if info.key == "num_points":
            kwargs[info.key] = 20
        s = twoview.synthetic_scene(**kwargs)
        assert s.x0.shape == (20, 2), info.key
    with pytest.raises(ValueError, match="noise_px: must be >= 0, got -1"):
        twoview.synthetic_scene(noise_px=-1)


def test_every_depth_eval_and_trajectory_key_is_a_keyword():
    import numpy as np

    pred = np.full((6, 8), 2.0, np.float32)
    gt = np.full((6, 8), 4.0, np.float32)
    table = twoview.options("depth_eval")
    assert [i.key for i in table] == [
        "scale", "min_depth", "max_depth", "crop", "focal_baseline", "holes"]
    for info in table:
        r = twoview.eval_depth(pred, gt, **{info.key: info.default})
        assert r.abs_rel == pytest.approx(0.0), info.key  # median scaling maps 2 onto 4
    with pytest.raises(ValueError, match="min_depth: must be below `max_depth`"):
        twoview.eval_depth(pred, gt, min_depth=5, max_depth=1)
    poses = np.tile(np.eye(4), (5, 1, 1))
    poses[:, 0, 3] = np.arange(5.0)
    table = twoview.options("trajectory_eval")
    assert [i.key for i in table] == ["alignment", "step_frames", "max_dt"]
    for info in table:
        r = twoview.eval_trajectory(poses, poses, **{info.key: info.default})
        assert r.ate_rmse_m == pytest.approx(0.0, abs=1e-9), info.key
