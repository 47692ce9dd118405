"""twoview.solvers: every registered essential-matrix solver and the small solvers, on exact
minimal problems."""
import numpy as np
import pytest

import support  # noqa: F401  (finds the build tree's module when PYTHONPATH does not)
import twoview
from support import Problem


def essential(R, t):
    tx = np.array([[0, -t[2], t[1]], [t[2], 0, -t[0]], [-t[1], t[0], 0]])
    return tx @ R


def closest(Es, E):
    E = E / np.linalg.norm(E)
    return min(min(np.linalg.norm(c / np.linalg.norm(c) - E), np.linalg.norm(c / np.linalg.norm(c) + E)) for c in Es)


def test_names_and_info():
    names = twoview.solvers.names()
    assert {"stewenius", "nister", "nister-sturm", "eight-point"} <= set(names)
    info = {s.name: s for s in twoview.solvers.info()}
    assert info["stewenius"].sample_size == 5 and info["eight-point"].sample_size == 8
    assert all(s.help for s in info.values())


@pytest.mark.parametrize("solver", twoview.solvers.names())
def test_every_solver_finds_the_true_essential_matrix(solver):
    size = {s.name: s.sample_size for s in twoview.solvers.info()}[solver]
    for seed in range(5):
        p = Problem(n=size, seed=seed)
        f0 = p.X0 * 3.0  # any length: normalized inside
        f1 = p.X0 @ p.R.T + p.t
        Es = twoview.solvers.five_point(f0, f1, solver=solver)
        assert 1 <= len(Es) <= 10
        assert closest(Es, essential(p.R, p.t)) < 1e-6
        for E in Es:
            assert E.shape == (3, 3) and np.linalg.norm(E) == pytest.approx(1)


def test_solver_errors():
    p = Problem(n=6)
    with pytest.raises(ValueError, match="needs exactly 5 correspondences, got 6"):
        twoview.solvers.five_point(p.X0, p.X0, solver="nister")
    with pytest.raises(ValueError, match="solver: unknown"):
        twoview.solvers.five_point(p.X0[:5], p.X0[:5], solver="six")
    z = p.X0[:5].copy()
    z[2] = 0
    with pytest.raises(ValueError, match="f0: row 2 is the zero vector"):
        twoview.solvers.five_point(z, p.X0[:5])
    with pytest.raises(ValueError, match="f0, f1: must hold the same number"):
        twoview.solvers.five_point(p.X0[:5], p.X0[:4])


def test_seven_and_eight_point_fundamental():
    p = Problem(n=20, seed=3)
    F_true = np.linalg.inv(p.K).T @ essential(p.R, p.t) @ np.linalg.inv(p.K)
    Fs = twoview.solvers.seven_point(p.x0[:7], p.x1[:7])
    assert 1 <= len(Fs) <= 3 and closest(Fs, F_true) < 1e-6
    F = twoview.solvers.eight_point(p.x0, p.x1)
    assert closest([F], F_true) < 1e-6 and np.linalg.matrix_rank(F, tol=1e-9) == 2
    Fw = twoview.solvers.eight_point(p.x0, p.x1, weights=np.linspace(0.5, 1, 20))
    assert closest([Fw], F_true) < 1e-6
    with pytest.raises(ValueError, match="seven_point: needs exactly 7"):
        twoview.solvers.seven_point(p.x0[:8], p.x1[:8])
    with pytest.raises(ValueError, match="eight_point: needs at least 8"):
        twoview.solvers.eight_point(p.x0[:7], p.x1[:7])


def test_normalized_point_solvers_and_pose_from_essential():
    p = Problem(n=30, seed=4)
    x0n = p.X0[:, :2] / p.X0[:, 2:]
    X1 = p.X0 @ p.R.T + p.t
    x1n = X1[:, :2] / X1[:, 2:]
    E = twoview.solvers.essential_eight_point(x0n, x1n)
    assert closest([E], essential(p.R, p.t)) < 1e-6
    pose, in_front = twoview.solvers.pose_from_essential(E, x0n, x1n)
    assert in_front == 30 and np.allclose(pose.R, p.R, atol=1e-6) and np.allclose(pose.t, p.t, atol=1e-6)
    R_only = twoview.solvers.rotation(x0n, (x0n_h := np.column_stack([x0n, np.ones(30)])) @ p.R.T[:, :2] / (x0n_h @ p.R.T[:, 2:]))
    assert np.allclose(R_only, p.R, atol=1e-9)
    H = np.array([[1.0, 0.1, 0.02], [0, 0.9, 0.01], [0.05, 0, 1]])
    h = np.column_stack([x0n, np.ones(30)]) @ H.T
    Hest = twoview.solvers.homography(x0n, h[:, :2] / h[:, 2:])
    assert np.allclose(Hest / Hest[2, 2], H, atol=1e-9)


def test_minimal_problems_of_the_cpp_generator():
    assert {"general", "near_planar", "forward", "noisy"} <= set(twoview.solvers.problem_types())
    for seed in range(3):
        p = twoview.solvers.minimal_problem("general", 5, seed=seed)
        assert p.f0.shape == (5, 3) and p.x0.shape == (5, 2)
        assert np.allclose(np.einsum("ij,jk,ik->i", p.f1, p.E, p.f0), 0, atol=1e-12)
        Es = twoview.solvers.five_point(p.f0, p.f1, solver="nister-sturm")
        assert min(twoview.solvers.distance_up_to_scale(E, p.E) for E in Es) < 1e-8
    again = twoview.solvers.minimal_problem("general", 5, seed=2)
    assert np.array_equal(again.f0, p.f0)
    assert twoview.solvers.distance_up_to_scale(p.E, -3 * p.E) < 1e-12
    with pytest.raises(ValueError, match="problem: must be one of"):
        twoview.solvers.minimal_problem("spherical")
    with pytest.raises(ValueError, match="num_points: must be at least 1"):
        twoview.solvers.minimal_problem("general", 0)
