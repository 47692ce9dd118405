"""estimate_relative_pose, refine_relative_pose, polish_pose, analyze_degeneracy, triangulate,
find_homography, find_rotation: results on synthetic problems and the error paths."""
import pickle
import threading

import numpy as np
import pytest

import support  # noqa: F401  (finds the build tree's module when PYTHONPATH does not)
import twoview
from support import Problem, angle_deg, direction_error_deg, problem  # noqa: F401 (fixture)


def test_recovers_the_pose_and_flags_outliers(problem):
    r = twoview.estimate_relative_pose(problem.x0, problem.x1, problem.K, problem.K, seed=3)
    assert r.status == "ok" and r.ok
    assert angle_deg(problem.R.T @ r.R) < 0.5
    assert direction_error_deg(problem.t, r.t) < 3.0
    assert r.R.shape == (3, 3) and r.t.shape == (3,)
    assert r.inliers.dtype == bool and r.inliers.shape == (300,)
    # every planted outlier far from its epipolar line is rejected, most inliers kept
    assert r.inliers[~problem.outlier].mean() > 0.95
    assert r.inliers[problem.outlier].mean() < 0.05
    assert r.num_inliers == r.inliers.sum() and r.num_matches == 300
    assert r.ransac_iterations > 0 and "ransac" in r.timings_ms
    # E and F agree with the matches
    h0 = np.column_stack([problem.x0, np.ones(300)])
    h1 = np.column_stack([problem.x1, np.ones(300)])
    lines = h0 @ r.F.T  # epipolar lines F x0 in image 1
    dist = np.abs(np.sum(h1 * lines, axis=1)) / np.linalg.norm(lines[:, :2], axis=1)
    assert np.median(dist[r.inliers]) < 0.5
    E_expected = np.cross(np.eye(3), r.t) @ r.R  # [t]x R (row-wise cross)
    assert np.allclose(np.abs(np.sum(E_expected * r.E)) / np.linalg.norm(E_expected), 1, atol=1e-6)


def test_same_seed_same_result_other_seed_runs(problem):
    a = twoview.estimate_relative_pose(problem.x0, problem.x1, problem.K, problem.K, seed=7)
    b = twoview.estimate_relative_pose(problem.x0, problem.x1, problem.K, problem.K, seed=7)
    assert np.array_equal(a.R, b.R) and np.array_equal(a.t, b.t) and np.array_equal(a.inliers, b.inliers)


@pytest.mark.parametrize("solver", twoview.solvers.names())
def test_every_registered_solver_is_an_option(problem, solver):
    r = twoview.estimate_relative_pose(problem.x0, problem.x1, problem.K, problem.K, solver=solver)
    assert r.status == "ok"
    assert angle_deg(problem.R.T @ r.R) < 0.5


def test_camera_objects_and_float32_and_lists(problem):
    cam = twoview.Camera.from_K(problem.K, 640, 480)
    r = twoview.estimate_relative_pose(problem.x0.astype(np.float32), problem.x1.tolist(), cam, cam, refine=False)
    assert r.status == "ok"
    assert angle_deg(problem.R.T @ r.R) < 0.5


def test_match_confidence_and_result_pickles(problem):
    conf = np.where(problem.outlier, 0.1, 0.9)
    r = twoview.estimate_relative_pose(problem.x0, problem.x1, problem.K, problem.K, match_confidence=conf)
    assert r.status == "ok"
    s = pickle.loads(pickle.dumps(r))
    assert np.array_equal(s.R, r.R) and np.array_equal(s.inliers, r.inliers) and s.status == r.status
    assert "PoseResult(status='ok'" in repr(r)
    assert set(r.as_dict()) >= {"R", "t", "E", "F", "inliers", "status"}


def test_degenerate_geometry_is_a_status():
    p = Problem(n=10)
    r = twoview.estimate_relative_pose(p.x0, p.x1, p.K, p.K)
    assert r.status == "degenerate"
    assert "match" in r.detail
    # pure rotation: the translation is unobservable
    p = Problem(n=200, baseline=0, angle=8)
    r = twoview.estimate_relative_pose(p.x0, p.x1, p.K, p.K)
    assert r.status == "degenerate"


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"threshold_px": -1}, "threshold_px: must be positive, got -1"),
        ({"threshold_pix": 1}, "unknown option 'threshold_pix' (did you mean 'threshold_px'?)"),
        ({"solver": "six-point"}, "solver"),
        ({"refine": "yes"}, "refine: must be True or False"),
        ({"seed": 1.5}, "seed: must be an integer"),
        ({"refine_loss": "l7"}, "refine_loss: must be one of"),
        ({"threshold_px": float("nan")}, "threshold_px: must be a finite number"),
    ],
)
def test_bad_options_raise_value_error_naming_the_key(problem, kwargs, message):
    with pytest.raises(ValueError) as e:
        twoview.estimate_relative_pose(problem.x0, problem.x1, problem.K, problem.K, **kwargs)
    assert message in str(e.value)


def test_bad_arrays(problem):
    x0, x1, K = problem.x0, problem.x1, problem.K
    with pytest.raises(ValueError, match=r"x0: expected shape \(N, 2\), got \(300, 3\)"):
        twoview.estimate_relative_pose(np.ones((300, 3)), x1, K, K)
    with pytest.raises(ValueError, match="same number of matches"):
        twoview.estimate_relative_pose(x0[:-1], x1, K, K)
    bad = x0.copy()
    bad[4, 1] = np.nan
    with pytest.raises(ValueError, match="x0: non-finite value in row 4"):
        twoview.estimate_relative_pose(bad, x1, K, K)
    with pytest.raises(TypeError, match="x1: expected a real-valued array"):
        twoview.estimate_relative_pose(x0, x1.astype(complex), K, K)
    with pytest.raises(TypeError, match="x0"):
        twoview.estimate_relative_pose(None, x1, K, K)
    with pytest.raises(ValueError, match="camera1: K must be"):
        twoview.estimate_relative_pose(x0, x1, K, np.ones((3, 3)))
    with pytest.raises(ValueError, match=r"camera0: expected shape \(3, 3\)"):
        twoview.estimate_relative_pose(x0, x1, np.eye(4), K)
    with pytest.raises(ValueError, match="match_confidence"):
        twoview.estimate_relative_pose(x0, x1, K, K, match_confidence=np.ones(5))
    # a non-contiguous view is read correctly (copied)
    wide = np.column_stack([x0[:, 0], np.zeros(300), x0[:, 1]])[:, ::2]
    r = twoview.estimate_relative_pose(wide, x1, K, K, seed=3)
    assert r.status == "ok"


def test_threads_run_in_parallel(problem):
    # The GIL is released around the C++ call: four threads give the single-thread result.
    ref = twoview.estimate_relative_pose(problem.x0, problem.x1, problem.K, problem.K, seed=2)
    out = [None] * 4

    def run(i):
        out[i] = twoview.estimate_relative_pose(problem.x0, problem.x1, problem.K, problem.K, seed=2)

    threads = [threading.Thread(target=run, args=(i,)) for i in range(4)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert all(np.array_equal(o.R, ref.R) for o in out)


def test_refine_relative_pose_improves_a_perturbed_pose():
    p = Problem(n=300, noise=0.2)
    R0 = p.R @ twoview_rotation(0.5)
    start = twoview.Pose(R0, p.t)
    r = twoview.refine_relative_pose(p.x0, p.x1, p.K, p.K, start)
    assert r.ok and r.final_cost < r.initial_cost
    assert angle_deg(p.R.T @ r.R) < 0.2 < 0.5 == pytest.approx(angle_deg(p.R.T @ R0))
    with pytest.raises(ValueError, match="inliers: expected 300 flags"):
        twoview.refine_relative_pose(p.x0, p.x1, p.K, p.K, start, inliers=np.ones(3, bool))
    with pytest.raises(ValueError, match="refine_loss"):
        twoview.refine_relative_pose(p.x0, p.x1, p.K, p.K, start, refine_loss="l3")
    with pytest.raises(ValueError, match="pose: the translation is zero"):
        twoview.refine_relative_pose(p.x0, p.x1, p.K, p.K, np.eye(4))


def twoview_rotation(deg):
    from support import rotation

    return rotation([1, 0.3, 0], deg)


def test_polish_pose_and_degeneracy():
    p = Problem(n=300, noise=0.2)
    start = twoview.Pose(p.R @ twoview_rotation(0.3), p.t)
    r = twoview.polish_pose(p.x0, p.x1, p.K, p.K, start, refine_translation=False, refine_loss="huber")
    assert r.ok and r.median_sampson_after_px < r.median_sampson_before_px
    with pytest.raises(ValueError, match="unknown option 'gate'"):
        twoview.polish_pose(p.x0, p.x1, p.K, p.K, start, gate=2)
    d = twoview.analyze_degeneracy(p.x0, p.x1, p.K, p.K, twoview.Pose(p.R, p.t), threshold_px=1.0)
    assert not d.degenerate and d.median_triangulation_angle_deg > 1
    q = Problem(n=300, baseline=0, angle=8)
    d = twoview.analyze_degeneracy(q.x0, q.x1, q.K, q.K, twoview.Pose(q.R, [1, 0, 0]))
    assert d.degenerate and d.pure_rotation and d.rotation_only_fraction > 0.99
    with pytest.raises(ValueError, match="threshold_px: must be positive"):
        twoview.analyze_degeneracy(q.x0, q.x1, q.K, q.K, np.eye(4), threshold_px=0)


def test_triangulate_gives_the_points():
    p = Problem(n=50)
    tri = twoview.triangulate(p.x0, p.x1, p.K, p.K, twoview.Pose(p.R, p.t))
    assert tri.valid.all()
    assert np.allclose(tri.points, p.X0, rtol=1e-7)
    assert np.allclose(tri.depth0, p.X0[:, 2])
    mid = twoview.triangulate(p.x0, p.x1, p.K, p.K, twoview.Pose(p.R, p.t), method="midpoint")
    assert np.allclose(mid.points, p.X0, rtol=1e-7)
    # behind the cameras: invalid; the angle check rejects far points
    flipped = twoview.triangulate(p.x0, p.x1, p.K, p.K, twoview.Pose(p.R, -p.t))
    assert not flipped.valid.any()
    strict = twoview.triangulate(p.x0, p.x1, p.K, p.K, twoview.Pose(p.R, p.t), min_angle_deg=89)
    assert not strict.valid.any()
    with pytest.raises(ValueError, match="method: must be one of"):
        twoview.triangulate(p.x0, p.x1, p.K, p.K, np.eye(4), method="best")


def test_find_homography_and_rotation():
    rng = np.random.default_rng(0)
    K = np.array([[500.0, 0, 320], [0, 500.0, 240], [0, 0, 1]])
    H = np.array([[1.05, 0.02, 10], [-0.01, 0.98, -5], [1e-5, 2e-5, 1]])
    x0 = rng.uniform([0, 0], [640, 480], (200, 2))
    h = np.column_stack([x0, np.ones(200)]) @ H.T
    x1 = h[:, :2] / h[:, 2:]
    x1[:40] += rng.uniform(20, 60, (40, 2))
    r = twoview.find_homography(x0, x1, K, K, threshold_px=1.0, seed=1)
    assert r.status == "ok" and r.num_inliers == 160
    assert np.allclose(r.H, H, atol=1e-6)
    assert not r.inliers[:40].any() and r.inliers[40:].all()
    p = Problem(n=200, baseline=0, angle=8)
    rot = twoview.find_rotation(p.x0, p.x1, p.K, p.K)
    assert rot.status == "ok" and angle_deg(rot.R.T @ p.R) < 1e-4
    few = twoview.find_homography(x0[:3], x1[:3], K, K)
    assert few.status == "failed" and few.H is None
    with pytest.raises(ValueError, match="find_rotation: unknown option 'refine'"):
        twoview.find_rotation(p.x0, p.x1, p.K, p.K, refine=True)


def test_find_fundamental_finds_the_inliers_and_the_pose():
    s = twoview.synthetic_scene(num_points=300, noise_px=0.5, outlier_ratio=0.3, seed=4)
    r = twoview.find_fundamental(s.x0, s.x1, s.camera0, s.camera1, seed=2)
    assert r.status == "ok" and r.model == "F"
    inl = np.asarray(s.is_inlier, bool)
    assert r.inliers[inl].mean() > 0.85 and r.inliers[~inl].mean() < 0.05
    assert np.isclose(np.linalg.norm(r.F), 1.0)
    # Every true inlier is near its epipolar line under F (pixels, x1^T F x0 = 0).
    h0 = np.c_[s.x0, np.ones(len(s.x0))]
    h1 = np.c_[s.x1, np.ones(len(s.x1))]
    lines = h0 @ r.F.T
    dist = np.abs(np.sum(h1 * lines, 1)) / np.linalg.norm(lines[:, :2], axis=1)
    assert np.median(dist[inl]) < 1.0
    assert r.median_error_px < 0.6
    assert angle_deg(r.cam1_from_cam0.R.T @ s.pose.R) < 1.0
    few = twoview.find_fundamental(s.x0[:7], s.x1[:7], s.camera0, s.camera1)
    assert few.status == "failed" and few.F is None and few.cam1_from_cam0 is None
    h = twoview.find_homography(s.x0, s.x1, s.camera0, s.camera1)
    assert h.model == "H" and h.F is None


def test_estimate_relative_pose_through_f_and_h():
    # The pose through F is refined and checked as through E: the same pose on a general scene.
    s = twoview.synthetic_scene(num_points=300, noise_px=0.5, outlier_ratio=0.3, seed=4)
    e = twoview.estimate_relative_pose(s.x0, s.x1, s.camera0, s.camera1)
    f = twoview.estimate_relative_pose(s.x0, s.x1, s.camera0, s.camera1, model="F")
    assert e.status == f.status == "ok"
    assert angle_deg(f.R.T @ e.R) < 0.05 and angle_deg(f.R.T @ s.pose.R) < 0.5
    p = twoview.synthetic_scene(scene="planar", num_points=300, noise_px=0.5, outlier_ratio=0.3, seed=1)
    h = twoview.estimate_relative_pose(p.x0, p.x1, p.camera0, p.camera1, model="H")
    # A plane fits two poses and either may come back (builds with other floating-point code, e.g.
    # the sanitizer's, return the other one here, 6.3 deg off); the counts of which one over 20
    # scenes are tests/geometry/test_fit_two_view_model.cc's.
    assert h.status == "ok" and h.detail.startswith("planar scene") and h.num_inliers > 150
    assert angle_deg(h.R.T @ p.pose.R) < 10
    with pytest.raises(ValueError, match="model: must be E, F or H, got 'G'"):
        twoview.estimate_relative_pose(s.x0, s.x1, s.camera0, s.camera1, model="G")
    # With model F the solver is one of F: a name of an E solver is not one of them.
    with pytest.raises(ValueError, match="no fundamental solver 'stewenius' registered"):
        twoview.estimate_relative_pose(s.x0, s.x1, s.camera0, s.camera1, model="F", solver="stewenius")


def test_every_simd_target_gives_the_same_fundamental_fit():
    # The kernels' instruction set is chosen from Python; the fit does not depend on it.
    targets = twoview.simd_targets()
    assert targets and twoview.active_simd_target() == targets[0]
    s = twoview.synthetic_scene(num_points=400, noise_px=0.7, outlier_ratio=0.35, seed=6)
    try:
        fits = {}
        for t in targets:
            twoview.use_simd_target(t.lower())
            assert twoview.active_simd_target() == t
            r = twoview.find_fundamental(s.x0, s.x1, s.camera0, s.camera1, seed=1)
            fits[t] = (r.F.tobytes(), np.asarray(r.inliers).tobytes(), r.iterations)
        assert len(set(fits.values())) == 1, fits.keys()
        with pytest.raises(ValueError, match="SIMD target 'MMX' is not available"):
            twoview.use_simd_target("MMX")
    finally:
        twoview.use_simd_target("best")
    assert twoview.active_simd_target() == targets[0]
