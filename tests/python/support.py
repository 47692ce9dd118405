"""Shared helpers of the suites of the module twoview: a synthetic two-view problem in numpy,
the shipped sample pair, and the fixtures `problem` and `binary` (the built `twoview` program,
TWOVIEW_BINARY as ctest sets it). Imported before twoview: when PYTHONPATH does not name the
build tree, it adds TWOVIEW_PYTHONPATH or <source>/build/python."""
import importlib.util
import os
import pathlib
import shutil
import sys

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SAMPLE = ROOT / "data" / "sample" / "tum_fr3"


def _locate_module():
    if importlib.util.find_spec("twoview") is not None:
        return
    for folder in (os.environ.get("TWOVIEW_PYTHONPATH"), ROOT / "build" / "python"):
        if folder and (pathlib.Path(folder) / "twoview" / "__init__.py").exists():
            sys.path.insert(0, str(folder))
            return


_locate_module()


def rotation(axis, angle_deg):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    a = np.deg2rad(angle_deg)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(a) * K + (1 - np.cos(a)) * K @ K


class Problem:
    """N points in front of two pinhole cameras; x0, x1 pixels, R, t (unit) cam1_from_cam0,
    the translation scaled by `baseline` (0: a pure rotation)."""

    def __init__(self, n=200, noise=0.0, outliers=0.0, seed=1, t=(0.6, 0.1, 0.2), angle=5.0, baseline=1.0):
        rng = np.random.default_rng(seed)
        self.K = np.array([[500.0, 0, 320], [0, 500.0, 240], [0, 0, 1]])
        self.R = rotation([0.2, 1.0, 0.1], angle)
        self.t = np.asarray(t, float) / np.linalg.norm(t)
        X0 = np.column_stack([rng.uniform(-2, 2, n), rng.uniform(-1.5, 1.5, n), rng.uniform(4, 10, n)])
        X1 = X0 @ self.R.T + baseline * self.t
        self.X0 = X0
        self.x0 = self.project(X0) + rng.normal(0, noise, (n, 2))
        self.x1 = self.project(X1) + rng.normal(0, noise, (n, 2))
        k = int(outliers * n)
        self.x1[:k] = rng.uniform([0, 0], [640, 480], (k, 2))
        self.outlier = np.zeros(n, bool)
        self.outlier[:k] = True

    def project(self, X):
        p = X @ self.K.T
        return p[:, :2] / p[:, 2:]


def angle_deg(R):
    return np.rad2deg(np.arccos(np.clip((np.trace(R) - 1) / 2, -1, 1)))


def direction_error_deg(a, b):
    c = np.dot(a, b) / np.linalg.norm(a) / np.linalg.norm(b)
    return np.rad2deg(np.arccos(np.clip(c, -1, 1)))


@pytest.fixture
def problem():
    return Problem(n=300, noise=0.3, outliers=0.2)


@pytest.fixture
def binary():
    path = os.environ.get("TWOVIEW_BINARY") or shutil.which("twoview")
    if not path:
        candidate = ROOT / "build" / "bin" / "twoview"
        path = str(candidate) if candidate.exists() else None
    if not path:
        pytest.skip("the twoview program is not built (TWOVIEW_BINARY unset)")
    return path
