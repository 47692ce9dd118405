"""The records behind the Python results: each result object is made from the JSON record the
CLI writes for the same result (experiments/io/*ToJson), so its keys are the schema's
(docs/schema/*.json), its extra attributes are those the schema lists under "x-python", and the
deprecated names answer with a warning. Python defaults come from the options tables."""
import re

import cv2
import numpy as np
import pytest

import support  # noqa: F401  (finds the build tree's module when PYTHONPATH does not)
import twoview
from schema_check import load, problems
from support import SAMPLE

K = np.array([[535.4, 0, 320.1], [0, 539.2, 247.6], [0, 0, 1]])
KINDS = twoview._twoview._record_kinds()


@pytest.fixture(scope="module")
def objects():
    """One real result of every record kind (two where a kind has optional parts)."""
    scene = twoview.synthetic_scene(num_points=400, outlier_ratio=0.2, seed=3)
    est = twoview.estimate_relative_pose(scene.x0, scene.x1, scene.camera0, scene.camera1, seed=1)
    gt = twoview.Pose.read(SAMPLE / "T_0to1.txt")
    piped = twoview.pose(SAMPLE / "rgb0.png", SAMPLE / "rgb1.png", K, gt_pose=gt)
    image0 = cv2.resize(cv2.imread(str(SAMPLE / "rgb0.png")), (160, 120))
    image1 = cv2.resize(cv2.imread(str(SAMPLE / "rgb1.png")), (160, 120))
    Ks = np.diag([0.25, 0.25, 1.0]) @ K
    flow = twoview.compute_flow(image0, image1, "dis")
    back = twoview.compute_flow(image0, image1, "dis", backward=True)
    inl = est.inliers
    depth = twoview.depth(image0, image1, Ks, pose=gt, num_hypotheses=8)
    T = np.tile(np.eye(4), (12, 1, 1))
    T[:, 0, 3] = np.arange(12) * 30.0
    return [
        scene, est, piped, flow, depth,
        twoview.depth(image0, image1, Ks, pose=gt, num_hypotheses=8, refine_pose="rotation"),
        twoview.apply_mask(image0, image1, flow.flow, "grid:stride=8+fb", backward=back.flow),
        twoview.analyze_degeneracy(scene.x0, scene.x1, scene.camera0, scene.camera1, est, inliers=inl),
        twoview.polish_pose(scene.x0, scene.x1, scene.camera0, scene.camera1, scene.pose),
        twoview.min_depth_from_matches(scene.x0[inl], scene.x1[inl], scene.camera0, scene.camera1, est),
        twoview.pose_errors(scene.pose, est),
        twoview.eval_depth(depth.depth, depth.depth * 1.2, scale="none", focal_baseline=8.0),
        twoview.eval_trajectory(T, T, "kitti"),
        twoview.find_fundamental(scene.x0, scene.x1, scene.camera0, scene.camera1, seed=1),
        twoview.find_homography(scene.x0[:3], scene.x1[:3], scene.camera0, scene.camera1),
    ]


def kind_of(obj):
    return "PoseResult" if isinstance(obj, twoview.PoseResult) else obj.kind


def test_every_kind_is_declared_in_its_schema(objects):
    assert {kind_of(o) for o in objects} == set(KINDS), "a test object for every record kind"
    for name, kind in KINDS.items():
        schema, _ = load(kind["schema"])
        side = schema["x-python"]
        assert side["kind"] == name
        assert set(side.get("extras", {})) == set(kind["extras"]), name
        assert side.get("aliases", {}) == kind["aliases"], name
        for key in list(kind["defaults"]) + list(kind["aliases"].values()):
            assert key in schema["properties"], f"{name}: {key} is not a key of its schema"


def test_records_conform_and_python_keys_are_their_keys(objects):
    for obj in objects:
        kind = KINDS[kind_of(obj)]
        schema, root = load(kind["schema"])
        side = schema["x-python"]
        record = obj._record()
        checked = dict(schema, required=side.get("required", schema.get("required", [])))
        assert problems(checked, record, root) == [], kind_of(obj)
        keys = set(obj.keys())
        extras = set(kind["extras"])
        assert set(record) <= keys, kind_of(obj)
        # Every attribute is a key of the record (or an absent optional key), or a declared extra.
        assert keys - extras <= set(record) | set(kind["defaults"]), kind_of(obj)
        patterns = schema.get("patternProperties", {})
        for key in keys - extras:
            assert key in schema["properties"] or any(re.search(p, key) for p in patterns), (kind_of(obj), key)


def test_deprecated_names_answer_with_a_warning(objects):
    for obj in objects:
        for old, key in KINDS[kind_of(obj)]["aliases"].items():
            with pytest.deprecated_call(match=f"use .{key}"):
                value = getattr(obj, old)
            assert np.array_equal(value, getattr(obj, key)), (kind_of(obj), old)


def test_the_python_values_are_the_records(objects):
    scene, est, piped = objects[0], objects[1], objects[2]
    assert np.array_equal(scene.x0, np.array(scene._record()["x0"])) and scene.x0.dtype == np.float64
    assert scene.is_inlier.dtype == bool and np.array_equal(scene.gt_cam1_from_cam0.matrix, scene.pose.matrix)
    assert est.ransac_iterations == est._record()["ransac_iterations"] > 0
    assert np.array_equal(est.cam1_from_cam0.R, est.R) and est.errors is None and est.detail == ""
    # pose(): the record's keys hold the CLI JSON's values.
    for key in ("status", "num_matches", "num_inliers", "ransac_iterations", "counts", "errors"):
        assert piped[key] == piped.json[key], key
    assert np.array_equal(piped.gt_cam1_from_cam0.R, np.array(piped.json["gt_cam1_from_cam0"]["R"]))
    depth, polished = objects[4], objects[5]
    assert depth.status == "ok" and depth.hypotheses["num"] == 8 == len(depth.hypothesis_depths)
    assert depth.pose_refinement is None and polished.pose_refinement["mode"] == "rotation"
    mask = objects[6]
    assert mask.kept_after[0][0] == "grid" and len(mask.x0) == mask.num_matches
    metrics = objects[11]
    assert metrics.d1_all is not None and any(k.startswith("bad_") for k in metrics.keys())
    assert twoview.eval_depth(depth.depth, depth.depth).d1_all is None


def test_degeneracy_keys_are_the_counts_of_a_pose_result(objects):
    scene, est, report = objects[0], objects[1], objects[7]
    shared = {"rotation_only_fraction", "homography_fraction", "median_triangulation_angle_deg",
              "min_spread_px"}
    assert shared <= set(est.counts) and shared <= set(report.keys())
    assert not report.degenerate and report.rotation_only_fraction < 0.5


def test_defaults_come_from_the_option_tables():
    pipeline = {o.key: o.default for o in twoview.options("pose_pipeline")}
    depth = {o.key: o.default for o in twoview.options("depth_pipeline")}
    assert pipeline["mask"] == "dog+fb"
    assert f"mask: str = {pipeline['mask']!r}" in twoview.apply_mask.__doc__
    assert f"seed: int = {pipeline['seed']!r}" in twoview.apply_mask.__doc__
    assert f"matcher: str = {pipeline['matcher']!r}" in twoview.compute_flow.__doc__
    for key in ("method", "min_depth", "num_hypotheses"):
        assert f"{key}: {type(depth[key]).__name__} = {depth[key]!r}" in twoview.estimate_depth.__doc__
    threshold = {o.key: o.default for o in twoview.options("ransac")}["threshold_px"]
    assert f"threshold_px: float = {threshold!r}" in twoview.analyze_degeneracy.__doc__
