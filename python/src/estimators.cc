// The relative-pose path on the user's matches: estimate_relative_pose, refine_relative_pose,
// polish_pose, analyze_degeneracy, triangulate (the F, H and rotation fits: model_fits.cc).
#include <cmath>

#include "bindings.h"
#include "experiments/io/estimate_records.h"
#include "extra_tables.h"
#include "geometry/core/camera_io.h"
#include "geometry/core/normalized_matches.h"
#include "geometry/pose/degeneracy.h"
#include "geometry/pose/estimate_relative_pose.h"
#include "geometry/refine/polish_pose.h"
#include "geometry/refine/refine_relative_pose.h"
#include "geometry/structure/triangulation.h"
#include "options.h"

namespace twoview::python {

std::vector<double> Scores(const py::handle& obj, const std::string& name, size_t n) {
  if (obj.is_none()) return {};
  py::array a;
  try {
    a = py::array::ensure(obj);
  } catch (const py::error_already_set&) {
  }
  // All NaN: no score (what a mask without scores gives, MaskResult.score), uniform sampling.
  if (a && a.ndim() == 1 && static_cast<size_t>(a.shape(0)) == n && a.dtype().kind() == 'f') {
    const auto d = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
    size_t nan = 0;
    for (size_t i = 0; i < n; ++i) nan += std::isnan(d.data()[i]) ? 1 : 0;
    if (n > 0 && nan == n) return {};
    for (size_t i = 0; i < n; ++i)
      if (!std::isfinite(d.data()[i]))
        ThrowValue(name + ": non-finite value at index " + std::to_string(i) +
                   " (NaN means no score only when every match has NaN)");
  }
  return Vector(obj, name, static_cast<long>(n));
}

Correspondences MatchesArg(const py::handle& x0, const py::handle& x1, const py::handle& confidence,
                           const std::string& x0_name, const std::string& x1_name,
                           const std::string& confidence_name) {
  Correspondences m;
  m.x0 = Points2(x0, x0_name);
  m.x1 = Points2(x1, x1_name);
  if (m.x0.size() != m.x1.size())
    ThrowValue(x0_name + ", " + x1_name + ": must hold the same number of matches, got " +
               std::to_string(m.x0.size()) + " and " + std::to_string(m.x1.size()));
  m.confidence = Scores(confidence, confidence_name, m.x0.size());
  return m;
}

namespace {

// The keys of a PoseResult's counts and of the depth result's "pose_refinement" for the same
// numbers (experiments/io/estimate_records.h).
const RecordKind& DegeneracyKind() {
  static const RecordKind& kind =
      DeclareRecordKind(RecordKind("DegeneracyReport", "records.json#/$defs/DegeneracyReport")
                            .Types({{"rotation_only_R", FieldType::kMatrix},
                                    {"homography_normalized", FieldType::kMatrix}})
                            .Aliases({{"rotation_fraction", "rotation_only_fraction"}}));
  return kind;
}

const RecordKind& PolishKind() {
  static const RecordKind& kind =
      DeclareRecordKind(RecordKind("PolishResult", "records.json#/$defs/PolishResult")
                            .Types({{"observability", FieldType::kVector}})
                            .Extras({"pose", "detail"})
                            .Aliases({{"num_matches", "matches"}}));
  return kind;
}

// Library exceptions (std::invalid_argument) become ValueError through pybind11's default
// translation; the calls below run without the GIL.
PoseResult Estimate(const Camera& c0, const Camera& c1, const Correspondences& m,
                    const RelativePoseOptions& o, const EssentialSolverEntry* solver = nullptr,
                    const ModelSolverEntry* model_solver = nullptr) {
  py::gil_scoped_release release;
  if (model_solver) return EstimateRelativePose(c0, c1, m, o, *model_solver);
  return solver ? EstimateRelativePose(c0, c1, m, o, *solver) : EstimateRelativePose(c0, c1, m, o);
}

std::vector<int> AllOrGiven(const py::object& inliers, size_t n) {
  if (inliers.is_none()) {
    std::vector<int> all(n);
    for (size_t i = 0; i < n; ++i) all[i] = static_cast<int>(i);
    return all;
  }
  return Indices(inliers, "inliers", n);
}

py::object EstimateFn(const py::object& x0, const py::object& x1, const py::object& camera0,
                      const py::object& camera1, const py::object& confidence,
                      const py::kwargs& kwargs) {
  const Correspondences m = MatchesArg(x0, x1, confidence);
  const Camera c0 = CameraArg(camera0, "camera0"), c1 = CameraArg(camera1, "camera1");
  // solver=fn: a Python function for this call (python_solvers.cc), else a registered name;
  // with model="F" or "H" a solver of that model (a function or a name registered for it).
  std::optional<EssentialSolverEntry> callable;
  std::optional<ModelSolverEntry> model_solver;
  const std::string model = kwargs.contains("model") && py::isinstance<py::str>(kwargs["model"])
                                ? py::cast<std::string>(kwargs["model"])
                                : std::string("E");
  if (kwargs.contains("solver")) {
    if (model == "F" || model == "H")
      model_solver = ModelSolverArg(kwargs["solver"], model);
    else
      callable = CallableSolver(kwargs["solver"]);
  }
  const RelativePoseOptions o = OptionsFrom(
      RelativePoseOptions::Table(), kwargs, "estimate_relative_pose",
      callable || model_solver ? std::set<std::string>{"solver"} : std::set<std::string>{});
  return PoseResultObject(Estimate(c0, c1, m, o, callable ? &*callable : nullptr,
                                   model_solver ? &*model_solver : nullptr),
                          c0, c1);
}

py::object RefineFn(const py::object& x0, const py::object& x1, const py::object& camera0,
                    const py::object& camera1, const py::object& pose, const py::object& inliers,
                    const py::kwargs& kwargs) {
  const Correspondences m = MatchesArg(x0, x1, py::none());
  const Camera c0 = CameraArg(camera0, "camera0"), c1 = CameraArg(camera1, "camera1");
  RelativePose p = PoseArg(pose, "pose");
  if (!(p.t.norm() > 0))
    ThrowValue("pose: the translation is zero (a relative pose needs a direction)");
  const double scale = p.t.norm();
  p.t /= scale;
  const std::vector<int> idx = AllOrGiven(inliers, m.size());
  const RefineOptions o = OptionsFrom(RefineOptions::Table(), kwargs, "refine_relative_pose");
  RefineSummary summary;
  bool ok = false;
  {
    py::gil_scoped_release release;
    const NormalizedMatches n = NormalizeMatches(c0, c1, m.x0, m.x1);
    ok = RefineRelativePose(n, idx, o, &p, &summary);
  }
  p.t *= scale;
  py::dict d;
  d["ok"] = ok;
  d["pose"] = PoseObject(p);
  d["R"] = ToArray(Eigen::MatrixXd(p.R));
  d["t"] = ToVector(p.t);
  d["initial_cost"] = summary.initial_cost;
  d["final_cost"] = summary.final_cost;
  d["iterations"] = summary.iterations;
  return MakeRecord("RefineResult", d);
}

py::object PolishFn(const py::object& x0, const py::object& x1, const py::object& camera0,
                    const py::object& camera1, const py::object& pose, const py::kwargs& kwargs) {
  const Correspondences m = MatchesArg(x0, x1, py::none());
  const Camera c0 = CameraArg(camera0, "camera0"), c1 = CameraArg(camera1, "camera1");
  const RelativePose p = PoseArg(pose, "pose");
  // The polish table plus the refinement's loss keys (refine_loss, ...), flat as elsewhere.
  PolishOptions o;
  py::kwargs own, refine;
  for (const auto& [k, v] : kwargs) {
    const std::string key = py::cast<std::string>(k);
    const bool is_refine = RefineOptions::Table().Has(key) && !PolishOptions::Table().Has(key);
    (is_refine ? refine : own)[k] = v;
  }
  SetOptions(PolishOptions::Table(), own, &o, "polish_pose");
  SetOptions(RefineOptions::Table(), refine, &o.refine, "polish_pose");
  PolishResult r;
  {
    py::gil_scoped_release release;
    r = PolishPose(c0, c1, m, p, o);
  }
  py::dict d;
  d["pose"] = PoseObject(r.cam1_from_cam0);
  d["detail"] = r.detail;
  return MakeRecord(PolishKind(), PolishResultToJson(r), d);
}

py::object DegeneracyFn(const py::object& x0, const py::object& x1, const py::object& camera0,
                        const py::object& camera1, const py::object& pose,
                        const py::object& inliers, double threshold_px, const py::kwargs& kwargs) {
  const Correspondences m = MatchesArg(x0, x1, py::none());
  const Camera c0 = CameraArg(camera0, "camera0"), c1 = CameraArg(camera1, "camera1");
  RelativePose p = PoseArg(pose, "pose");
  if (p.t.norm() > 0) p.t.normalize();
  if (!(threshold_px > 0))
    ThrowValue("threshold_px: must be positive, got " + ShortestNumber(threshold_px));
  const std::vector<int> idx = AllOrGiven(inliers, m.size());
  const DegeneracyOptions o = OptionsFrom(DegeneracyOptions::Table(), kwargs, "analyze_degeneracy");
  DegeneracyReport r;
  {
    py::gil_scoped_release release;
    r = AnalyzeDegeneracy(NormalizeMatches(c0, c1, m.x0, m.x1), idx, p, threshold_px, o);
  }
  return MakeRecord(DegeneracyKind(), DegeneracyReportToJson(r));
}

py::object TriangulateFn(const py::object& x0, const py::object& x1, const py::object& camera0,
                         const py::object& camera1, const py::object& pose,
                         const py::kwargs& kwargs) {
  const Correspondences m = MatchesArg(x0, x1, py::none());
  const Camera c0 = CameraArg(camera0, "camera0"), c1 = CameraArg(camera1, "camera1");
  const RelativePose p = PoseArg(pose, "pose");
  const TriangulateArgs o = OptionsFrom(TriangulateArgs::Table(), kwargs, "triangulate");
  const size_t n = m.size();
  Vec3List X(n);
  std::vector<double> depth0(n), depth1(n), angle(n);
  std::vector<char> valid(n);
  {
    py::gil_scoped_release release;
    const NormalizedMatches nm = NormalizeMatches(c0, c1, m.x0, m.x1);
    TriangulationChecks checks;
    checks.min_angle_deg = o.min_angle_deg;
    // Pixels -> normalized units with the mean focal of both cameras.
    checks.max_reprojection_error = o.max_reprojection_px * 2.0 / (c0.MeanFocal() + c1.MeanFocal());
    for (size_t i = 0; i < n; ++i) {
      const TriangulatedPoint tp = o.method == TriangulationMethod::kDlt
                                       ? TriangulateDlt(p.R, p.t, nm.x0[i], nm.x1[i])
                                       : TriangulateMidpoint(p.R, p.t, nm.x0[i], nm.x1[i]);
      const bool finite = nm.x0[i].allFinite() && nm.x1[i].allFinite() && tp.X0.allFinite();
      valid[i] = finite && PassesChecks(p.R, p.t, tp, nm.x0[i], nm.x1[i], checks);
      X[i] = finite ? tp.X0 : Eigen::Vector3d::Constant(NAN);
      depth0[i] = finite ? tp.depth0 : NAN;
      depth1[i] = finite ? tp.depth1 : NAN;
      angle[i] = finite ? TriangulationAngleDeg(p.R, p.t, tp.X0) : NAN;
    }
  }
  py::dict d;
  d["points"] = ToArray(X);
  d["valid"] = ToBoolArray(valid);
  d["depth0"] = ToArray(depth0);
  d["depth1"] = ToArray(depth1);
  d["angle_deg"] = ToArray(angle);
  return MakeRecord("Triangulation", d);
}

}  // namespace

const char* const kMatchesDoc =
    "x0, x1: N x 2 pixel coordinates (OpenCV pixel centres) of the matches in image 0 and 1.\n"
    "camera0, camera1: twoview.Camera or 3 x 3 K (a pinhole camera).";

void RegisterEstimators(py::module_& m) {
  DegeneracyKind();
  PolishKind();
  const std::string matches = kMatchesDoc;
  // The estimator's threshold is the default (RansacOptions: threshold_px).
  const py::object threshold = OptionDefault(RansacOptions::Table(), "threshold_px");
  m.def(
      "estimate_relative_pose", &EstimateFn, py::arg("x0"), py::arg("x1"), py::arg("camera0"),
      py::arg("camera1"), py::kw_only(), py::arg("match_confidence") = py::none(),
      DocWithOptions(
          "estimate_relative_pose",
          "estimate_relative_pose(x0, x1, camera0, camera1, *, match_confidence=None, **options) "
          "-> PoseResult\n\n"
          "cam1_from_cam0 from pixel matches: LO-RANSAC over a registered five-point solver\n"
          "(solvers.names()), pose from E with cheirality, Ceres refinement, degeneracy checks.\n"
          "Degenerate geometry is result.status ('degenerate' | 'failed'), never an exception.\n" +
              matches +
              "\nmatch_confidence: optional N scores per match (higher first; PROSAC sampling; all "
              "NaN = none).\n"
              "solver: a name of solvers.names() (register_solver adds Python ones) or a Python "
              "function\n"
              "fn(f0, f1) -> list of 3 x 3 E, called on each sample (two k x 3 float64 arrays of "
              "unit bearing\n"
              "vectors; k = fn.sample_size if set, else 5).\n"
              "With model='F' or 'H': a function fn(x0n, x1n) -> list of 3 x 3 F or H (normalized "
              "points,\n"
              "k x 2; k = fn.sample_size if set, else 7 or 4) or a name of register_solver(..., "
              "model=...),\n"
              "in place of the seven- or four-point solver; the pose, refinement and checks "
              "follow as for E.",
          {"relative_pose"}));
  m.def("refine_relative_pose", &RefineFn, py::arg("x0"), py::arg("x1"), py::arg("camera0"),
        py::arg("camera1"), py::arg("pose"), py::kw_only(), py::arg("inliers") = py::none(),
        DocWithOptions(
            "refine_relative_pose",
            "refine_relative_pose(x0, x1, camera0, camera1, pose, *, inliers=None, **options) -> "
            "Record\n\n"
            "Ceres refinement of `pose` (cam1_from_cam0; |t| kept) on the matches (all, or the\n"
            "given inlier flags / indices): Sampson residuals under a robust loss.\n" +
                matches,
            {"refine"}));
  m.def("polish_pose", &PolishFn, py::arg("x0"), py::arg("x1"), py::arg("camera0"),
        py::arg("camera1"), py::arg("pose"),
        DocWithOptions(
            "polish_pose",
            "polish_pose(x0, x1, camera0, camera1, pose, **options) -> Record\n\n"
            "Polishes a given pose (from another source) on the matches within a gate of it.\n" +
                matches,
            {"polish", "refine"}));
  m.def("analyze_degeneracy", &DegeneracyFn, py::arg("x0"), py::arg("x1"), py::arg("camera0"),
        py::arg("camera1"), py::arg("pose"), py::kw_only(), py::arg("inliers") = py::none(),
        py::arg("threshold_px") = threshold,
        DocWithOptions(
            "analyze_degeneracy",
            "analyze_degeneracy(x0, x1, camera0, camera1, pose, *, inliers=None, threshold_px=" +
                std::string(py::repr(threshold)) +
                ", **options)\n\n"
                "The degeneracy report of a pose over its inliers: pure rotation, low parallax,\n"
                "collinear inliers, planar scene.\n" +
                matches,
            {"degeneracy"}));
  m.def(
      "triangulate", &TriangulateFn, py::arg("x0"), py::arg("x1"), py::arg("camera0"),
      py::arg("camera1"), py::arg("pose"),
      DocWithOptions(
          "triangulate",
          "triangulate(x0, x1, camera0, camera1, pose, **options) -> Record\n\n"
          "Points (N x 3, camera 0) of the matches for cam1_from_cam0 `pose`, with valid flags\n"
          "(in front of both cameras and passing the checks), depths and triangulation angles.\n" +
              matches,
          {"triangulate"}));
}

}  // namespace twoview::python
