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
