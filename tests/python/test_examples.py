"""The scripts of examples/ run and succeed (each checks its own results and exits non-zero
otherwise)."""
import os
import pathlib
import subprocess
import sys

import pytest

import support  # noqa: F401  (finds the build tree's module when PYTHONPATH does not)
import twoview

ROOT = pathlib.Path(__file__).resolve().parents[2]
# The folder holding the package twoview, for the scripts run in a subprocess.
MODULE_PATH = str(pathlib.Path(twoview.__file__).resolve().parents[1])


@pytest.mark.parametrize("script, expect", [
    ("mask_study_numpy_flow.py", "sift+fb"),
    ("unit_test_a_solver.py", "stewenius"),
    ("baseline_study.py", "opencv-ransac"),
])
def test_example_runs(script, expect, tmp_path):
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=MODULE_PATH)
    args = [sys.executable, str(ROOT / "examples" / script)]
    if script == "baseline_study.py":
        args.append(str(tmp_path))
    done = subprocess.run(args, env=env, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout + done.stderr
    assert expect in done.stdout
    if script == "baseline_study.py":
        assert (tmp_path / "errors.png").stat().st_size > 1000
