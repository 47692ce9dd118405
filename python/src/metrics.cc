// Metrics: pose errors and AUC (geometry/metrics/pose_metrics.h), depth metrics (KITTI,
// D1-all, DeMoN; depth_metrics.h, demon_metrics.h), trajectories (KITTI odometry, ATE;
// geometry/trajectory/).
#include <cstring>

#include "bindings.h"
#include "experiments/io/metric_records.h"
#include "experiments/io/pose_json.h"
#include "experiments/reports/report_compare.h"
#include "experiments/studies/study_depth.h"
#include "extra_tables.h"
#include "geometry/core/camera_io.h"
#include "geometry/metrics/demon_metrics.h"
#include "geometry/metrics/pose_metrics.h"
#include "geometry/trajectory/trajectory_io.h"
#include "options.h"

namespace twoview::python {
namespace {

Eigen::Vector3d Vec3(const py::object& obj, const std::string& name) {
  const std::vector<double> v = Vector(obj, name, 3);
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

// R and t of a pose-like argument: a Pose / 4 x 4, or (when given) separate R, t.
RelativePose PoseOf(const py::object& pose, const std::string& name) {
  if (py::isinstance<py::tuple>(pose) && py::len(pose) == 2) {
    RelativePose p;
    p.R = Matrix3(pose.cast<py::tuple>()[0], name + "[0] (R)");
    p.t = Vec3(pose.cast<py::tuple>()[1], name + "[1] (t)");
    return p;
  }
  if (py::hasattr(pose, "R") && py::hasattr(pose, "t") && !py::isinstance<RelativePose>(pose)) {
    RelativePose p;  // a PoseResult or anything with R and t
    p.R = Matrix3(pose.attr("R"), name + ".R");
    p.t = Vec3(pose.attr("t"), name + ".t");
    return p;
  }
  return PoseArg(pose, name);
}

// The records of the metrics that have one: the "errors" of a pose result, the depth metrics
// of `twoview eval-depth` and of a study's "depth_metrics", `twoview eval-trajectory`'s errors.
const RecordKind& PoseErrorsKind() {
  static const RecordKind& kind =
      DeclareRecordKind(RecordKind("PoseErrors", "pose.json#/properties/errors"));
  return kind;
}

const RecordKind& DepthMetricsKind() {
  static const RecordKind& kind =
      DeclareRecordKind(RecordKind("DepthMetrics", "eval-depth.json")
                            .Defaults({{"d1_all", nullptr}, {"hole_depth", NAN}})
                            .NullIsNan());
  return kind;
}

const RecordKind& TrajectoryKind() {
  static const RecordKind& kind = DeclareRecordKind(
      RecordKind("TrajectoryErrors", "eval-trajectory.json").Extras({"alignment_transform"}));
  return kind;
}

py::object PoseErrorsFn(const py::object& gt, const py::object& est) {
  return MakeRecord(PoseErrorsKind(), PoseErrorsToJson(PoseOf(gt, "gt"), PoseOf(est, "est")));
}

// An H x W float map as a contiguous float32 copy or view.
py::array_t<float> Map32(const py::object& obj, const std::string& name) {
  const HeldMat m = FloatMap(obj, name, 1);
  py::array_t<float> a({m.mat.rows, m.mat.cols});
  for (int r = 0; r < m.mat.rows; ++r)
    std::memcpy(a.mutable_data(r, 0), m.mat.ptr<float>(r), sizeof(float) * m.mat.cols);
  return a;
}

py::object EvalDepthFn(const py::object& pred, const py::object& gt, const py::kwargs& kwargs) {
  const py::array_t<float> p = Map32(pred, "pred"), g = Map32(gt, "gt");
  if (p.shape(0) != g.shape(0) || p.shape(1) != g.shape(1))
    ThrowValue("pred: shape (" + std::to_string(p.shape(0)) + ", " + std::to_string(p.shape(1)) +
               ") differs from gt (" + std::to_string(g.shape(0)) + ", " +
               std::to_string(g.shape(1)) + ")");
  const DepthEvalOptions o =
      OptionsFrom(DepthEvalSettings::Table(), kwargs, "eval_depth").ToOptions();
  nlohmann::json record;
  {
    py::gil_scoped_release release;
    record = DepthEvaluationJson(p.data(), g.data(), static_cast<int>(p.shape(1)),
                                 static_cast<int>(p.shape(0)), o);
  }
  return MakeRecord(DepthMetricsKind(), record);
}

py::object DemonDepthFn(const py::object& pred, const py::object& gt, double translation_norm) {
  const py::array_t<float> p = Map32(pred, "pred"), g = Map32(gt, "gt");
  if (p.shape(0) != g.shape(0) || p.shape(1) != g.shape(1))
    ThrowValue("pred: shape differs from gt");
  const DemonDepthErrors e =
      ComputeDemonDepthErrors(p.data(), g.data(), static_cast<int>(p.shape(1)),
                              static_cast<int>(p.shape(0)), translation_norm);
  py::dict d;
  d["l1_inv"] = e.l1_inv;
  d["sc_inv"] = e.sc_inv;
  d["l1_rel"] = e.l1_rel;
  d["num_valid"] = e.num_valid;
  return MakeRecord("DemonDepthErrors", d);
}

py::object DemonMotionFn(const py::object& gt, const py::object& est) {
  const RelativePose g = PoseOf(gt, "gt"), e = PoseOf(est, "est");
  const DemonMotionErrors m = ComputeDemonMotionErrors(g.R, g.t, e.R, e.t);
  py::dict d;
  d["rotation_deg"] = m.rotation_deg;
  d["translation_deg"] = m.translation_deg;
  d["translation_distance"] = m.translation_distance;
  return MakeRecord("DemonMotionErrors", d);
}

// Trajectories: (stamps (N,), poses N x 4 x 4 world_from_cam) arrays or a file path.
Trajectory TrajectoryArg(const py::object& obj, const std::string& format,
                         const std::string& name) {
  if (py::isinstance<py::str>(obj) || py::hasattr(obj, "__fspath__"))
    return ReadTrajectory(PathArg(obj, name), format);
  Trajectory t;
  py::object poses = obj, stamps = py::none();
  if (py::isinstance<py::tuple>(obj) && py::len(obj) == 2) {
    stamps = obj.cast<py::tuple>()[0];
    poses = obj.cast<py::tuple>()[1];
  }
  const py::array a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(poses);
  if (!a || a.ndim() != 3 || a.shape(1) != 4 || a.shape(2) != 4)
    ThrowValue(name + ": expected N x 4 x 4 world_from_cam poses (or (stamps, poses), or a path)");
  const size_t n = static_cast<size_t>(a.shape(0));
  const double* p = static_cast<const double*>(a.data());
  for (size_t i = 0; i < n; ++i) {
    Eigen::Matrix4d T;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) T(r, c) = p[i * 16 + r * 4 + c];
    if (!T.allFinite()) ThrowValue(name + ": pose " + std::to_string(i) + " is not finite");
    t.world_from_cam.push_back(T);
  }
  t.stamps = stamps.is_none() ? std::vector<double>()
                              : Vector(stamps, name + " stamps", static_cast<long>(n));
  if (stamps.is_none())
    for (size_t i = 0; i < n; ++i) t.stamps.push_back(static_cast<double>(i));
  return t;
}

py::object EvalTrajectoryFn(const py::object& gt, const py::object& est, const std::string& format,
                            const py::object& segment_lengths, const py::kwargs& kwargs) {
  if (format != "kitti" && format != "tum")
    ThrowValue("format: must be kitti or tum, got '" + format + "'");
  const Trajectory g = TrajectoryArg(gt, format, "gt"), e = TrajectoryArg(est, format, "est");
  TrajectoryEvalOptions o = OptionsFrom(TrajectoryEvalOptions::Table(), kwargs, "eval_trajectory");
  if (!segment_lengths.is_none()) o.segment_lengths = Vector(segment_lengths, "segment_lengths");
  TrajectoryErrors r;
  {
    py::gil_scoped_release release;
    r = format == "kitti" ? EvaluateKittiTrajectory(g, e, o) : EvaluateTumTrajectory(g, e, o);
  }
  py::dict d;
  d["alignment_transform"] = ToArray(Eigen::MatrixXd(r.alignment));
  return MakeRecord(TrajectoryKind(), TrajectoryErrorsToJson(r, o.alignment), d);
}

py::object ReadTrajectoryFn(const py::object& path, const std::string& format) {
  const Trajectory t = ReadTrajectory(PathArg(path, "path"), format);
  py::array_t<double> poses({static_cast<py::ssize_t>(t.size()), py::ssize_t{4}, py::ssize_t{4}});
  for (size_t i = 0; i < t.size(); ++i)
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) poses.mutable_at(i, r, c) = t.world_from_cam[i](r, c);
  return py::make_tuple(ToArray(t.stamps), poses);
}

}  // namespace

void RegisterMetrics(py::module_& m) {
  PoseErrorsKind();
  DepthMetricsKind();
  TrajectoryKind();
  m.def("pose_errors", &PoseErrorsFn, py::arg("gt"), py::arg("est"),
        "pose_errors(gt, est) -> Record(rotation_deg, translation_deg, pose_deg)\n\n"
        "Angle of R_gt^T R_est, angle between the translation directions, and SuperGlue's pair "
        "error\n"
        "max(R, min(t, 180 - t)). gt, est: Pose, 4 x 4, (R, t), or a PoseResult.");
  m.def(
      "pose_auc",
      [](const py::object& errors, const py::object& thresholds) {
        std::vector<double> e;
        for (const auto& v : errors) e.push_back(v.is_none() ? INFINITY : v.cast<double>());
        return PoseAuc(e, Vector(thresholds, "thresholds"));
      },
      py::arg("errors"), py::arg("thresholds") = CompareOptions().thresholds,  // the report's
      "SuperGlue's pose AUC (in [0, 1]) at each threshold (deg); failures as inf / None / 180.");
  m.def("eval_depth", &EvalDepthFn, py::arg("pred"), py::arg("gt"),
        DocWithOptions(
            "eval_depth",
            "eval_depth(pred, gt, **options) -> Record(abs_rel, sq_rel, rmse, rmse_log, a1..a3, "
            "...)\n\n"
            "Depth metrics as published (KITTI set, DeMoN's; with focal_baseline D1-all and the "
            "bad-N\n"
            "rates bad_1, bad_2, bad_3, disparity = focal_baseline / depth) of an H x W prediction "
            "against\n"
            "ground truth; dense protocol (holes score as the median, and as bad in bad_N) by "
            "default.",
            {"depth_eval"}));
  m.def(
      "demon_depth_errors", &DemonDepthFn, py::arg("pred"), py::arg("gt"),
      py::arg("translation_norm"),
      "DeMoN's L1-inv, sc-inv, L1-rel of a unit-baseline prediction against metric ground truth.");
  m.def("demon_motion_errors", &DemonMotionFn, py::arg("gt"), py::arg("est"),
        "DeMoN's rotation / translation-angle / translation-distance errors.");
  m.def("eval_trajectory", &EvalTrajectoryFn, py::arg("gt"), py::arg("est"),
        py::arg("format") = "kitti", py::kw_only(), py::arg("segment_lengths") = py::none(),
        DocWithOptions(
            "eval_trajectory",
            "eval_trajectory(gt, est, format='kitti', *, segment_lengths=None, **options) -> "
            "Record\n\n"
            "KITTI odometry errors (t_err %, r_err deg / 100 m over 100..800 m segments; None "
            "without a\n"
            "segment) and ATE RMSE after Umeyama alignment (`alignment` names it, "
            "alignment_scale and\n"
            "the 4 x 4 alignment_transform apply it), as `twoview eval-trajectory` reports them.\n"
            "gt, est: paths (KITTI / TUM text), N x 4 x 4 world_from_cam\n"
            "arrays, or (stamps, poses).",
            {"trajectory_eval"}));
  m.def("read_trajectory", &ReadTrajectoryFn, py::arg("path"), py::arg("format") = "kitti",
        "(stamps (N,), world_from_cam N x 4 x 4) of a KITTI or TUM trajectory file.");
}

}  // namespace twoview::python
