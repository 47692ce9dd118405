"""The analysis scripts. scripts/cross_residuals.py: its Sampson error and pose convention on
a synthetic scene, and a run on the shipped pair (the estimates fit their matches to a
fraction of a pixel, the ground truth within the known error of the TUM motion capture).
scripts/disparity_layers.py: per-layer errors on a synthetic disparity map."""
import importlib.util
import json
import os
import pathlib
import subprocess
import sys

import numpy as np

import support  # noqa: F401  (finds the build tree's module when PYTHONPATH does not)
import twoview  # noqa: F401  (registers this suite with the module's; TWOVIEW_BINARY is the CLI)

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "scripts" / "cross_residuals.py"


def load_script(name="cross_residuals"):
    spec = importlib.util.spec_from_file_location(name, ROOT / "scripts" / (name + ".py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_sampson_is_zero_under_the_true_pose_and_grows_with_a_wrong_one():
    cr = load_script()
    rng = np.random.default_rng(3)
    K = np.array([[500.0, 0, 320], [0, 500, 240], [0, 0, 1]])
    X0 = np.c_[rng.uniform(-2, 2, 200), rng.uniform(-1.5, 1.5, 200), rng.uniform(4, 8, 200)]
    w = np.array([0.02, -0.05, 0.01])  # a small rotation (Rodrigues)
    k = cr.skew(w / np.linalg.norm(w))
    R = np.eye(3) + np.sin(np.linalg.norm(w)) * k + (1 - np.cos(np.linalg.norm(w))) * k @ k
    t = np.array([0.3, 0.02, 0.05])
    X1 = X0 @ R.T + t  # X1 = R X0 + t: cam1_from_cam0, as `twoview pose` reports it
    x0 = X0 @ K.T
    x1 = X1 @ K.T
    m = np.c_[x0[:, :2] / x0[:, 2:], x1[:, :2] / x1[:, 2:]]
    assert np.max(cr.sampson(cr.fundamental(K, K, R, t), m)) < 1e-9
    assert np.max(cr.sampson(cr.fundamental(K, K, R, 7 * t), m)) < 1e-9  # scale-free
    # The inverse pose (cam0_from_cam1) is a different epipolar geometry: pixels off.
    assert np.median(cr.sampson(cr.fundamental(K, K, R.T, -R.T @ t), m)) > 1.0
    # 0.1 degree about the horizontal axis moves points across the (near horizontal) epipolar
    # lines by about f * 0.0017 = 0.9 px; about the vertical axis, along them (0.04 px here).
    a = np.deg2rad(0.1)
    Rx = np.array([[1, 0, 0], [0, np.cos(a), -np.sin(a)], [0, np.sin(a), np.cos(a)]])
    assert 0.5 < np.median(cr.sampson(cr.fundamental(K, K, Rx @ R, t), m)) < 1.2
    Ry = np.array([[np.cos(a), 0, np.sin(a)], [0, 1, 0], [-np.sin(a), 0, np.cos(a)]])
    assert np.median(cr.sampson(cr.fundamental(K, K, Ry @ R, t), m)) < 0.1


def test_components_find_the_turn_the_matches_ask_for():
    # A sideways pair whose camera also turns 0.3 deg about the vertical axis, scored against a
    # "ground truth" of R = I: the free fit recovers the turn, holding that component costs
    # error, holding the others does not, and t under the true rotation is the true t.
    cr = load_script()
    rng = np.random.default_rng(5)
    K = np.array([[500.0, 0, 320], [0, 500, 240], [0, 0, 1]])
    X0 = np.c_[rng.uniform(-3, 3, 400), rng.uniform(-2, 2, 400), rng.uniform(4, 12, 400)]
    a = np.deg2rad(-0.3)
    Ry = np.array([[np.cos(a), 0, np.sin(a)], [0, 1, 0], [-np.sin(a), 0, np.cos(a)]])
    t = np.array([-1.0, 0.0, 0.0])
    X1 = X0 @ Ry.T + t
    x0, x1 = X0 @ K.T, X1 @ K.T
    m = np.c_[x0[:, :2] / x0[:, 2:], x1[:, :2] / x1[:, 2:]] + rng.normal(0, 0.05, (400, 4))
    c = cr.components(K, K, np.eye(3), t, m)
    assert abs(c["w_deg"][1] + 0.3) < 0.05 and abs(c["w_deg"][0]) < 0.05 and abs(c["w_deg"][2]) < 0.05
    assert c["y held"] > 1.5 * c["free"]
    assert c["x held"] < 1.2 * c["free"] and c["z held"] < 1.2 * c["free"]
    assert c["free t_deg"] < 0.5
    # Under the true rotation the fitted t is the true one.
    assert cr.components(K, K, Ry, t, m)["gt rotation t_deg"] < 0.2


def test_runs_on_the_shipped_pair(tmp_path):
    out = tmp_path / "cross.json"
    env = dict(os.environ, TWOVIEW_BINARY=os.environ.get("TWOVIEW_BINARY", str(ROOT / "build" / "bin" / "twoview")))
    done = subprocess.run([sys.executable, str(SCRIPT), "--sets", "sample", "--json", str(out),
                           "--methods", "default=;sift=--matcher sift"],
                          env=env, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout + done.stderr
    assert "| sample | default |" in done.stdout and "| sample | sift |" in done.stdout
    rows = {r["matches"]: r for r in json.loads(out.read_text())["sample"]}
    assert set(rows) == {"default", "sift"}
    for source, r in rows.items():
        assert r["n"] > 200
        px = r["median_px"]
        assert px[source] < 0.3  # each pose fits its own inliers (measured 0.07 and 0.14)
        other = "sift" if source == "default" else "default"
        assert px[other] < 0.3  # and the other method's (measured 0.13 and 0.07)
        assert 0.1 < px["ground truth"] < 1.0  # the motion capture's own error (measured 0.35, 0.34)


def test_bad_method_list_is_named():
    done = subprocess.run([sys.executable, str(SCRIPT), "--sets", "sample", "--methods", "default"],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode != 0 and "NAME=ARGS" in done.stderr


def test_disparity_layers_reports_each_layers_median_error_and_share():
    dl = load_script("disparity_layers")
    gt = np.zeros((100, 100))
    gt[:, :60] = 5.0  # two integer layers and an unknown strip
    gt[:, 60:95] = 9.0
    rng = np.random.default_rng(1)
    noise = rng.uniform(-0.1, 0.1, gt.shape)
    method = {"a": gt + 0.5 + noise, "b": gt + noise}
    method["b"][:, 60:95][:, :7] = np.nan  # holes are left out of that method's numbers
    rows = dl.layers(gt, method, min_pixels=1000)
    assert [(v, n) for v, n, _ in rows] == [(5.0, 6000), (9.0, 3500)]
    for _, _, cells in rows:
        assert abs(cells["a"][0] - 0.5) < 0.02 and cells["a"][1] == 0.0  # all 0.4-0.6 px off
        assert abs(cells["b"][0]) < 0.02 and cells["b"][1] == 1.0
    assert dl.layers(gt, method, min_pixels=4000)[0][0] == 5.0 and len(dl.layers(gt, method, min_pixels=4000)) == 1


def test_interval_coverage_counts_intervals_that_contain_the_whole_set(tmp_path):
    """scripts/interval_coverage.py on 60 synthetic pairs: subsets of 58 pairs nearly are the
    population, so every 95 % interval holds its value; 1 % intervals are a point-like sliver
    around each subset's own value and miss it in most subsets."""
    config = tmp_path / "s.yaml"
    config.write_text(
        "name: s\noutput: s.jsonl\ndefaults: {stability_resamples: 0}\n"
        "datasets:\n  - {name: general, type: synthetic, count: 60, seed: 5, num_points: 60,"
        " noise_px: 2.0, outlier_ratio: 0.4}\nmethods:\n  - {name: default}\n")
    twoview.run_study(str(config), str(tmp_path / "s.jsonl"), jobs=2)
    binary = os.environ.get("TWOVIEW_BINARY", str(ROOT / "build" / "bin" / "twoview"))
    script = ROOT / "scripts" / "interval_coverage.py"

    def run(*args):
        done = subprocess.run([sys.executable, str(script), str(tmp_path / "s.jsonl"),
                               "--twoview", binary, "--samples", "10", *args],
                              capture_output=True, text=True, timeout=300)
        assert done.returncode == 0, done.stdout + done.stderr
        return json.loads(done.stdout)

    wide = run("--size", "58")
    assert wide["pairs"] == 60 and wide["samples"] == 10
    assert 0 < wide["population_value"] < 100
    assert wide["coverage"] == 1.0 and wide["misses"] == []
    narrow = run("--size", "30", "--ci", "1")
    assert narrow["coverage"] <= 0.5 and len(narrow["misses"]) == round(10 * (1 - narrow["coverage"]))
    bad = subprocess.run([sys.executable, str(script), str(tmp_path / "s.jsonl"), "--twoview",
                          binary, "--size", "60"], capture_output=True, text=True, timeout=60)
    assert bad.returncode != 0 and "--size 60: must be below the 60 pairs" in bad.stderr


def test_compare_fundamental_sampson_is_the_records_error_in_pixels():
    """scripts/compare_fundamental.py scores an F between pixels; on find_fundamental's F it
    gives the record's median error (the library's Sampson error between normalized points,
    weighted to pixels) and zero for noise-free matches."""
    cf = load_script("compare_fundamental")
    s = twoview.synthetic_scene(num_points=200, noise_px=0.5, outlier_ratio=0.2, seed=8)
    r = twoview.find_fundamental(s.x0, s.x1, s.camera0, s.camera1, seed=0)
    assert r.status == "ok"
    d = cf.sampson_px(r.F, s.x0[r.inliers], s.x1[r.inliers])
    assert np.isclose(np.median(d), r.median_error_px, rtol=1e-6)
    clean = twoview.synthetic_scene(num_points=50, noise_px=0.0, outlier_ratio=0.0, seed=8)
    K0, K1 = clean.camera0.K, clean.camera1.K
    R, t = clean.pose.R, clean.pose.t
    tx = np.array([[0, -t[2], t[1]], [t[2], 0, -t[0]], [-t[1], t[0], 0]])
    F = np.linalg.inv(K1).T @ tx @ R @ np.linalg.inv(K0)
    assert np.max(cf.sampson_px(F, clean.x0, clean.x1)) < 1e-6
    rot, trans = cf.pose_errors(F, K0, K1, clean.x0, clean.x1, np.ones(50, bool), clean.pose)
    assert rot < 1e-4 and trans < 1e-3


def test_bound_coverage_finds_the_factor_of_bounds_too_small_by_two(tmp_path):
    """scripts/bound_coverage.py on 100 ok lines whose squared distances are chi2(5) quantiles
    times 4 (every bound half as wide as it should be): the bounds scaled by 2 cover 95 %, the
    bounds as they are the chi2(5) probability of a quarter of the 95 % quantile, and the factor
    for 95 % is 2; lines that are not ok are left out, gross and ambiguous poses counted."""
    from scipy.stats import chi2
    lines = []
    for i in range(100):
        gross = i >= 97
        lines.append({"method": "m", "motion": "planar" if i % 2 else "general", "status": "ok",
                      "num_inliers": 50 + 20 * i,
                      "detail": "two-fold planar ambiguity (both poses in front)" if i == 99 else "",
                      "errors": {"pose_mahalanobis_sq": 4 * chi2.ppf((i + 0.5) / 100, 5),
                                 "rotation_deg": 0.1, "translation_deg": 30.0 if gross else 1.0}})
    lines.append({"method": "m", "status": "degenerate", "errors": {}})
    results = tmp_path / "r.jsonl"
    results.write_text("".join(json.dumps(r) + "\n" for r in lines))
    out = tmp_path / "out.json"
    script = ROOT / "scripts" / "bound_coverage.py"
    done = subprocess.run([sys.executable, str(script), str(results), "--factors", "1,2",
                           "--json", str(out)], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stdout + done.stderr
    [s] = json.loads(out.read_text())
    assert s["lines"] == 101 and s["ok"] == 100
    assert s["in95_by_factor"]["2.0"] == 95.0
    expected = 100 * np.mean([(i + 0.5) / 100 < chi2.cdf(chi2.ppf(0.95, 5) / 4, 5)
                              for i in range(100)])
    assert s["in95_by_factor"]["1.0"] == expected and 20 < expected < 35
    assert abs(s["factor_for_95"] - 2.0) < 0.05
    assert s["gross"] == 3 and s["ambiguous"] == 1 and s["ambiguous_gross"] == 1
    assert s["median_normalized_error_by_inliers"]["0-100"]["poses"] == 3
    assert "| m | 100 | " in done.stdout
    grouped = subprocess.run([sys.executable, str(script), str(results), "--group-by", "motion"],
                             capture_output=True, text=True, timeout=60)
    assert "| m | general | 50 |" in grouped.stdout and "| m | planar | 50 |" in grouped.stdout
    bad = subprocess.run([sys.executable, str(script), str(results), "--factors", "0,2"],
                         capture_output=True, text=True, timeout=60)
    assert bad.returncode != 0 and "--factors: every factor must be positive" in bad.stderr
