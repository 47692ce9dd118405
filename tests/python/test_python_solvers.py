"""Minimal solvers written in Python inside the library's LO-RANSAC: solver=fn for one call,
register_solver(name, fn) for a name that works wherever a solver name does (the pipeline, a
study run from Python, solvers.five_point); the sample's arrays, the GIL, errors."""
import threading

import cv2
import numpy as np
import pytest

import support  # noqa: F401  (finds the build tree's module when PYTHONPATH does not)
import twoview
from support import SAMPLE

K = np.array([[535.4, 0, 320.1], [0, 539.2, 247.6], [0, 0, 1]])
SMALL0 = cv2.resize(cv2.imread(str(SAMPLE / "rgb0.png")), (320, 240))
SMALL1 = cv2.resize(cv2.imread(str(SAMPLE / "rgb1.png")), (320, 240))
KS = np.diag([0.5, 0.5, 1.0]) @ K
SCENE = twoview.synthetic_scene(num_points=400, noise_px=0.5, outlier_ratio=0.3, seed=4)


def five_point(f0, f1):
    """The built-in solver called from Python: the same candidates as inside the loop."""
    return twoview.solvers.five_point(f0, f1)


def estimate(**options):
    return twoview.estimate_relative_pose(SCENE.x0, SCENE.x1, SCENE.camera0, SCENE.camera1, seed=0, **options)


def test_a_python_solver_gives_the_builtin_pose():
    a = estimate()
    b = estimate(solver=five_point)
    assert a.status == "ok" and b.status == "ok"
    assert np.array_equal(a.R, b.R) and np.array_equal(a.t, b.t) and np.array_equal(a.inliers, b.inliers)
    assert a.ransac_iterations == b.ransac_iterations
    samples = []

    def record(f0, f1):
        samples.append((f0.shape, f0.dtype, np.linalg.norm(f0, axis=1), np.linalg.norm(f1, axis=1)))
        return five_point(f0, f1)

    estimate(solver=record)
    assert samples and all(s[0] == (5, 3) and s[1] == np.float64 for s in samples)
    assert all(np.allclose(s[2], 1) and np.allclose(s[3], 1) for s in samples)
    # an array of candidates, and a larger sample (sample_size on the function)
    c = estimate(solver=lambda f0, f1: np.array(five_point(f0, f1)).reshape(-1, 3, 3))
    assert np.array_equal(c.R, a.R)

    def eight(f0, f1):
        return twoview.solvers.five_point(f0, f1, solver="eight-point")

    eight.sample_size = 8
    d = estimate(solver=eight)
    assert d.status == "ok" and twoview.pose_errors(SCENE.pose, d).pose_deg < 2


def test_a_registered_python_solver_works_wherever_a_name_does(tmp_path):
    twoview.register_solver("py-five-point", five_point, help="the default solver through Python")
    assert "py-five-point" in twoview.solvers.names()
    info = {s.name: s for s in twoview.solvers.info()}["py-five-point"]
    assert info.sample_size == 5 and info.help == "the default solver through Python"
    assert np.array_equal(estimate(solver="py-five-point").R, estimate().R)
    f0, f1 = SCENE.camera0.unproject(SCENE.x0[-5:]), SCENE.camera1.unproject(SCENE.x1[-5:])
    assert [E.tolist() for E in twoview.solvers.five_point(f0, f1, solver="py-five-point")] == \
        [E.tolist() for E in twoview.solvers.five_point(f0, f1)]
    # the pipeline, its stability check on two threads included
    a = twoview.pose(SMALL0, SMALL1, KS, solver="py-five-point", threads=2)
    b = twoview.pose(SMALL0, SMALL1, KS, threads=2)
    assert a.status == b.status and np.array_equal(a.R, b.R) and np.array_equal(a.t, b.t)
    assert a.json["estimator"]["solver"] == "py-five-point"
    # a study run from Python
    config = tmp_path / "study.yaml"
    config.write_text("defaults: {stability_resamples: 0}\n"
                      "datasets:\n  - {name: g, type: synthetic, count: 3, seed: 0, num_points: 300, outlier_ratio: 0.3}\n"
                      "methods:\n  - {solver: [nister-sturm, py-five-point]}\n")
    s = twoview.run_study(config, tmp_path / "r.jsonl", jobs=2)
    assert s.ran == 6 and s.errors == 0 and s.not_ok == 0
    lines = twoview.read_results(tmp_path / "r.jsonl")
    by = {}
    for line in lines:
        by.setdefault(line["pair"], {})[line["method"]] = line
    for pair in by.values():
        (x, y) = pair.values()
        assert x["cam1_from_cam0"] == y["cam1_from_cam0"]
    # a new function for the name; the sample size stays
    twoview.register_solver("py-five-point", lambda f0, f1: five_point(f0, f1))
    with pytest.raises(ValueError, match="sample_size: 'py-five-point' was registered with 5"):
        twoview.register_solver("py-five-point", five_point, sample_size=6)


def test_python_solver_errors():
    def boom(f0, f1):
        raise ZeroDivisionError("no solution here")

    with pytest.raises(ZeroDivisionError, match="no solution here") as e:
        estimate(solver=boom)
    assert any("Python solver 'python:boom'" in n for n in getattr(e.value, "__notes__", []))
    wrong = [
        (lambda f0, f1: np.eye(3), ValueError, r"solver 'python:<lambda>': expected a list of 3 x 3 essential matrices .* shape \(3, 3\)"),
        (lambda f0, f1: None, TypeError, "solver 'python:<lambda>': expected a list of 3 x 3 essential matrices.*got NoneType"),
        (lambda f0, f1: [np.eye(2)], ValueError, r"candidate 0: expected shape \(3, 3\), got \(2, 2\)"),
        (lambda f0, f1: [np.eye(3), "E"], TypeError, "candidate 1: expected a 3 x 3 array of numbers, got str"),
        (lambda f0, f1: [np.full((3, 3), np.nan)], ValueError, "candidate 0: non-finite entry"),
    ]
    for fn, error, message in wrong:
        with pytest.raises(error, match=message):
            estimate(solver=fn)
    # raised inside the stability check's worker threads: it reaches the caller
    calls = [0]

    def late(f0, f1):
        calls[0] += 1
        if calls[0] > 400:
            raise KeyError("late failure")
        return five_point(f0, f1)

    twoview.register_solver("py-late", late)
    with pytest.raises(KeyError, match="late failure"):
        twoview.pose(SMALL0, SMALL1, KS, solver="py-late", threads=2, stability_resamples=10)
    assert calls[0] > 400
    with pytest.raises(ValueError, match="model: must be E, F or H, got 'G'"):
        twoview.register_solver("py-g", five_point, model="G")
    with pytest.raises(ValueError, match="sample_size: must be 7 to 64"):
        twoview.register_solver("py-f", five_point, model="F", sample_size=5)
    with pytest.raises(ValueError, match="name: 'stewenius' is a solver of the library"):
        twoview.register_solver("stewenius", five_point)
    with pytest.raises(ValueError, match="sample_size: must be 5 to 64"):
        twoview.register_solver("py-three", five_point, sample_size=3)
    with pytest.raises(ValueError, match="name: 'a b' may hold"):
        twoview.register_solver("a b", five_point)
    with pytest.raises(TypeError, match="fn: expected a callable"):
        twoview.register_solver("py-none", 5)
    with pytest.raises(ValueError, match="solver: unknown essential-matrix solver 'py-nothing'"):
        estimate(solver="py-nothing")


def test_the_gil_is_free_between_solver_calls():
    # another Python thread runs while an estimate calls a Python solver thousands of times
    done = threading.Event()
    ticks = [0]

    def other():
        while not done.is_set():
            ticks[0] += 1

    t = threading.Thread(target=other)
    t.start()
    try:
        r = estimate(solver=five_point, ransac_min_iterations=500) if "ransac_min_iterations" in \
            {o.key for o in twoview.options("relative_pose")} else estimate(solver=five_point)
    finally:
        done.set()
        t.join()
    assert r.status == "ok" and ticks[0] > 100


def seven_point_cv(x0, x1):
    """OpenCV's seven-point solver on the sample's normalized points: up to three F's."""
    F, _ = cv2.findFundamentalMat(x0, x1, cv2.FM_7POINT)
    return [] if F is None else list(F.reshape(-1, 3, 3))


def test_a_python_fundamental_solver_gives_the_builtin_fit():
    # OpenCV's seven-point solver in place of ours: the same candidates up to rounding, so the
    # same inliers, iterations and F; by name after register_solver(..., model="F") too.
    calls = []

    def solver(x0, x1):
        assert x0.shape == (7, 2) and x1.shape == (7, 2) and x0.dtype == np.float64
        calls.append(1)
        return seven_point_cv(x0, x1)

    a = twoview.find_fundamental(SCENE.x0, SCENE.x1, SCENE.camera0, SCENE.camera1, seed=2)
    b = twoview.find_fundamental(SCENE.x0, SCENE.x1, SCENE.camera0, SCENE.camera1, seed=2, solver=solver)
    assert a.status == b.status == "ok"
    assert np.array_equal(a.inliers, b.inliers) and a.ransac_iterations == b.ransac_iterations
    assert len(calls) == b.ransac_iterations
    assert np.allclose(a.F * np.sign(a.F[2, 2]), b.F * np.sign(b.F[2, 2]), atol=1e-12)
    twoview.register_solver("cv-seven-point", seven_point_cv, model="F")
    c = twoview.find_fundamental(SCENE.x0, SCENE.x1, SCENE.camera0, SCENE.camera1, seed=2, solver="cv-seven-point")
    assert np.array_equal(c.inliers, b.inliers)
    with pytest.raises(ValueError, match="no fundamental solver 'nope' registered"):
        twoview.find_fundamental(SCENE.x0, SCENE.x1, SCENE.camera0, SCENE.camera1, solver="nope")
    six = lambda x0, x1: []  # noqa: E731
    six.sample_size = 6
    with pytest.raises(ValueError, match="solver.sample_size: must be 7 to 64"):
        twoview.find_fundamental(SCENE.x0, SCENE.x1, SCENE.camera0, SCENE.camera1, solver=six)
    with pytest.raises(ValueError, match="model: must be E, F or H, got 'Q'"):
        twoview.register_solver("q", seven_point_cv, model="Q")


def test_a_python_fundamental_or_homography_solver_in_the_pose_estimator():
    # model="F" with solver=fn: the seven-point step of the pose estimator, its stability
    # subsamples included; twoview.solvers.seven_point gives the built-in pose bit for bit.
    calls = []

    def seven(x0, x1):
        calls.append(1)
        return twoview.solvers.seven_point(x0, x1)

    a = estimate(model="F", stability_resamples=3)
    b = estimate(model="F", stability_resamples=3, solver=seven)
    assert a.status == b.status == "ok"
    assert np.array_equal(a.inliers, b.inliers) and a.ransac_iterations == b.ransac_iterations
    assert np.array_equal(a.cam1_from_cam0.R, b.cam1_from_cam0.R)
    assert np.array_equal(a.cam1_from_cam0.t, b.cam1_from_cam0.t)
    assert len(calls) > b.ransac_iterations  # the subsamples ran it too
    twoview.register_solver("py-seven", seven, model="F")
    c = estimate(model="F", solver="py-seven")
    assert c.status == "ok" and np.array_equal(c.inliers, estimate(model="F").inliers)
    with pytest.raises(ValueError, match="no fundamental solver 'nope' registered"):
        estimate(model="F", solver="nope")
    plane = twoview.synthetic_scene(scene="planar", num_points=300, noise_px=0.5, outlier_ratio=0.3, seed=1)

    def dlt(x0, x1):
        H, _ = cv2.findHomography(x0, x1, 0)
        return [] if H is None else [H]

    h = twoview.estimate_relative_pose(plane.x0, plane.x1, plane.camera0, plane.camera1, model="H", seed=0)
    g = twoview.estimate_relative_pose(plane.x0, plane.x1, plane.camera0, plane.camera1, model="H", seed=0,
                                       solver=dlt)
    assert h.status == g.status and np.array_equal(h.inliers, g.inliers)
    assert np.allclose(h.cam1_from_cam0.R, g.cam1_from_cam0.R, atol=1e-9)


def test_a_python_homography_solver_and_its_errors():
    plane = twoview.synthetic_scene(scene="planar", num_points=300, noise_px=0.5, outlier_ratio=0.3, seed=1)

    def dlt(x0, x1):
        H, _ = cv2.findHomography(x0, x1, 0)
        return [] if H is None else [H]

    a = twoview.find_homography(plane.x0, plane.x1, plane.camera0, plane.camera1)
    b = twoview.find_homography(plane.x0, plane.x1, plane.camera0, plane.camera1, solver=dlt)
    assert a.status == b.status == "ok" and np.array_equal(a.inliers, b.inliers)
    assert np.allclose(a.H, b.H, atol=1e-9)

    def wrong(x0, x1):
        return [np.eye(2)]

    with pytest.raises(ValueError, match=r"solver 'python:wrong': candidate 0: expected shape \(3, 3\)"):
        twoview.find_homography(plane.x0, plane.x1, plane.camera0, plane.camera1, solver=wrong)

    def broken(x0, x1):
        raise ZeroDivisionError("in the user's code")

    with pytest.raises(ZeroDivisionError, match="in the user's code"):
        twoview.find_homography(plane.x0, plane.x1, plane.camera0, plane.camera1, solver=broken)
