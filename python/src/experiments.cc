// Synthetic scenes, dataset readers (Datasets()), the study runner and the C++-side timer of
// the overhead benchmark (scripts/bench_python_overhead.py); report tables: reports.cc.
#include <time.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <set>

#include "baselines/baseline.h"
#include "bindings.h"
#include "experiments/datasets/dataset.h"
#include "experiments/io/scene_json.h"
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
  d["motion"] = p.motion;  // rendered pairs' motion kind, else ""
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
  // The defaults are the library's (StudyRunOptions), as `twoview study` has them; progress is
  // off in Python.
  const StudyRunOptions run;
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
  m.def("_time_estimate_relative_pose", &TimeEstimateFn, py::arg("x0"), py::arg("x1"),
        py::arg("camera0"), py::arg("camera1"), py::arg("repeats") = 10,
        "{'wall': [...], 'cpu': [...]}: seconds per EstimateRelativePose call timed in C++ (wall\n"
        "and calling-thread CPU time), for the overhead benchmark.");
}

}  // namespace twoview::python
