"""The module itself: options tables as keyword arguments, docstrings and stubs generated from
them, registries, records, and the package layout of the build tree."""
import ast
import os
import pathlib
import pickle
import shutil
import subprocess

import pytest

import support  # noqa: F401  (finds the build tree's module when PYTHONPATH does not)
import twoview


def test_option_tables_are_listed_with_defaults():
    tables = twoview.option_tables()
    assert tables["relative_pose"] == "RelativePoseOptions" and "pose_pipeline" in tables
    opts = {o.key: o for o in twoview.options("relative_pose")}
    assert opts["threshold_px"].default == 1.0 and opts["threshold_px"].type == "float"
    assert opts["refine"].default is True and opts["seed"].type == "int"
    assert set(opts["refine_loss"].choices) == {"none", "huber", "cauchy"}
    # the pipeline table nests the estimator's keys, flat
    assert {"matcher", "mask", "threshold_px", "solver"} <= {o.key for o in twoview.options("pose_pipeline")}
    with pytest.raises(ValueError, match="options: unknown table 'nope'"):
        twoview.options("nope")


def test_docstrings_list_every_option_with_its_default():
    doc = twoview.estimate_relative_pose.__doc__
    for o in twoview.options("relative_pose"):
        assert f"    {o.key}: {o.type} = {o.default!r}" in doc
    assert "matcher: str = 'dis'" in twoview.pose.__doc__
    assert "scene: str = 'general'" in twoview.synthetic_scene.__doc__
    assert "alignment: str = '7dof'" in twoview.eval_trajectory.__doc__


def test_stubs_in_the_package_parse_and_carry_the_options():
    folder = pathlib.Path(twoview.__file__).parent
    assert (folder / "py.typed").exists()
    text = (folder / "__init__.pyi").read_text()
    ast.parse(text)
    ast.parse((folder / "solvers.pyi").read_text())
    line = next(l for l in text.splitlines() if l.startswith("def estimate_relative_pose("))
    # a solver name, or a Python function (solver=fn) in estimate_relative_pose
    assert "threshold_px: float = 1.0" in line and "solver: str | _SolverFn = 'nister-sturm'" in line
    pose_line = next(l for l in text.splitlines() if l.startswith("def pose("))
    assert "solver: str = 'nister-sturm'" in pose_line and "flow: ArrayLike | None = None" in pose_line
    assert line.endswith("-> PoseResult:") and "    def K(self) -> NDArray[numpy.float64]: ..." in text
    assert "**" not in line
    assert "def five_point(" in (folder / "solvers.pyi").read_text()


def test_registries_are_lists_with_help():
    assert twoview.solvers.names() == sorted(twoview.solvers.names())
    for listing in (twoview.matchers(), twoview.masks(), twoview.depth_methods(), twoview.datasets(),
                    twoview.solvers.info(), twoview.camera_models()):
        assert listing and all(r.name for r in listing)
    assert all(r.help for r in twoview.masks())


def test_records_behave():
    r = twoview.solvers.info()[0]
    assert r["name"] == r.name and "name" in r and set(r.keys()) == {"name", "help", "sample_size"}
    assert r.as_dict()["sample_size"] == r.sample_size
    assert pickle.loads(pickle.dumps(r)).name == r.name
    assert repr(r).startswith("Solver(")
    with pytest.raises(AttributeError, match="has no field 'nope'"):
        r.nope
    with pytest.raises(KeyError):
        r["nope"]


def test_record_kind_and_the_cpp_timer():
    assert twoview.solvers.info()[0].kind == "Solver"
    s = twoview.synthetic_scene(num_points=200, seed=1)
    seconds = twoview._twoview._time_estimate_relative_pose(s.x0, s.x1, s.camera0, s.camera1, repeats=3, seed=0)
    assert len(seconds["wall"]) == len(seconds["cpu"]) == 3 and all(t > 0 for t in seconds["wall"])
    with pytest.raises(ValueError, match="threshold_px"):
        twoview._twoview._time_estimate_relative_pose(s.x0, s.x1, s.camera0, s.camera1, threshold_px=-1)
    functions = twoview._twoview._option_functions()
    assert functions["estimate_relative_pose"] == ["relative_pose"] and "pose" in functions


@pytest.mark.skipif(shutil.which("mypy") is None, reason="mypy is not installed (Debian package mypy)")
def test_a_type_checker_reads_the_options_from_the_stubs(tmp_path):
    # An editor or mypy sees every option keyword: a typo is reported before the code runs.
    script = tmp_path / "use.py"
    script.write_text(
        "import numpy as np\nimport twoview\n"
        "r = twoview.estimate_relative_pose(np.zeros((9, 2)), np.zeros((9, 2)), np.eye(3), np.eye(3), seed=1)\n"
        "status: str = r.status\n"
        "twoview.estimate_relative_pose(np.zeros((9, 2)), np.zeros((9, 2)), np.eye(3), np.eye(3), threshold_pix=2.0)\n")
    env = dict(os.environ, PYTHONPATH=str(pathlib.Path(twoview.__file__).resolve().parents[1]))
    done = subprocess.run(["mypy", "--no-incremental", "--cache-dir", str(tmp_path / "cache"), str(script)],
                          capture_output=True, text=True, timeout=300, env=env)
    assert 'Unexpected keyword argument "threshold_pix"' in done.stdout and 'did you mean "threshold_px"' in done.stdout
    assert done.stdout.count("error:") == 1, done.stdout
