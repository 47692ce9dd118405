"""Python names in Python errors: the messages raised to Python name the keywords a Python user
wrote (`threshold_px`, `camera1`, `mask`), never a command-line flag (`--threshold-px`) or a C++
type. A broad set of bad calls is collected here; conftest.py checks every error the other
suites expect as well."""
import os

import cv2
import numpy as np
import pytest

import support  # noqa: F401  (finds the build tree's module when PYTHONPATH does not)
import twoview
from conftest import python_message_problems
from support import SAMPLE

K = np.array([[535.4, 0, 320.1], [0, 539.2, 247.6], [0, 0, 1]])
SMALL0 = cv2.resize(cv2.imread(str(SAMPLE / "rgb0.png")), (160, 120))
SMALL1 = cv2.resize(cv2.imread(str(SAMPLE / "rgb1.png")), (160, 120))
KS = np.diag([0.25, 0.25, 1.0]) @ K
GT = twoview.Pose.read(SAMPLE / "T_0to1.txt")
X = np.random.default_rng(0).uniform(0, 100, (30, 2))
FLOW = np.zeros((120, 160, 2), np.float32)


class Bad:
    """A value no option accepts."""

    def __repr__(self):
        return "Bad()"


def option_calls():
    """Every key of every options table that a function takes, with a value of the wrong type
    and, for numbers, an out-of-range one."""
    functions = {
        "estimate_relative_pose": lambda **kw: twoview.estimate_relative_pose(X, X + 1, K, K, **kw),
        "pose": lambda **kw: twoview.pose(SMALL0, SMALL1, KS, **kw),
        "depth": lambda **kw: twoview.depth(SMALL0, SMALL1, KS, pose=GT, **kw),
        "synthetic_scene": lambda **kw: twoview.synthetic_scene(num_points=20, **kw),
        "refine_relative_pose": lambda **kw: twoview.refine_relative_pose(X, X + 1, K, K, GT, **kw),
        "analyze_degeneracy": lambda **kw: twoview.analyze_degeneracy(X, X + 1, K, K, GT, **kw),
        "find_homography": lambda **kw: twoview.find_homography(X, X + 1, K, K, **kw),
        "triangulate": lambda **kw: twoview.triangulate(X, X + 1, K, K, GT, **kw),
    }
    tables = twoview._twoview._option_functions()
    for name, call in functions.items():
        for table in tables.get(name, []):
            for o in twoview.options(table):
                yield f"{name}({o.key}=Bad())", call, {o.key: Bad()}
                if o.type in ("int", "float"):
                    yield f"{name}({o.key}=-10**9)", call, {o.key: -10**9}
                if o.type == "str":
                    yield f"{name}({o.key}='no-such+thing:x=1')", call, {o.key: "no-such+thing:x=1"}
        yield f"{name}(no_such_option=1)", call, {"no_such_option": 1}


def other_calls(tmp):
    study = tmp / "study.yaml"
    study.write_text("datasets:\n  - {type: tum, path: '${TWOVIEW_DATA}/nothing'}\nmethods:\n  - {name: a}\n")
    lines = [{"dataset": "d", "pair": "p", "method": "m", "status": "ok", "errors": {"rotation_deg": 1.0,
              "translation_deg": 1.0, "pose_deg": 1.0}}]
    results = tmp / "r.jsonl"
    results.write_text("")
    env = dict(os.environ)
    yield "run_study(jobs=0)", lambda: twoview.run_study(study, tmp / "o.jsonl", jobs=0)
    yield "run_study(shard='x')", lambda: twoview.run_study(study, tmp / "o.jsonl", shard="x")
    yield "run_study(config missing)", lambda: twoview.run_study(tmp / "none.yaml", tmp / "o.jsonl")
    yield "run_study(output folder)", lambda: twoview.run_study(study, tmp, data_root=tmp)
    os.environ.pop("TWOVIEW_DATA", None)
    yield "run_study(${TWOVIEW_DATA} unset)", lambda: twoview.run_study(study, tmp / "o.jsonl")
    yield "load_dataset(${TWOVIEW_DATA} unset)", lambda: twoview.load_dataset({"type": "tum", "path": "${TWOVIEW_DATA}/x"})
    os.environ.clear()
    os.environ.update(env)
    yield "report(group_by=[])", lambda: twoview.report(lines, group_by=[])
    yield "report(format='x')", lambda: twoview.report(lines, format="x")
    yield "report(ci=200)", lambda: twoview.report(lines, ci=200)
    yield "report(empty file)", lambda: twoview.report(results)
    yield "compare(alpha=2)", lambda: twoview.compare(lines, "m", "n", alpha=2)
    yield "compare(a only)", lambda: twoview.compare(lines, "m")
    yield "compare(bootstrap=-1)", lambda: twoview.compare(lines, "m", "n", bootstrap=-1)
    yield "pose(tiny images)", lambda: twoview.pose(SMALL0[:8, :8], SMALL1[:8, :8], KS)
    yield "pose(sizes differ, baseline)", lambda: twoview.pose(SMALL0, SMALL1[:100], KS, baseline="opencv-ransac")
    yield "pose(camera too large)", lambda: twoview.pose(SMALL0, SMALL1, twoview.Camera.from_K(K, 640, 480))
    yield "pose(file flow missing)", lambda: twoview.pose(SMALL0, SMALL1, KS, matcher=f"file:{tmp / 'no.flo'}")
    yield "pose(file flow, no backward)", lambda: (twoview.write_flow(tmp / "f.flo", FLOW),
                                                   twoview.pose(SMALL0, SMALL1, KS, matcher=f"file:{tmp / 'f.flo'}"))
    yield "pose(flow, no backward)", lambda: twoview.pose(SMALL0, SMALL1, KS, flow=FLOW)
    yield "pose(refine_matches='lk:window=0')", lambda: twoview.pose(SMALL0, SMALL1, KS, refine_matches="lk:window=0")
    yield "pose(mask param)", lambda: twoview.pose(SMALL0, SMALL1, KS, mask="dog:tau=3")
    yield "depth(method file missing)", lambda: twoview.depth(SMALL0, SMALL1, KS, pose=GT, method="file:none.npy")
    yield "depth(zero translation)", lambda: twoview.depth(SMALL0, SMALL1, KS, pose=np.eye(4))
    yield "estimate_depth(no d_min)", lambda: twoview.estimate_depth(SMALL0, SMALL1, KS, pose=GT)
    yield "apply_mask(bad spec)", lambda: twoview.apply_mask(SMALL0, SMALL1, FLOW, "sift+magic")
    yield "apply_mask(fb without backward)", lambda: twoview.apply_mask(SMALL0, SMALL1, FLOW, "sift+fb")
    yield "compute_flow(unknown)", lambda: twoview.compute_flow(SMALL0, SMALL1, "raft")
    yield "compute_flow(bad param)", lambda: twoview.compute_flow(SMALL0, SMALL1, "dis", preset="x")
    yield "FlowMatcher(torchscript missing)", lambda: twoview.FlowMatcher("torchscript:none.pt").compute(SMALL0, SMALL1)
    yield "sparse_match(unknown)", lambda: twoview.sparse_match(SMALL0, SMALL1, "surf")
    yield "read_flow(missing)", lambda: twoview.read_flow(tmp / "none.flo")
    yield "read_depth(missing)", lambda: twoview.read_depth(tmp / "none.pfm")
    yield "eval_depth(shapes)", lambda: twoview.eval_depth(np.ones((4, 4), np.float32), np.ones((5, 5), np.float32))
    yield "Camera(bad model)", lambda: twoview.Camera("NOPE", 10, 10, [1, 2, 3])
    yield "Camera.from_string", lambda: twoview.Camera.from_string("1,2")
    yield "Pose.read(missing)", lambda: twoview.Pose.read(tmp / "none.txt")
    yield "solvers.five_point(4 rows)", lambda: twoview.solvers.five_point(np.ones((4, 3)), np.ones((4, 3)))
    yield "estimate(x0 NaN)", lambda: twoview.estimate_relative_pose(np.full((10, 2), np.nan), X[:10], K, K)
    yield "register_solver(model F)", lambda: twoview.register_solver("mine", lambda a, b: [], model="F")
    yield "pose_auc(bad)", lambda: twoview.pose_auc([1.0], [])
    yield "eval_trajectory(lengths)", lambda: twoview.eval_trajectory([GT.matrix], [GT.matrix, GT.matrix])


def messages(tmp_path):
    out = []
    for label, call, kwargs in option_calls():
        out.append((label, run(lambda: call(**kwargs))))
    for label, call in other_calls(tmp_path):
        out.append((label, run(call)))
    return out


def run(call):
    try:
        r = call()
    except (ValueError, TypeError, RuntimeError) as e:
        return str(e)
    # a degenerate result says why in its detail
    return str(getattr(r, "detail", "") or "")


def test_no_message_names_a_flag_or_a_cxx_type(tmp_path):
    collected = messages(tmp_path)
    assert len(collected) > 200
    raised = [m for _, m in collected if m]
    assert len(raised) > 150  # most of them are errors
    bad = [(label, m) for label, m in collected if python_message_problems(m)]
    assert not bad, "\n".join(f"{label}: {m}" for label, m in bad)


def test_library_errors_name_the_option_keys(tmp_path):
    with pytest.raises(ValueError, match=r"^mask: unknown mask component 'magic'|magic"):
        twoview.pose(SMALL0, SMALL1, KS, mask="sift+magic")
    with pytest.raises(ValueError, match=r"camera1"):
        twoview.pose(SMALL0, SMALL1[:100], KS)
    study = tmp_path / "s.yaml"
    study.write_text("datasets:\n  - {type: tum, path: '${TWOVIEW_DATA}/x'}\nmethods:\n  - {name: a}\n")
    with pytest.raises(ValueError, match=r"^jobs: must be at least 1"):
        twoview.run_study(study, tmp_path / "o.jsonl", jobs=0)
    with pytest.raises(ValueError, match=r"^group_by: needs at least one field"):
        twoview.report([{"dataset": "d", "pair": "p", "method": "m", "status": "ok"}], group_by=[])
    with pytest.raises(ValueError, match=r"^alpha 2"):
        twoview.compare([{"dataset": "d", "pair": "p", "method": "m", "status": "ok"}], "m", "n", alpha=2)
    saved = os.environ.pop("TWOVIEW_DATA", None)
    try:
        with pytest.raises(ValueError, match=r"give the data root as `data_root`, or export TWOVIEW_DATA"):
            twoview.run_study(study, tmp_path / "o.jsonl")
    finally:
        if saved is not None:
            os.environ["TWOVIEW_DATA"] = saved
