// Report tables and paired comparisons of study results (twoview.report, twoview.compare,
// twoview.read_results), with the defaults of `twoview report`.
#include <set>
#include <string>
#include <vector>

#include "bindings.h"
#include "experiments/io/result_line.h"
#include "experiments/reports/report_compare.h"
#include "experiments/reports/report_table.h"

namespace twoview::python {
namespace {

std::vector<std::string> Paths(const py::object& obj, const std::string& name) {
  if (py::isinstance<py::str>(obj) || py::hasattr(obj, "__fspath__")) return {PathArg(obj, name)};
  std::vector<std::string> out;
  for (const auto& p : obj) out.push_back(PathArg(p, name));
  return out;
}

py::object ReadResultsFn(const py::object& paths) {
  py::list out;
  for (const nlohmann::json& line : ReadResultLines(Paths(paths, "paths")))
    out.append(JsonLoads(line.dump()));
  return out;
}

// Result lines from paths (str / PathLike / a list of them) or from a list of dicts (as
// read_results gives them): checked as a results file's lines are, repeats keeping the first.
std::vector<nlohmann::json> ResultsArg(const py::object& obj, const std::string& name) {
  if (!py::isinstance<py::list>(obj) && !py::isinstance<py::tuple>(obj))
    return ReadReportLines(Paths(obj, name));
  const py::sequence items = py::reinterpret_borrow<py::sequence>(obj);
  size_t dicts = 0;
  for (const auto& item : items) dicts += py::isinstance<py::dict>(item);
  if (dicts == 0 && py::len(items) > 0) return ReadReportLines(Paths(obj, name));
  if (dicts != py::len(items))
    ThrowType(name + ": expected paths or result lines (dicts), not a mix of both");
  std::vector<nlohmann::json> lines;
  std::set<std::string> seen;
  for (size_t i = 0; i < py::len(items); ++i) {
    nlohmann::json j = nlohmann::json::parse(JsonDumps(items[i]));
    ValidateResultLine(j, name + "[" + std::to_string(i) + "]");
    const std::string key = GroupField(j, "dataset") + "\x1f" + GroupField(j, "pair") + "\x1f" +
                            GroupField(j, "method");
    if (seen.insert(key).second) lines.push_back(std::move(j));
  }
  if (lines.empty()) ThrowValue(name + ": no result lines");
  return lines;
}

BootstrapSpec BootstrapArg(double ci, int bootstrap, uint64_t seed) {
  BootstrapSpec spec{ci, bootstrap, seed};
  CheckBootstrapSpec(spec, "ci", "bootstrap");
  return spec;
}

std::string ReportFn(const py::object& results, const std::string& format,
                     const py::object& group_by, const py::object& columns,
                     const std::string& layout, double ci, int bootstrap, uint64_t seed) {
  const std::vector<nlohmann::json> lines = ResultsArg(results, "results");
  ReportOptions o;
  o.format = format;
  o.layout = layout;
  o.intervals = BootstrapArg(ci, bootstrap, seed);
  if (!group_by.is_none()) o.group_by = group_by.cast<std::vector<std::string>>();
  CheckGroupBy(lines, o.group_by, {}, "group_by");
  if (!columns.is_none())
    o.columns = columns.cast<std::vector<std::string>>();
  else if (AllDepthResults(lines))
    o.columns = DefaultDepthReportColumns();
  return FormatReport(SummarizeResults(lines, o.group_by), o);
}

// {5: x, 10: y, 20: z}: one value per AUC threshold.
py::dict PerThreshold(const std::vector<double>& thresholds, const std::vector<double>& v) {
  py::dict d;
  for (size_t k = 0; k < thresholds.size(); ++k) {
    const double t = thresholds[k];
    if (t == std::floor(t))
      d[py::int_(static_cast<long long>(t))] = v[k];
    else
      d[py::float_(t)] = v[k];
  }
  return d;
}

py::object ComparisonRecord(const PairedComparison& c, const CompareOptions& o) {
  py::dict d;
  d["dataset"] = c.dataset;
  d["a"] = c.a;
  d["b"] = c.b;
  d["n"] = c.error_a.size();
  d["pairs"] = c.pairs;
  d["error_a"] = ToArray(c.error_a);
  d["error_b"] = ToArray(c.error_b);
  std::vector<double> diff;
  for (size_t i = 0; i < c.error_a.size(); ++i)  // two failed depth jobs (+inf each) tie
    diff.push_back(c.error_a[i] == c.error_b[i] ? 0.0 : c.error_a[i] - c.error_b[i]);
  d["differences"] = ToArray(diff);
  d["wins"] = c.wins;
  d["ties"] = c.ties;
  d["losses"] = c.losses;
  d["median_difference_deg"] = c.median_difference_deg;  // depth: of Abs Rel
  d["metric"] = c.metric;                                // "pose" or "abs_rel" (depth)
  d["evaluated"] = c.evaluated;
  d["mean_a"] = c.mean_a;
  d["mean_b"] = c.mean_b;
  d["mean_diff"] = c.mean_diff;
  d["mean_diff_lo"] = c.mean_diff_interval.empty() ? py::object(py::none())
                                                   : py::float_(c.mean_diff_interval[0].lo);
  d["mean_diff_hi"] = c.mean_diff_interval.empty() ? py::object(py::none())
                                                   : py::float_(c.mean_diff_interval[0].hi);
  d["auc_a"] = PerThreshold(o.thresholds, c.auc_a);
  d["auc_b"] = PerThreshold(o.thresholds, c.auc_b);
  d["auc_diff"] = PerThreshold(o.thresholds, c.auc_diff);
  if (c.auc_diff_interval.empty()) {
    d["auc_diff_lo"] = py::none();
    d["auc_diff_hi"] = py::none();
  } else {
    std::vector<double> lo, hi;
    for (const Interval& iv : c.auc_diff_interval) {
      lo.push_back(iv.lo);
      hi.push_back(iv.hi);
    }
    d["auc_diff_lo"] = PerThreshold(o.thresholds, lo);
    d["auc_diff_hi"] = PerThreshold(o.thresholds, hi);
  }
  d["wilcoxon_n"] = c.wilcoxon.n;
  d["statistic"] = c.wilcoxon.statistic;
  d["exact"] = c.wilcoxon.exact;
  d["p_value"] = c.wilcoxon.p_value;
  d["p_adjusted"] = c.p_adjusted;
  d["better"] = c.better.empty() ? py::object(py::none()) : py::object(py::str(c.better));
  d["verdict"] = c.verdict;
  return MakeRecord("Comparison", d);
}

py::list CompareFn(const py::object& results, const py::object& a, const py::object& b,
                   const py::object& reference, double ci, int bootstrap, uint64_t seed,
                   double alpha, const py::object& datasets) {
  const std::vector<nlohmann::json> lines = ResultsArg(results, "results");
  CompareOptions o;
  o.bootstrap = BootstrapArg(ci, bootstrap, seed);
  o.alpha = alpha;
  if (!datasets.is_none()) o.datasets = datasets.cast<std::vector<std::string>>();
  if (!reference.is_none() && (!a.is_none() || !b.is_none()))
    ThrowValue("compare: give a and b, or reference alone (every method against it)");
  if (reference.is_none() && (a.is_none() || b.is_none()))
    ThrowValue("compare: give two methods a and b, or reference=NAME");
  const std::string ref = reference.is_none() ? "" : reference.cast<std::string>();
  const std::string ma = a.is_none() ? "" : a.cast<std::string>();
  const std::string mb = b.is_none() ? "" : b.cast<std::string>();
  std::vector<PairedComparison> out;
  {
    py::gil_scoped_release release;
    out = ref.empty() ? CompareMethods(lines, ma, mb, o, "compare")
                      : CompareWithReference(lines, ref, o, "reference");
  }
  py::list records;
  for (const PairedComparison& c : out) records.append(ComparisonRecord(c, o));
  return records;
}

// Seconds per EstimateRelativePose call timed in C++ on the same data, the other side of the
// Python-overhead benchmark: wall time and the calling thread's CPU time (robust to a loaded
// machine; the estimator runs on the calling thread).
}  // namespace

void RegisterReports(py::module_& m) {
  const ReportOptions report;
  const CompareOptions compare;
  const BootstrapSpec& bs = report.intervals;
  const auto kw = [](const char* name, const py::object& v) {
    return std::string(name) + "=" + std::string(py::repr(v));
  };
  m.def("read_results", &ReadResultsFn, py::arg("paths"),
        "The result lines (dicts) of one or more study results files (.jsonl).");
  const std::string intervals = kw("ci", py::float_(bs.ci_percent)) + ", " +
                                kw("bootstrap", py::int_(bs.resamples)) + ", " +
                                kw("seed", py::int_(bs.seed));
  static const std::string report_doc =
      "report(results, " + kw("format", py::str(report.format)) +
      ", *, group_by=None, columns=None, " + kw("layout", py::str(report.layout)) + ", " +
      intervals +
      ") -> str\n\n"
      "The table `twoview report` prints for results files (or a list of result-line dicts):\n"
      "md | latex | csv. ci: level in % of the bootstrap intervals over pairs (0: none).";
  m.def("report", &ReportFn, py::arg("results"), py::arg("format") = report.format, py::kw_only(),
        py::arg("group_by") = py::none(), py::arg("columns") = py::none(),
        py::arg("layout") = report.layout, py::arg("ci") = bs.ci_percent,
        py::arg("bootstrap") = bs.resamples, py::arg("seed") = bs.seed, report_doc.c_str());
  const BootstrapSpec& cb = compare.bootstrap;
  static const std::string compare_doc =
      "compare(results, a=None, b=None, *, reference=None, " + kw("ci", py::float_(cb.ci_percent)) +
      ", " + kw("bootstrap", py::int_(cb.resamples)) + ", " + kw("seed", py::int_(cb.seed)) + ", " +
      kw("alpha", py::float_(compare.alpha)) +
      ", datasets=None) -> list\n\n"
      "Paired comparison of methods a and b (or of every method with `reference`, Holm-adjusted)\n"
      "on their common (dataset, pair), as `twoview report --compare`: one Record per dataset\n"
      "(and 'all datasets' with several) with n, pairs, error_a, error_b, differences (a - b,\n"
      "deg, a failure as 180), wins, ties, losses (a's), median_difference_deg, auc_a, auc_b,\n"
      "auc_diff, auc_diff_lo, auc_diff_hi ({5: ..., 10: ..., 20: ...}, %), wilcoxon_n,\n"
      "statistic, exact, p_value, p_adjusted, better (a method or None), verdict.";
  m.def("compare", &CompareFn, py::arg("results"), py::arg("a") = py::none(),
        py::arg("b") = py::none(), py::kw_only(), py::arg("reference") = py::none(),
        py::arg("ci") = cb.ci_percent, py::arg("bootstrap") = cb.resamples,
        py::arg("seed") = cb.seed, py::arg("alpha") = compare.alpha,
        py::arg("datasets") = py::none(), compare_doc.c_str());
}

}  // namespace twoview::python
