"""twoview.pose and twoview.depth against the built `twoview` program on the shipped pair."""
import json
import subprocess

import cv2
import numpy as np
import pytest

import support  # noqa: F401  (finds the build tree's module when PYTHONPATH does not)
import twoview
from support import SAMPLE, angle_deg, binary  # noqa: F401 (fixture)

INTRINSICS = (SAMPLE / "intrinsics.txt").read_text().strip()
K = np.array([[535.4, 0, 320.1], [0, 539.2, 247.6], [0, 0, 1]])


def cli_pose(binary, tmp_path, *flags):
    out = tmp_path / "pose.json"
    subprocess.run([binary, "pose", "--image0", str(SAMPLE / "rgb0.png"), "--image1", str(SAMPLE / "rgb1.png"),
                    "--intrinsics", INTRINSICS, "--output", str(out), *flags], check=True)
    return json.loads(out.read_text())


@pytest.mark.parametrize("flags, kwargs", [
    ((), {}),
    (("--seed", "5", "--mask", "dog+fb", "--threshold-px", "0.8", "--no-refine"),
     {"seed": 5, "mask": "dog+fb", "threshold_px": 0.8, "refine": False}),
])
def test_pose_is_bit_identical_to_the_cli(binary, tmp_path, flags, kwargs):
    cli = cli_pose(binary, tmp_path, *flags)
    image0 = cv2.imread(str(SAMPLE / "rgb0.png"))
    image1 = cv2.imread(str(SAMPLE / "rgb1.png"))
    camera = twoview.Camera.from_string(INTRINSICS)
    r = twoview.pose(image0, image1, camera, camera, **kwargs)
    assert r.status == cli["status"] == "ok"
    # The CLI's JSON holds the doubles exactly (shortest round-trip form).
    R = np.array(cli["cam1_from_cam0"]["R"], float)
    t = np.array(cli["cam1_from_cam0"]["t"], float)
    assert np.array_equal(r.R, R) and np.array_equal(r.t, t)
    assert r.num_inliers == cli["num_inliers"] and r.num_matches == cli["num_matches"]
    assert r.ransac_iterations == cli["ransac_iterations"]
    assert r.json["cam1_from_cam0"] == cli["cam1_from_cam0"] and r.json["counts"] == cli["counts"]
    assert r.json["estimator"] == cli["estimator"]


def test_pose_matches_are_the_clis_saved_matches(binary, tmp_path):
    saved = tmp_path / "matches.npy"
    cli = cli_pose(binary, tmp_path, "--save-matches", str(saved))
    m_cli = np.load(saved)  # x0, y0, x1, y1, inlier, sampson_px, confidence
    r = twoview.pose(SAMPLE / "rgb0.png", SAMPLE / "rgb1.png", twoview.Camera.from_string(INTRINSICS))
    m = r.matches
    assert m.x0.shape == m.x1.shape == (r.num_matches, 2) == (cli["num_matches"], 2)
    assert np.array_equal(m.x0, m_cli[:, 0:2]) and np.array_equal(m.x1, m_cli[:, 2:4])
    assert np.array_equal(m.inliers, m_cli[:, 4] > 0) and m.inliers.sum() == r.num_inliers
    assert np.allclose(m.sampson_px, m_cli[:, 5])
    # The inliers fit F to a fraction of a pixel, measured here from the coordinates alone.
    x0 = np.c_[m.x0, np.ones(len(m.x0))][m.inliers]
    x1 = np.c_[m.x1, np.ones(len(m.x1))][m.inliers]
    Fx0, Ftx1 = x0 @ r.F.T, x1 @ r.F
    sampson = np.abs(np.sum(x1 * Fx0, 1)) / np.hypot(np.hypot(Fx0[:, 0], Fx0[:, 1]), np.hypot(Ftx1[:, 0], Ftx1[:, 1]))
    assert np.median(sampson) < 0.3 and np.allclose(sampson, m.sampson_px[m.inliers], atol=1e-6)
    assert twoview.pose(SAMPLE / "rgb0.png", SAMPLE / "rgb1.png", K, baseline="opencv-ransac").matches is None


def test_pose_with_k_paths_gray_and_ground_truth():
    gt = twoview.Pose.read(SAMPLE / "T_0to1.txt")
    gray0 = cv2.imread(str(SAMPLE / "rgb0.png"), cv2.IMREAD_GRAYSCALE)
    gray1 = cv2.imread(str(SAMPLE / "rgb1.png"), cv2.IMREAD_GRAYSCALE)
    r = twoview.pose(gray0, gray1, K, gt_pose=gt)
    assert r.status == "ok"
    assert angle_deg(gt.R.T @ r.R) < 1.0
    assert r.inliers.shape == (r.num_matches,) and r.num_inliers > 500
    from_paths = twoview.pose(SAMPLE / "rgb0.png", str(SAMPLE / "rgb1.png"), K)
    assert from_paths.status == "ok"


def test_pose_half_turned_image_through_the_sparse_fallback():
    # No flow follows image 1 turned by half a turn; the SIFT matches the pipeline adds do.
    gt = twoview.Pose.read(SAMPLE / "T_0to1.txt")
    image0 = cv2.imread(str(SAMPLE / "rgb0.png"))
    image1 = np.ascontiguousarray(cv2.imread(str(SAMPLE / "rgb1.png"))[::-1, ::-1])
    h, w = image1.shape[:2]
    K1 = K.copy()
    K1[0, 2], K1[1, 2] = w - 1 - K[0, 2], h - 1 - K[1, 2]
    half_turn = np.diag([-1.0, -1.0, 1.0])
    r = twoview.pose(image0, image1, K, K1)
    assert r.status == "ok" and r.json["counts"]["fallback"] == 1
    assert angle_deg((half_turn @ gt.R).T @ r.R) < 0.5
    flow_only = twoview.pose(image0, image1, K, K1, sparse_fallback="none")
    assert "fallback" not in flow_only.json["counts"]
    assert flow_only.status != "ok" or angle_deg((half_turn @ gt.R).T @ flow_only.R) > 10


def test_pose_stability_check_on_patches_of_the_sample_pair():
    # Matches from one 60-80 px patch of image 0 do not determine the pose: without the check
    # (the bare estimator's default) several wrong poses come back ok; with it (the pipeline's
    # default) every ok pose is right and its spread small, or its detail says that the plane
    # leaves two poses (one patch of the flow's matches: the wrong twin, 87 deg off, with a
    # spread of 5.5 deg; the check cannot see the other solution).
    gt = twoview.Pose.read(SAMPLE / "T_0to1.txt")

    def error(r):
        e = twoview.pose_errors(gt, r.pose)
        return max(e["rotation_deg"], min(e["translation_deg"], 180 - e["translation_deg"]))

    wrong_unchecked = caught = 0
    for refine in ("none", "lk"):  # the flow's matches, and as Lucas-Kanade refines them
        full = twoview.pose(SAMPLE / "rgb0.png", SAMPLE / "rgb1.png", K, refine_matches=refine)
        assert full.status == "ok" and 0 < full.counts["pose_spread_deg"] < 1
        x0, x1 = full.matches.x0, full.matches.x1
        for size in (60, 80):
            for cx, cy in ((100, 100), (320, 240), (500, 380)):
                sel = (np.abs(x0[:, 0] - cx) < size / 2) & (np.abs(x0[:, 1] - cy) < size / 2)
                unchecked = twoview.estimate_relative_pose(x0[sel], x1[sel], K, K, stability_resamples=0)
                checked = twoview.estimate_relative_pose(x0[sel], x1[sel], K, K, stability_resamples=10)
                wrong = unchecked.status == "ok" and error(unchecked) > 10
                wrong_unchecked += wrong
                if checked.status == "ok":
                    assert checked.counts["pose_spread_deg"] <= 10
                    assert error(checked) < 10 or "two-fold planar ambiguity" in checked.detail
                elif unchecked.status == "ok":
                    assert "unstable pose" in checked.detail
                    caught += wrong
    assert wrong_unchecked >= 5 and caught >= 4


def test_pose_errors():
    image = np.zeros((48, 64, 3), np.uint8)
    with pytest.raises(ValueError, match="pose: unknown option 'matchr'"):
        twoview.pose(image, image, K, matchr="dis")
    with pytest.raises(ValueError, match="mask"):
        twoview.pose(image, image, K, mask="nonsense")
    # one K without a size for images of two sizes fits only one of them: refused, naming both
    other = np.zeros((40, 64, 3), np.uint8)
    with pytest.raises(ValueError, match=r"image1: is 64x40 but `image0` is 64x48, and one camera "
                                         r"without a size is given for both.*\(`camera1`\)"):
        twoview.pose(image, other, K)
    # with its own camera, image 1 may differ in size, except for the baselines
    K1 = K.copy()
    K1[1] *= 40 / 48
    with pytest.raises(ValueError, match="image1: size 64x40 differs from `image0`'s.*needs images"):
        twoview.pose(image, other, K, K1, baseline="opencv-ransac")
    assert twoview.pose(image, other, K, K1).status in ("degenerate", "failed")
    with pytest.raises(TypeError, match="image0: expected uint8 or float pixels"):
        twoview.pose(image.astype(np.int32), image, K)
    # pixels that are not contiguous are copied
    strided = twoview.pose(image[:, ::2], image[:, ::2], K)
    packed = twoview.pose(image[:, ::2].copy(), image[:, ::2].copy(), K)
    assert strided.status == packed.status and np.array_equal(strided.R, packed.R)
    with pytest.raises(ValueError, match="image0: float images must hold values in"):
        twoview.pose(image.astype(np.float32) + 2, image, K)
    with pytest.raises(ValueError, match="nonexistent.png"):
        twoview.pose("/nonexistent.png", image, K)
    # a blank pair: no matches, a status and no exception
    r = twoview.pose(image, image, K)
    assert r.status in ("degenerate", "failed")


def test_depth_for_the_ground_truth_pose():
    image0 = cv2.imread(str(SAMPLE / "rgb0.png"))
    image1 = cv2.imread(str(SAMPLE / "rgb1.png"))
    small0, small1 = cv2.resize(image0, (160, 120)), cv2.resize(image1, (160, 120))
    Ks = K.copy()
    Ks[:2] *= 0.25
    gt = twoview.Pose.read(SAMPLE / "T_0to1.txt")
    d = twoview.depth(small0, small1, Ks, pose=gt, num_hypotheses=16)
    assert d.depth.shape == (120, 160) and d.depth.dtype == np.float32
    valid = np.isfinite(d.depth)
    assert valid.mean() > 0.5
    # an office at ~1-4 m seen over a 0.14 m baseline: depth at unit baseline about 7-30
    assert 3 < np.median(d.depth[valid]) < 60
    with pytest.raises(ValueError, match="method"):
        twoview.depth(small0, small1, Ks, pose=gt, method="nope")


def test_synth_and_solve_are_identical_to_the_cli(binary, tmp_path):
    scene_path, out = tmp_path / "scene.json", tmp_path / "solve.json"
    subprocess.run([binary, "synth", "--scene", "forward", "--num-points", "300", "--outlier-ratio", "0.3",
                    "--seed", "4", "--output", str(scene_path)], check=True)
    subprocess.run([binary, "solve", "--matches", str(scene_path), "--seed", "2", "--solver", "nister-sturm",
                    "--output", str(out)], check=True)
    cli_scene, cli = json.loads(scene_path.read_text()), json.loads(out.read_text())
    s = twoview.synthetic_scene(scene="forward", num_points=300, outlier_ratio=0.3, seed=4)
    assert np.array_equal(s.x0, np.array(cli_scene["x0"])) and np.array_equal(s.x1, np.array(cli_scene["x1"]))
    r = twoview.estimate_relative_pose(s.x0, s.x1, s.camera0, s.camera1, seed=2, solver="nister-sturm")
    assert np.array_equal(r.R, np.array(cli["cam1_from_cam0"]["R"])) and np.array_equal(r.t, np.array(cli["cam1_from_cam0"]["t"]))
    assert r.num_inliers == cli["num_inliers"] and r.ransac_iterations == cli["ransac_iterations"]


def test_depth_is_identical_to_the_cli(binary, tmp_path):
    cli = cli_pose(binary, tmp_path)
    subprocess.run([binary, "depth", "--image0", str(SAMPLE / "rgb0.png"), "--image1", str(SAMPLE / "rgb1.png"),
                    "--intrinsics", INTRINSICS, "--pose", str(tmp_path / "pose.json"), "--num-hypotheses", "32",
                    "--output-dir", str(tmp_path / "depth")], check=True, stdout=subprocess.DEVNULL)
    pose = twoview.Pose(np.array(cli["cam1_from_cam0"]["R"]), np.array(cli["cam1_from_cam0"]["t"]))
    d = twoview.depth(cv2.imread(str(SAMPLE / "rgb0.png")), cv2.imread(str(SAMPLE / "rgb1.png")), K, pose=pose,
                      num_hypotheses=32)
    expected = twoview.read_depth(tmp_path / "depth" / "depth.pfm")
    assert np.array_equal(d.depth, expected, equal_nan=True)


def test_a_result_stands_for_its_pose():
    small0 = cv2.resize(cv2.imread(str(SAMPLE / "rgb0.png")), (160, 120))
    small1 = cv2.resize(cv2.imread(str(SAMPLE / "rgb1.png")), (160, 120))
    Ks = np.diag([0.25, 0.25, 1.0]) @ K
    r = twoview.pose(SAMPLE / "rgb0.png", SAMPLE / "rgb1.png", K)  # the pose does not depend on the size
    assert r.status == "ok"
    a = twoview.depth(small0, small1, Ks, pose=r, num_hypotheses=8)
    b = twoview.depth(small0, small1, Ks, pose=r.pose, num_hypotheses=8)
    assert np.array_equal(a.depth, b.depth, equal_nan=True)
    with pytest.raises(TypeError, match="matcher: expected a flow matcher spec"):
        twoview.apply_mask(small0, small1, np.zeros((120, 160, 2), np.float32), "sift+fb", matcher=3)
