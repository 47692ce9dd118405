// Synthetic scenes, dataset readers (Datasets()), the study runner and report tables, and the
// C++-side timer of the overhead benchmark (scripts/bench_python_overhead.py).
#include <time.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <set>

#include "baselines/baseline.h"
#include "bindings.h"
#include "experiments/datasets/dataset.h"
#include "experiments/io/result_line.h"
#include "experiments/io/scene_json.h"
#include "experiments/reports/report_compare.h"
#include "experiments/reports/report_table.h"
#include "experiments/studies/study_config.h"
#include "experiments/studies/study_runner.h"
#include "extra_tables.h"
#include "geometry/pose/estimate_relative_pose.h"
#include "options.h"

namespace twoview::python {
namespace {

// The scene's record (SceneToJson, what `twoview synth` writes) with the cameras as
// twoview.Camera (their models and distortion included), the ground-truth pose also as `pose`
// (what functions taking a pose read) and the 3-D points.
const RecordKind& SceneKind() {
  static const RecordKind& kind =
      DeclareRecordKind(RecordKind("SyntheticScene", "synth.json")
                            .Types({{"x0", FieldType::kPoints},
                                    {"x1", FieldType::kPoints},
                                    {"is_inlier", FieldType::kBools},
                                    {"gt_cam1_from_cam0", FieldType::kPose}})
                            .Extras({"pose", "points0"}));
  return kind;
}

py::object SceneRecord(const SyntheticScene& s, const SyntheticSceneOptions& o) {
  py::dict d;
  d["camera0"] = s.camera0;
  d["camera1"] = s.camera1;
  d["pose"] = PoseObject(s.gt_cam1_from_cam0);
  d["points0"] = ToArray(s.points0);
  return MakeRecord(SceneKind(), SceneToJson(s, o), d);
}

py::object SyntheticSceneFn(const py::object& distortion0, const py::object& distortion1,
                            const py::kwargs& kwargs) {
  SyntheticSceneOptions o = OptionsFrom(SyntheticSceneOptions::Table(), kwargs, "synthetic_scene");
  if (!distortion0.is_none()) o.distortion0 = Vector(distortion0, "distortion0");
  if (!distortion1.is_none()) o.distortion1 = Vector(distortion1, "distortion1");
  SyntheticScene s;
  {
    py::gil_scoped_release release;
    s = MakeSyntheticScene(o);
  }
  return SceneRecord(s, o);
}

const char* MapKind(GroundTruthMap::Kind k) { return ToString(k); }

py::object MapRecord(const std::optional<GroundTruthMap>& m) {
  if (!m) return py::none();
  py::dict d;
  d["kind"] = MapKind(m->kind);
  d["path"] = m->path;
  d["format"] = m->format;
  d["scale"] = m->scale;
  d["offset"] = m->offset;
  d["crop"] = m->crop;
  d["disparity_focal_baseline"] = m->disparity_focal_baseline;
  return MakeRecord("GroundTruthMap", d);
}

py::object PairRecord(const DatasetPair& p) {
  py::dict d;
  d["dataset"] = p.dataset;
  d["id"] = p.id;
  d["image0"] = p.image0;
  d["image1"] = p.image1;
  d["camera0"] = p.camera0;
  d["camera1"] = p.camera1;
  d["intrinsics_known"] = p.intrinsics_known;
  d["pose"] = p.cam1_from_cam0 ? PoseObject(*p.cam1_from_cam0) : py::none();
  d["gt_baseline"] = p.gt_baseline;
  d["gt_map0"] = MapRecord(p.gt_map0);
  d["gt_map1"] = MapRecord(p.gt_map1);
  d["synthetic"] = p.synthetic
                       ? py::object(OptionsDict(SyntheticSceneOptions::Table(), *p.synthetic))
                       : py::none();
  d["frame0"] = p.frame0;
  d["frame1"] = p.frame1;
  d["stamp0"] = p.stamp0;
  d["stamp1"] = p.stamp1;
  return MakeRecord("DatasetPair", d);
}

// data_root=: the data root of ${TWOVIEW_DATA} in dataset paths (as `twoview study --data-root`
// sets it: the environment variable, made absolute).
void SetDataRoot(const py::object& data_root) {
  if (data_root.is_none()) return;
  const std::string root = PathArg(data_root, "data_root");
  if (root.empty()) ThrowValue("data_root: must not be empty");
  // Through os.environ, so that Python's view of the environment stays the process's.
  py::module_::import("os").attr("environ")["TWOVIEW_DATA"] =
      std::filesystem::absolute(root).string();
}

py::list LoadDatasetFn(const py::object& config, const py::object& base_dir,
                       const py::object& data_root) {
  SetDataRoot(data_root);
  if (!py::isinstance<py::dict>(config))
    ThrowType("config: expected a dict such as {'type': 'tum', 'path': ...}, got " +
              std::string(py::str(py::type::of(config))));
  const nlohmann::json j = nlohmann::json::parse(JsonDumps(config));
  const std::string base = base_dir.is_none() ? "." : PathArg(base_dir, "base_dir");
  std::vector<DatasetPair> pairs;
  {
    py::gil_scoped_release release;
    pairs = LoadDataset(j, base);
  }
  py::list out;
  for (const DatasetPair& p : pairs) out.append(PairRecord(p));
  return out;
}

py::object RunStudyFn(const py::object& config_path, const py::object& output, int jobs,
                      const std::string& shard, bool progress, bool dry_run,
                      const py::object& data_root) {
  SetDataRoot(data_root);
  const StudyConfig config = LoadStudyConfig(PathArg(config_path, "config_path"));
  StudyRunOptions o;
  o.jobs = jobs;
  o.shard = shard;
  o.output = output.is_none() ? config.output : PathArg(output, "output");
  o.progress = progress;
  o.dry_run = dry_run;
  if (jobs < 1) ThrowValue("jobs: must be at least 1, got " + std::to_string(jobs));
  if (o.output.empty() && !dry_run) ThrowValue("output: the config names none; pass output=PATH");
  StudyRunSummary s;
  {
    py::gil_scoped_release release;
    s = RunStudy(config, o);
  }
  py::dict d;
  d["output"] = o.output;
  d["total"] = s.total;
  d["skipped"] = s.skipped;
  d["ran"] = s.ran;
  d["not_ok"] = s.not_ok;
  d["errors"] = s.errors;
  return MakeRecord("StudySummary", d);
}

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
double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

py::dict TimeEstimateFn(const py::object& x0, const py::object& x1, const py::object& camera0,
                        const py::object& camera1, int repeats, const py::kwargs& kwargs) {
  const Correspondences m = MatchesArg(x0, x1, py::none());
  const Camera c0 = CameraArg(camera0, "camera0"), c1 = CameraArg(camera1, "camera1");
  const RelativePoseOptions o =
      OptionsFrom(RelativePoseOptions::Table(), kwargs, "_time_estimate_relative_pose");
  std::vector<double> wall, cpu;
  {
    py::gil_scoped_release release;
    for (int i = 0; i < repeats; ++i) {
      const double cpu_start = ThreadCpuSeconds();
      const auto start = std::chrono::steady_clock::now();
      const PoseResult r = EstimateRelativePose(c0, c1, m, o);
      const auto stop = std::chrono::steady_clock::now();
      cpu.push_back(ThreadCpuSeconds() - cpu_start);
      if (r.num_matches < 0) throw std::logic_error("unreachable");  // keeps the call
      wall.push_back(std::chrono::duration<double>(stop - start).count());
    }
  }
  py::dict d;
  d["wall"] = wall;
  d["cpu"] = cpu;
  return d;
}

}  // namespace

void RegisterExperiments(py::module_& m) {
  SceneKind();
  m.def("synthetic_scene", &SyntheticSceneFn, py::kw_only(), py::arg("distortion0") = py::none(),
        py::arg("distortion1") = py::none(),
        DocWithOptions(
            "synthetic_scene",
            "synthetic_scene(*, distortion0=None, distortion1=None, **options) -> Record\n\n"
            "A synthetic two-view problem, with the keys of `twoview synth`'s scene.json: camera0, "
            "camera1,\n"
            "gt_cam1_from_cam0 (unit t; also `pose`), gt_baseline, x0, x1 (pixels, outliers "
            "included),\n"
            "is_inlier, scene (the options); and points0 (camera 0, NaN for outliers).\n"
            "distortion0/1: the lens parameters of camera_model0/1 after the pinhole part.",
            {"synthetic_scene"}));
  m.def(
      "datasets",
      [] {
        py::list out;
        for (const DatasetEntry& e : Datasets().entries()) {
          py::dict d;
          d["name"] = e.name;
          d["help"] = e.help;
          out.append(MakeRecord("DatasetType", d));
        }
        return out;
      },
      "The registered dataset types of load_dataset and study configs: name, help (with options).");
  m.def(
      "baselines",
      [] {
        py::list out;
        for (const BaselineEntry& e : Baselines().entries()) {
          py::dict d;
          d["name"] = e.name;
          d["help"] = e.help;
          out.append(MakeRecord("Baseline", d));
        }
        return out;
      },
      "The registered baselines (pose(..., baseline=NAME), `baseline:` in studies): name, help.");
  m.def(
      "load_dataset", &LoadDatasetFn, py::arg("config"), py::arg("base_dir") = py::none(),
      py::kw_only(), py::arg("data_root") = py::none(),
      "load_dataset(config, base_dir=None, *, data_root=None) -> list of Record\n\n"
      "The pairs of a study config's dataset entry, e.g. {'type': 'tum', 'path': ..., 'max_pairs': "
      "5}\n"
      "(types: datasets()): image paths, camera0/1, pose (ground truth, unit t) or None, "
      "gt_baseline,\n"
      "gt_map0/1, frame and stamp indices. Relative paths resolve against base_dir (default '.');\n"
      "${TWOVIEW_DATA} in paths is data_root when given (it sets the environment variable).");
  // The defaults are the library's (StudyRunOptions, ReportOptions, CompareOptions), as
  // `twoview study` and `twoview report` have them; progress is off in Python.
  const StudyRunOptions run;
  const ReportOptions report;
  const CompareOptions compare;
  const BootstrapSpec& bs = report.intervals;
  const auto kw = [](const char* name, const py::object& v) {
    return std::string(name) + "=" + std::string(py::repr(v));
  };
  static const std::string run_doc =
      "run_study(config_path, output=None, " + kw("jobs", py::int_(run.jobs)) + ", *, " +
      kw("shard", py::str(run.shard)) + ", progress=False, " +
      kw("dry_run", py::bool_(run.dry_run)) +
      ", data_root=None) -> Record\n\n"
      "Runs a study config (YAML or JSON) as `twoview study` does: one JSON line per (pair, "
      "method)\n"
      "appended to `output` (default: the config's), finished keys skipped. Returns the counts.\n"
      "data_root: the folder of ${TWOVIEW_DATA} in the config's paths (sets the environment "
      "variable).";
  m.def("run_study", &RunStudyFn, py::arg("config_path"), py::arg("output") = py::none(),
        py::arg("jobs") = run.jobs, py::kw_only(), py::arg("shard") = run.shard,
        py::arg("progress") = false, py::arg("dry_run") = run.dry_run,
        py::arg("data_root") = py::none(), run_doc.c_str());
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
  m.def("_time_estimate_relative_pose", &TimeEstimateFn, py::arg("x0"), py::arg("x1"),
        py::arg("camera0"), py::arg("camera1"), py::arg("repeats") = 10,
        "{'wall': [...], 'cpu': [...]}: seconds per EstimateRelativePose call timed in C++ (wall\n"
        "and calling-thread CPU time), for the overhead benchmark.");
}

}  // namespace twoview::python
