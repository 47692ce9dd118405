"""Reports with bootstrap intervals and paired comparisons: twoview.report(ci=, bootstrap=, seed=)
and twoview.compare, whose Wilcoxon p-values are checked against scipy.stats.wilcoxon."""
import numpy as np
import pytest

import support  # noqa: F401  (finds the build tree's module when PYTHONPATH does not)
import twoview

stats = pytest.importorskip("scipy.stats")


def lines_of(errors_a, errors_b, dataset="d"):
    """Result lines of methods A and B with the given per-pair pose errors (None: a failure)."""
    out = []
    for method, index, errors in (("A", 0, errors_a), ("B", 1, errors_b)):
        for i, e in enumerate(errors):
            line = {"dataset": dataset, "pair": f"p{i:03d}", "method": method,
                    "method_index": index, "dataset_index": 0, "status": "ok" if e is not None else "failed"}
            if e is not None:
                e = float(e)
                line["errors"] = {"rotation_deg": e, "translation_deg": e, "pose_deg": e}
            out.append(line)
    return out


def compare_differences(d):
    """twoview.compare on A = 90 + d, B = 90, and the differences A - B as numpy computes them."""
    a = [90.0 + float(x) for x in d]
    b = [90.0] * len(d)
    (c,) = twoview.compare(lines_of(a, b), "A", "B", ci=0)
    return c, np.array(a) - np.array(b)


RNG = np.random.default_rng(7)
CASES = {
    "exact, no ties": RNG.normal(0.3, 1.0, 12),
    "exact, zeros dropped": np.r_[RNG.normal(0.5, 1.0, 15), np.zeros(4)],
    "approx, ties": np.array([1, 1, 1, -1, 2, 2, -2, 3, 3, 3, -4, 5, 5, 6], float),
    "approx, ties and zeros": np.r_[RNG.integers(-4, 7, 30).astype(float), np.zeros(3)],
    "approx, n = 40": RNG.normal(0.4, 1.0, 40),
    "approx, n = 26, one sign": RNG.uniform(0.1, 5.0, 26),
}


@pytest.mark.parametrize("name", list(CASES))
def test_wilcoxon_p_equals_scipy(name):
    c, d = compare_differences(CASES[name])
    nonzero = d[d != 0]
    _, counts = np.unique(np.abs(nonzero), return_counts=True)
    exact = len(nonzero) <= 25 and counts.max() == 1
    assert c.exact == exact
    # Wilcoxon's zero method: the zeros are dropped, so the exact test runs on the others.
    if exact:
        ref = stats.wilcoxon(nonzero, method="exact")
    else:
        ref = stats.wilcoxon(d, zero_method="wilcox", correction=True, method="approx")
    assert c.p_value == pytest.approx(ref.pvalue, abs=1e-6, rel=0)
    assert c.statistic == pytest.approx(ref.statistic)
    assert c.wilcoxon_n == len(nonzero)
    assert c.ties == len(d) - len(nonzero)
    assert c.wins == int((d < 0).sum()) and c.losses == int((d > 0).sum())
    assert np.array_equal(c.differences, d)


def test_compare_returns_numbers():
    rng = np.random.default_rng(1)
    good = list(rng.uniform(0.5, 4.5, 50))
    worse = [10 * e if i % 10 else e for i, e in enumerate(good)]
    (same,) = twoview.compare(lines_of(good, good), "A", "B", seed=3)
    assert same.n == 50 and same.ties == 50 and same.p_value >= 0.5 and same.better is None
    assert same.verdict == "no significant difference at 5 %"
    assert all(same.auc_diff_lo[k] <= 0 <= same.auc_diff_hi[k] for k in (5, 10, 20))
    (c,) = twoview.compare(lines_of(good, worse), "A", "B", bootstrap=500)
    assert c.better == "A" and c.verdict == "A better" and c.p_value < 1e-6
    assert c.wins == 45 and c.ties == 5 and c.losses == 0
    assert c.auc_diff[10] == pytest.approx(c.auc_a[10] - c.auc_b[10])
    assert c.auc_a[10] == pytest.approx(100 * twoview.pose_auc(good, [10])[0])
    assert 0 < c.auc_diff_lo[10] < c.auc_diff[10] < c.auc_diff_hi[10]
    # Seeded: the same seed gives the same interval, another seed another one.
    again = twoview.compare(lines_of(good, worse), "A", "B", bootstrap=500)[0]
    other = twoview.compare(lines_of(good, worse), "A", "B", bootstrap=500, seed=1)[0]
    assert again.auc_diff_lo == c.auc_diff_lo and other.auc_diff_lo != c.auc_diff_lo
    # A failure counts as 180 deg.
    (f,) = twoview.compare(lines_of([None, 1.0], [2.0, 1.0]), "A", "B", ci=0)
    assert list(f.differences) == [178.0, 0.0] and f.auc_diff_lo is None


def test_compare_with_reference_holm(tmp_path):
    rng = np.random.default_rng(2)
    base = list(rng.uniform(0.5, 4.5, 40))
    lines = lines_of(base, [e * 3 for e in base])
    for i, e in enumerate(base):
        noisy = float(max(0.0, e + rng.normal(0, 0.3)))
        lines.append({"dataset": "d", "pair": f"p{i:03d}", "method": "C", "method_index": 2,
                      "status": "ok", "errors": {"rotation_deg": noisy, "translation_deg": noisy,
                                                 "pose_deg": noisy}})
    rows = twoview.compare(lines, reference="A")
    assert [(r.a, r.b) for r in rows] == [("B", "A"), ("C", "A")]
    p = [r.p_value for r in rows]
    order = np.argsort(p)
    holm = np.maximum.accumulate([min(1, (2 - i) * p[j]) for i, j in enumerate(order)])
    for i, j in enumerate(order):
        assert rows[j].p_adjusted == pytest.approx(holm[i])
    assert rows[0].better == "A"
    with pytest.raises(ValueError, match="did you mean 'A'"):
        twoview.compare(lines, "a", "B")
    with pytest.raises(ValueError, match="reference alone"):
        twoview.compare(lines, "A", "B", reference="C")


def test_report_intervals_options(tmp_path):
    rng = np.random.default_rng(3)
    lines = lines_of(list(rng.uniform(0, 20, 30)), list(rng.uniform(0, 10, 30)))
    table = twoview.report(lines, bootstrap=300)
    assert "Brackets: 95 % percentile bootstrap" in table and "(300 resamples, seed 0)" in table
    assert table == twoview.report(lines, bootstrap=300)
    assert table != twoview.report(lines, bootstrap=300, seed=1)
    assert "[" not in twoview.report(lines, ci=0)
    csv = twoview.report(lines, "csv", columns=["auc10"], ci=90).splitlines()
    assert csv[0] == ("dataset,method,auc10_percent,auc10_percent_lo,auc10_percent_hi,"
                      "ci_percent,bootstrap,bootstrap_seed")
    value, lo, hi = (float(x) for x in csv[1].split(",")[2:5])
    assert lo < value < hi and csv[1].endswith(",90,2000,0")
    with pytest.raises(ValueError, match="group_by: unknown field 'methd' \\(did you mean 'method'"):
        twoview.report(lines, group_by=["methd"])
    with pytest.raises(ValueError, match="ci"):
        twoview.report(lines, ci=120)
    empty = tmp_path / "empty.jsonl"
    empty.write_text("\n\n")
    with pytest.raises(ValueError, match="results file .*empty.jsonl: no result lines"):
        twoview.report(empty)
