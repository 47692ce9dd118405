"""Metrics (pose, AUC, depth, DeMoN, trajectories), synthetic scenes, dataset readers, the study
runner and reports."""
import json

import numpy as np
import pytest

import support  # noqa: F401  (finds the build tree's module when PYTHONPATH does not)
import twoview
from support import SAMPLE, rotation


def test_pose_errors_and_auc():
    gt = twoview.Pose(rotation([0, 1, 0], 10), [1.0, 0, 0])
    est = twoview.Pose(rotation([0, 1, 0], 12), [0.0, 0, 1.0])
    e = twoview.pose_errors(gt, est)
    assert e.rotation_deg == pytest.approx(2) and e.translation_deg == pytest.approx(90)
    assert e.pose_deg == pytest.approx(90)
    # a translation of the opposite sign counts as 0 in the pair error (SuperGlue)
    flipped = twoview.pose_errors(gt, (gt.R, -gt.t))
    assert flipped.translation_deg == pytest.approx(180) and flipped.pose_deg == pytest.approx(0)
    # errors 1, 3 deg and a failure: SuperGlue's curve (0, 0), (1, 1/3), (3, 2/3), (5, 2/3),
    # trapezoids 1/6 + 1 + 4/3 = 2.5 over 5 deg
    auc = twoview.pose_auc([1.0, 3.0, None], [5])
    assert auc[0] == pytest.approx(0.5)
    with pytest.raises(ValueError, match="gt"):
        twoview.pose_errors(np.eye(3), est)


def test_eval_depth_against_numpy():
    rng = np.random.default_rng(0)
    gt = rng.uniform(1, 10, (40, 50)).astype(np.float32)
    pred = (gt * rng.uniform(0.9, 1.1, gt.shape)).astype(np.float32)
    m = twoview.eval_depth(pred, gt, scale="none")
    assert m.abs_rel == pytest.approx(np.mean(np.abs(pred - gt) / gt), rel=1e-5)
    assert m.rmse == pytest.approx(np.sqrt(np.mean((pred - gt) ** 2)), rel=1e-5)
    ratio = np.maximum(pred / gt, gt / pred)
    assert m.a1 == pytest.approx(np.mean(ratio < 1.25)) and m.num_valid == 2000 and m.coverage == 1
    # median scaling undoes a global factor; holes score as the median (dense protocol)
    assert twoview.eval_depth(pred * 7, gt).abs_rel == pytest.approx(m.abs_rel, rel=0.05)
    holes = pred.copy()
    holes[:10] = np.nan
    dense, skip = twoview.eval_depth(holes, gt, scale="none"), twoview.eval_depth(holes, gt, scale="none", holes="skip")
    assert dense.coverage == pytest.approx(0.75) and dense.num_scored == 2000 and skip.num_scored == 1500
    d1 = twoview.eval_depth(pred, gt, scale="none", focal_baseline=100.0)
    assert d1.d1_all is not None and 0 <= d1.d1_all <= 1 and "bad_3" in d1
    with pytest.raises(ValueError, match="scale: must be median, none or gt:ALPHA"):
        twoview.eval_depth(pred, gt, scale="mean")
    with pytest.raises(ValueError, match="pred: shape"):
        twoview.eval_depth(pred[:10], gt)
    demon = twoview.demon_depth_errors(pred, gt, 1.0)
    assert demon.l1_rel == pytest.approx(m.abs_rel, rel=1e-5)
    motion = twoview.demon_motion_errors(np.eye(4), twoview.Pose(rotation([1, 0, 0], 3), [0, 0, 1]))
    assert motion.rotation_deg == pytest.approx(3) and motion.translation_deg == pytest.approx(90)


def test_trajectory_metrics(tmp_path):
    n = 200
    poses = np.tile(np.eye(4), (n, 1, 1))
    poses[:, 2, 3] = np.arange(n) * 1.0  # 1 m a frame straight ahead
    est = poses.copy()
    est[:, 2, 3] *= 1.02  # 2 % too long: 7-DoF alignment removes it, none does not
    aligned = twoview.eval_trajectory(poses, est)
    assert aligned.t_err_percent < 1e-6 and aligned.alignment_scale == pytest.approx(1 / 1.02)
    raw = twoview.eval_trajectory(poses, est, alignment="none")
    # the devkit divides by the nominal length; a segment spans one frame more (101 m): 2.02 %
    assert raw.t_err_percent == pytest.approx(2.02, rel=1e-6) and raw.num_segments > 0
    path = tmp_path / "gt.txt"
    path.write_text("\n".join(" ".join(f"{v:.9f}" for v in p[:3].ravel()) for p in poses) + "\n")
    stamps, read = twoview.read_trajectory(path)
    assert read.shape == (n, 4, 4) and np.allclose(read, poses)
    assert twoview.eval_trajectory(path, est, alignment="none").t_err_percent == pytest.approx(2.02, rel=1e-6)
    with pytest.raises(ValueError, match="alignment: must be one of"):
        twoview.eval_trajectory(poses, est, alignment="9dof")
    with pytest.raises(ValueError, match="est: expected N x 4 x 4"):
        twoview.eval_trajectory(poses, est[:, :3])


def test_synthetic_scene_matches_its_ground_truth():
    s = twoview.synthetic_scene(scene="forward", num_points=300, noise_px=0.0, outlier_ratio=0.2, seed=4)
    assert s.x0.shape == (300, 2) and s.is_inlier.sum() == 240
    inl = s.is_inlier
    assert np.allclose(s.camera0.project(s.points0[inl]), s.x0[inl], atol=1e-9)
    assert np.allclose(s.camera1.project(s.pose.transform(s.points0[inl])), s.x1[inl], atol=1e-9)
    fisheye = twoview.synthetic_scene(camera_model0="OPENCV_FISHEYE", distortion0=[0.05, 0.01, 0, 0], num_points=50)
    assert fisheye.camera0.model == "OPENCV_FISHEYE"
    a = twoview.synthetic_scene(seed=9, num_points=20)
    b = twoview.synthetic_scene(seed=9, num_points=20)
    assert np.array_equal(a.x0, b.x0)
    with pytest.raises(ValueError, match="scene: must be one of"):
        twoview.synthetic_scene(scene="sphere")
    with pytest.raises(ValueError, match="min_depth: must be at most max_depth"):
        twoview.synthetic_scene(min_depth=5, max_depth=4)
    with pytest.raises(ValueError, match="outlier_ratio"):
        twoview.synthetic_scene(outlier_ratio=2)


def test_load_dataset_list_and_synthetic(tmp_path):
    names = {d.name for d in twoview.datasets()}
    assert {"tum", "kitti", "synthetic", "list", "strecha"} <= names
    T = " ".join((SAMPLE / "T_0to1.txt").read_text().split())
    (tmp_path / "pairs.txt").write_text(f"rgb0.png rgb1.png 535.4 539.2 320.1 247.6 {T}\n")
    pairs = twoview.load_dataset({"type": "list", "path": str(tmp_path / "pairs.txt"), "images": str(SAMPLE)})
    assert len(pairs) == 1
    p = pairs[0]
    assert p.image0.endswith("rgb0.png") and p.camera0.fx == 535.4
    assert np.linalg.norm(p.pose.t) == pytest.approx(1) and p.gt_baseline == pytest.approx(0.1376, abs=1e-4)
    synth = twoview.load_dataset({"type": "synthetic", "count": 3, "num_points": 50})
    assert len(synth) == 3 and synth[0].synthetic["num_points"] == 50
    scene = twoview.synthetic_scene(**synth[1].synthetic)
    assert scene.x0.shape == (50, 2)
    with pytest.raises(ValueError, match="unknown"):
        twoview.load_dataset({"type": "nope", "path": "x"})
    with pytest.raises(TypeError, match="config: expected a dict"):
        twoview.load_dataset("tum")


def test_run_study_and_report(tmp_path):
    config = tmp_path / "study.yaml"
    config.write_text(
        "name: tiny\n"
        "datasets:\n"
        "  - {name: synth, type: synthetic, count: 4, seed: 1, num_points: 300}\n"
        "methods:\n"
        "  - {name: t1, threshold_px: 1.0}\n"
        "  - {name: t2, threshold_px: 2.0, refine: false}\n")
    out = tmp_path / "results.jsonl"
    s = twoview.run_study(config, out, jobs=2)
    assert s.total == 8 and s.ran == 8 and s.errors == 0
    lines = twoview.read_results(out)
    assert len(lines) == 8 and {l["method"] for l in lines} == {"t1", "t2"}
    again = twoview.run_study(config, out)
    assert again.skipped == 8 and again.ran == 0
    table = twoview.report(out)
    assert "t1" in table and "t2" in table and "|" in table
    csv = twoview.report([out], "csv", group_by=["method"])
    assert csv.splitlines()[0].startswith("method")
    with pytest.raises(ValueError, match="output"):
        twoview.run_study(config)
    with pytest.raises(ValueError):
        twoview.run_study(tmp_path / "missing.yaml", out)
    with pytest.raises(ValueError, match="jobs"):
        twoview.run_study(config, out, jobs=0)


def test_rendered_pairs_fields_kind_and_motion(tmp_path):
    pair = twoview.load_dataset({"type": "rendered", "cache": str(tmp_path), "count": 1,
                                 "kinds": ["general"], "width": 64, "height": 48})[0]
    assert pair.gt_map0.kind == "depth" == pair.gt_map0["kind"]
    assert pair.kind == "DatasetPair"  # no such field: the record's own kind
    assert pair.motion == "general"  # a rendered pair's motion kind
    # study lines carry it as "motion", and reports group by it
    config = tmp_path / "study.yaml"
    config.write_text(
        "name: kinds\n"
        f"datasets:\n  - {{name: rendered_r, type: rendered, cache: {tmp_path}, count: 2, kinds: [general, sideways],"
        " width: 64, height: 48}\n"
        "methods:\n  - {name: t}\n")
    out = tmp_path / "r.jsonl"
    twoview.run_study(config, out, jobs=1)
    assert [l["motion"] for l in twoview.read_results(out)] == ["general", "sideways"]
    table = twoview.report(out, "csv", group_by=["dataset", "motion"])
    assert {row.split(",")[1] for row in table.splitlines()[1:]} == {"general", "sideways"}
