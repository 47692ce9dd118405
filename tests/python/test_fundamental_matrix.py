"""PoseResult.F has the normalization of `twoview pose`'s JSON: K1^-T E K0^-1 scaled to
Frobenius norm 1 by a positive factor (docs/conventions.md)."""
import numpy as np

import support  # noqa: F401  (finds the build tree's module when PYTHONPATH does not)
import twoview
from support import SAMPLE, problem  # noqa: F401 (fixture)

K = np.array([[535.4, 0, 320.1], [0, 539.2, 247.6], [0, 0, 1]])


def test_estimate_relative_pose_f_is_unit_norm_with_the_sign_of_e(problem):
    r = twoview.estimate_relative_pose(problem.x0, problem.x1, problem.K, problem.K, seed=3)
    assert r.ok
    F = np.linalg.inv(problem.K).T @ r.E @ np.linalg.inv(problem.K)
    assert np.isclose(np.linalg.norm(r.F), 1, atol=1e-12)
    assert np.allclose(r.F, F / np.linalg.norm(F), atol=1e-12)  # a positive factor
    assert np.allclose(r.as_dict()["F"], r.F, atol=0)


def test_pose_f_is_the_json_f():
    r = twoview.pose(SAMPLE / "rgb0.png", SAMPLE / "rgb1.png", K)
    assert r.ok
    assert np.allclose(r.F, np.array(r.json["F"]), atol=1e-12)
