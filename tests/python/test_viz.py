"""twoview.viz: the command line's pictures as arrays (the flow picture of `twoview flow
--visualize`, the depth.png of `twoview depth`, byte for byte) and the picture of matches."""
import subprocess

import cv2
import numpy as np
import pytest

import support  # noqa: F401  (finds the build tree's module when PYTHONPATH does not)
import twoview
from support import SAMPLE, binary  # noqa: F401 (fixture)

K = np.array([[535.4, 0, 320.1], [0, 539.2, 247.6], [0, 0, 1]])
SMALL0 = cv2.resize(cv2.imread(str(SAMPLE / "rgb0.png")), (160, 120))
SMALL1 = cv2.resize(cv2.imread(str(SAMPLE / "rgb1.png")), (160, 120))
IMAGE0, IMAGE1 = cv2.imread(str(SAMPLE / "rgb0.png")), cv2.imread(str(SAMPLE / "rgb1.png"))


def test_flow_to_color_is_the_picture_of_twoview_flow(binary, tmp_path):
    cv2.imwrite(str(tmp_path / "a.png"), SMALL0)
    cv2.imwrite(str(tmp_path / "b.png"), SMALL1)
    for extra, kwargs in (([], {}), (["--max-flow", "4"], {"max_flow": 4.0})):
        subprocess.run([binary, "flow", "--image0", str(tmp_path / "a.png"), "--image1", str(tmp_path / "b.png"),
                        "--output", str(tmp_path / "f.flo"), "--visualize", str(tmp_path / "f.png"),
                        "--json", str(tmp_path / "f.json"), *extra], check=True)
        picture = twoview.viz.flow_to_color(twoview.read_flow(tmp_path / "f.flo"), **kwargs)
        assert picture.shape == (120, 160, 3) and picture.dtype == np.uint8
        assert np.array_equal(picture, cv2.imread(str(tmp_path / "f.png")))
    flow = twoview.read_flow(tmp_path / "f.flo")
    bare = twoview.viz.flow_to_color(flow, legend=False)
    assert bare.shape == (120, 160, 3) and not np.array_equal(bare, twoview.viz.flow_to_color(flow))
    flow[:10] = np.nan
    assert (twoview.viz.flow_to_color(flow, legend=False)[:10] == 0).all()  # unknown: black
    with pytest.raises(ValueError, match="max_flow: must be >= 0"):
        twoview.viz.flow_to_color(flow, max_flow=-1)
    with pytest.raises(ValueError, match="flow: expected an H x W x 2 array"):
        twoview.viz.flow_to_color(flow[..., 0])


def test_depth_to_color_is_the_depth_png_of_twoview_depth(binary, tmp_path):
    subprocess.run([binary, "depth", "--image0", str(SAMPLE / "rgb0.png"), "--image1", str(SAMPLE / "rgb1.png"),
                    "--intrinsics", "535.4,539.2,320.1,247.6", "--num-hypotheses", "16",
                    "--output-dir", str(tmp_path / "d"), "--output", str(tmp_path / "d.json")], check=True)
    depth = twoview.read_depth(tmp_path / "d" / "depth.pfm")
    picture = twoview.viz.depth_to_color(depth, unit="baselines (|t| = 1)")
    assert np.array_equal(picture, cv2.imread(str(tmp_path / "d" / "depth.png")))
    plain = twoview.viz.depth_to_color(depth)
    assert plain.shape == (480, 640 + 104, 3) and plain.dtype == np.uint8
    assert (plain[:480, :640][~np.isfinite(depth)] == 0).all()


def test_plot_matches_draws_inliers_green_and_outliers_red():
    r = twoview.pose(IMAGE0, IMAGE1, K)
    m = r.matches
    assert m.x0.shape[0] > 200 and 0 < m.inliers.sum() < m.x0.shape[0]
    picture = twoview.viz.plot_matches(IMAGE0, IMAGE1, r)
    assert picture.shape == (480, 1280, 3) and picture.dtype == np.uint8
    b, g, rd = (picture[..., i].astype(int) for i in range(3))
    green = (g > 150) & (rd < 80) & (b < 80)
    red = (rd > 180) & (g < 60) & (b < 60)
    assert green.sum() > 1000 and red.sum() > 20
    # the same from the matches and their flags; flags of another result
    assert np.array_equal(picture, twoview.viz.plot_matches(IMAGE0, IMAGE1, (m.x0, m.x1), inliers=m.inliers))
    est = twoview.estimate_relative_pose(m.x0, m.x1, K, K)
    assert twoview.viz.plot_matches(IMAGE0, IMAGE1, (m.x0, m.x1), inliers=est.inliers).shape == (480, 1280, 3)
    # without flags: one colour; a limit on the lines; a gray image and one of another size
    plain = twoview.viz.plot_matches(cv2.cvtColor(SMALL0, cv2.COLOR_BGR2GRAY), SMALL1[:100], (m.x0 / 4, m.x1 / 4),
                                     max_lines=5)
    assert plain.shape == (120, 320, 3)
    with pytest.raises(TypeError, match="matches: expected a result of pose"):
        twoview.viz.plot_matches(SMALL0, SMALL1, 3)
    with pytest.raises(ValueError, match="inliers: expected"):
        twoview.viz.plot_matches(SMALL0, SMALL1, (m.x0, m.x1), inliers=np.ones(3, bool))
