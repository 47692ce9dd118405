// twoview.PoseResult: the result of estimate_relative_pose and pose() (PoseResult of
// geometry/core/types.h), with F from the cameras' K and, for pose(), the pipeline's JSON.
// Its data attributes are the keys of the pose record (PoseResultToJson, docs/schema/solve.json)
// made once per result; E, F, the inlier flags and the conveniences (ok, pose, R, t) are the
// extras that record's schema lists under "x-python".
#include <deque>

#include <Eigen/LU>

#include "bindings.h"
#include "experiments/io/pose_json.h"
#include "geometry/solvers/essential_matrix.h"

namespace twoview::python {
namespace {

const RecordKind& Kind() {
  static const RecordKind& kind = DeclareRecordKind(
      RecordKind("PoseResult", "solve.json")
          .Types({{"cam1_from_cam0", FieldType::kPose}, {"gt_cam1_from_cam0", FieldType::kPose}})
          .Defaults({{"detail", ""},
                     {"counts", nlohmann::json::object()},
                     {"errors", nullptr},
                     {"uncertainty", nullptr},
                     {"gt_cam1_from_cam0", nullptr}})
          .Extras({"ok", "pose", "R", "t", "E", "F", "inliers", "camera0", "camera1", "json",
                   "matches", "covariance", "sigma_rotation_deg", "sigma_translation_deg"})
          .Aliases({{"iterations", "ransac_iterations"}}));
  return kind;
}

// A pose record with every optional key set: its keys and the kind of value each holds.
const nlohmann::json& FullRecord() {
  static const nlohmann::json record = [] {
    PoseResult full;
    full.detail = "-";
    full.counts["-"] = 0;
    full.covariance.valid = true;
    return PoseResultToJson(full, RelativePose());
  }();
  return record;
}

// The pose's uncertainty back from its record (pickles).
PoseCovariance CovarianceFromPython(const py::handle& obj) {
  const py::dict u = obj.cast<py::dict>();
  PoseCovariance c;
  c.valid = true;
  c.method = u["method"].cast<std::string>();
  c.sigma_rotation_deg = u["sigma_rotation_deg"].cast<double>();
  c.sigma_translation_deg = u["sigma_translation_deg"].cast<double>();
  c.residual_sigma_px = u["residual_sigma_px"].cast<double>();
  c.num_matches = u["num_matches"].cast<int>();
  const auto cov = u["covariance"].cast<std::vector<std::vector<double>>>();
  const auto basis = u["translation_basis"].cast<std::vector<std::vector<double>>>();
  for (int r = 0; r < 5; ++r)
    for (int k = 0; k < 5; ++k) c.covariance(r, k) = cov.at(r).at(k);
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 2; ++k) c.translation_basis(r, k) = basis.at(r).at(k);
  return c;
}

PoseStatus StatusFromName(const std::string& s) {
  if (s == "ok") return PoseStatus::kOk;
  if (s == "degenerate") return PoseStatus::kDegenerate;
  return PoseStatus::kFailed;
}

// F = K1^-T E K0^-1 at unit Frobenius norm, as in `twoview pose`'s JSON.
Eigen::Matrix3d Fundamental(const PyPoseResult& r) {
  return FundamentalFromEssential(r.camera0, r.camera1, r.result.E);
}

PyPoseResult Make(PoseResult result, const Camera& camera0, const Camera& camera1, py::object json,
                  py::object matches, const std::optional<RelativePose>& gt) {
  PyPoseResult r{std::move(result),  camera0, camera1,   std::move(json),
                 std::move(matches), gt,      py::dict()};
  r.fields = RecordFields(Kind(), PoseResultToJson(r.result, gt));
  return r;
}

py::dict AsDict(const PyPoseResult& r) {
  const PoseResult& p = r.result;
  py::dict d(r.fields);
  d["R"] = ToArray(Eigen::MatrixXd(p.cam1_from_cam0.R));
  d["t"] = ToVector(p.cam1_from_cam0.t);
  d["E"] = ToArray(Eigen::MatrixXd(p.E));
  d["F"] = ToArray(Eigen::MatrixXd(Fundamental(r)));
  d["inliers"] = ToBoolArray(p.inliers);
  return d;
}

std::string Repr(const PyPoseResult& r) {
  const PoseResult& p = r.result;
  std::string s = std::string("PoseResult(status='") + ToString(p.status) + "'";
  if (!p.detail.empty()) s += ", detail='" + p.detail + "'";
  s += ", inliers=" + std::to_string(p.num_inliers) + "/" + std::to_string(p.num_matches) +
       ", pose=" + std::string(py::repr(PoseObject(p.cam1_from_cam0))) + ")";
  return s;
}

// The C++ result as pickle state (what the record is made from, exactly).
py::dict State(const PyPoseResult& r) {
  const PoseResult& p = r.result;
  py::dict d;
  d["status"] = ToString(p.status);
  d["detail"] = p.detail;
  d["R"] = ToArray(Eigen::MatrixXd(p.cam1_from_cam0.R));
  d["t"] = ToVector(p.cam1_from_cam0.t);
  d["E"] = ToArray(Eigen::MatrixXd(p.E));
  d["num_matches"] = p.num_matches;
  d["num_inliers"] = p.num_inliers;
  d["ransac_iterations"] = p.ransac_iterations;
  d["timings_ms"] = ToDict(p.timings_ms);
  d["counts"] = ToDict(p.counts);
  if (r.gt) d["gt"] = PoseObject(*r.gt);
  if (p.covariance.valid) d["uncertainty"] = JsonToPython(PoseCovarianceToJson(p.covariance));
  return d;
}

PyPoseResult FromState(const py::tuple& t) {
  if (t.size() != 6) throw std::runtime_error("PoseResult: bad pickle state");
  const py::dict d = t[0].cast<py::dict>();
  PoseResult p;
  p.status = StatusFromName(d["status"].cast<std::string>());
  p.detail = d["detail"].cast<std::string>();
  p.cam1_from_cam0.R = Matrix3(d["R"], "R");
  p.cam1_from_cam0.t = Eigen::Map<const Eigen::Vector3d>(Vector(d["t"], "t", 3).data());
  p.E = Matrix3(d["E"], "E");
  for (int f : t[1].cast<std::vector<int>>()) p.inliers.push_back(static_cast<char>(f));
  p.num_matches = d["num_matches"].cast<int>();
  p.num_inliers = d["num_inliers"].cast<int>();
  // Pickles of earlier releases named it "iterations".
  p.ransac_iterations =
      (d.contains("ransac_iterations") ? d["ransac_iterations"] : d["iterations"]).cast<int>();
  p.timings_ms = d["timings_ms"].cast<std::map<std::string, double>>();
  p.counts = d["counts"].cast<std::map<std::string, double>>();
  if (d.contains("uncertainty")) p.covariance = CovarianceFromPython(d["uncertainty"]);
  std::optional<RelativePose> gt;
  if (d.contains("gt")) gt = PoseArg(d["gt"], "gt");
  return Make(std::move(p), t[2].cast<Camera>(), t[3].cast<Camera>(), t[4], t[5], gt);
}

// The property `name` reading the record's `key` (a deprecated name when they differ).
template <class T>
void AddField(py::class_<PyPoseResult>& cls, const std::string& name, const std::string& key) {
  static std::deque<std::string> names;  // pybind11 keeps the pointer
  names.push_back(name);
  cls.def_property_readonly(names.back().c_str(), [name, key](const PyPoseResult& r) -> T {
    if (name != key) WarnDeprecated("PoseResult", name, key);
    return r.fields[py::str(key)].template cast<T>();
  });
}

}  // namespace

py::object PoseResultObject(PoseResult result, const Camera& camera0, const Camera& camera1,
                            py::object json, py::object matches,
                            const std::optional<RelativePose>& gt) {
  return py::cast(
      Make(std::move(result), camera0, camera1, std::move(json), std::move(matches), gt));
}

void RegisterResults(py::module_& m) {
  using R = PyPoseResult;
  auto cls = py::class_<R>(
      m, "PoseResult",
      "A relative pose estimate. Its fields are the keys of the JSON result (`twoview solve`):\n"
      "status 'ok' | 'degenerate' | 'failed' (with detail), cam1_from_cam0 (a Pose, |t| = 1),\n"
      "num_matches, num_inliers, ransac_iterations, timings_ms, counts, and errors and\n"
      "gt_cam1_from_cam0 when scored against a ground truth (else None). Beside them: E and F\n"
      "(x1^T F x0 = 0 in pixels), the inlier flags per input match, pose, R, t, ok. pose()\n"
      "results carry the CLI's JSON too.");
  // One property per key of the record (and per deprecated name), typed as the key's value
  // so that the stubs say int, str, dict or Pose; keys that may be absent give any value.
  std::map<std::string, std::string> names;  // attribute -> key
  for (const auto& [key, v] : FullRecord().items()) names[key] = key;
  for (const auto& [old, key] : Kind().aliases) names[old] = key;
  for (const auto& [name, key] : names) {
    const nlohmann::json& v = FullRecord()[key];
    const auto d = Kind().defaults.find(key);
    if (d != Kind().defaults.end() && d->second.is_null())
      AddField<py::object>(cls, name, key);
    else if (Kind().types.count(key))
      AddField<RelativePose>(cls, name, key);
    else if (v.is_number_integer())
      AddField<int>(cls, name, key);
    else if (v.is_string())
      AddField<std::string>(cls, name, key);
    else
      AddField<py::dict>(cls, name, key);
  }
  cls.def_property_readonly("ok", [](const R& r) { return r.result.status == PoseStatus::kOk; })
      .def_property_readonly(
          "pose", [](const R& r) { return PoseObject(r.result.cam1_from_cam0); },
          "twoview.Pose cam1_from_cam0.")
      .def_property_readonly(
          "R", [](const R& r) { return ToArray(Eigen::MatrixXd(r.result.cam1_from_cam0.R)); })
      .def_property_readonly("t", [](const R& r) { return ToVector(r.result.cam1_from_cam0.t); })
      .def_property_readonly(
          "E", [](const R& r) { return ToArray(Eigen::MatrixXd(r.result.E)); },
          "Essential matrix, x1n^T E x0n = 0 for normalized points.")
      .def_property_readonly(
          "F", [](const R& r) { return ToArray(Eigen::MatrixXd(Fundamental(r))); },
          "Fundamental matrix K1^-T E K0^-1 (pixels), Frobenius norm 1, the sign of E.")
      .def_property_readonly(
          "inliers", [](const R& r) { return ToBoolArray(r.result.inliers); },
          "bool array, one flag per input match.")
      .def_property_readonly(
          "covariance",
          [](const R& r) -> py::object {
            if (!r.result.covariance.valid) return py::none();
            return ToArray(Eigen::MatrixXd(r.result.covariance.covariance));
          },
          "5 x 5 covariance of the pose in tangent coordinates (radians^2): the rotation as\n"
          "R_true = Exp(w) R, then the translation direction in uncertainty['translation_basis'];\n"
          "None when the pose has none (not refined, or degenerate before the estimate).")
      .def_property_readonly(
          "sigma_rotation_deg",
          [](const R& r) -> py::object {
            if (!r.result.covariance.valid) return py::none();
            return py::float_(r.result.covariance.sigma_rotation_deg);
          },
          "1-sigma (RMS) bound of the rotation error in degrees, or None.")
      .def_property_readonly(
          "sigma_translation_deg",
          [](const R& r) -> py::object {
            if (!r.result.covariance.valid) return py::none();
            return py::float_(r.result.covariance.sigma_translation_deg);
          },
          "1-sigma (RMS) bound of the translation direction's error in degrees, or None.")
      .def_property_readonly("camera0", [](const R& r) { return r.camera0; })
      .def_property_readonly("camera1", [](const R& r) { return r.camera1; })
      .def_property_readonly(
          "json", [](const R& r) { return r.json; },
          "pose(): the object `twoview pose` writes (a dict); None otherwise.")
      .def_property_readonly(
          "matches", [](const R& r) { return r.matches; },
          "pose(): the matches the estimator saw, in the input images' pixels (what\n"
          "`twoview pose --save-matches` writes): a Record with x0, x1 (N x 2), inliers\n"
          "(bool N), sampson_px (N, under the estimate) and confidence (N, or empty);\n"
          "None for a baseline's result and for estimate_relative_pose.")
      .def(
          "keys", [](const R& r) { return py::list(r.fields.attr("keys")()); },
          "The keys of the record (the JSON result's).")
      .def("__getitem__",
           [](const R& r, const std::string& key) -> py::object {
             if (!r.fields.contains(key)) throw py::key_error(key);
             return r.fields[py::str(key)];
           })
      .def("__contains__",
           [](const R& r, const std::string& key) { return r.fields.contains(key); })
      .def(
          "_record", [](const R& r) { return JsonToPython(PoseResultToJson(r.result, r.gt)); },
          "The JSON record the fields were made from.")
      .def("as_dict", &AsDict, "The record's fields and R, t, E, F, inliers as a dict.")
      .def("__repr__", &Repr)
      .def(py::pickle(
          [](const R& r) {
            const PoseResult& p = r.result;
            return py::make_tuple(State(r), std::vector<int>(p.inliers.begin(), p.inliers.end()),
                                  r.camera0, r.camera1, r.json, r.matches);
          },
          &FromState));
}

}  // namespace twoview::python
