// twoview.PoseResult: the result of estimate_relative_pose and pose() (PoseResult of
// geometry/core/types.h), with F from the cameras' K and, for pose(), the pipeline's JSON.
#include "bindings.h"
#include "geometry/solvers/essential_matrix.h"

namespace twoview::python {
namespace {

PoseStatus StatusFromName(const std::string& s) {
  if (s == "ok") return PoseStatus::kOk;
  if (s == "degenerate") return PoseStatus::kDegenerate;
  return PoseStatus::kFailed;
}

// F = K1^-T E K0^-1 at unit Frobenius norm, as in `twoview pose`'s JSON.
Eigen::Matrix3d Fundamental(const PyPoseResult& r) {
  return FundamentalFromEssential(r.camera0, r.camera1, r.result.E);
}

py::dict AsDict(const PyPoseResult& r) {
  const PoseResult& p = r.result;
  py::dict d;
  d["status"] = ToString(p.status);
  d["detail"] = p.detail;
  d["R"] = ToArray(Eigen::MatrixXd(p.cam1_from_cam0.R));
  d["t"] = ToVector(p.cam1_from_cam0.t);
  d["E"] = ToArray(Eigen::MatrixXd(p.E));
  d["F"] = ToArray(Eigen::MatrixXd(Fundamental(r)));
  d["inliers"] = ToBoolArray(p.inliers);
  d["num_matches"] = p.num_matches;
  d["num_inliers"] = p.num_inliers;
  d["iterations"] = p.ransac_iterations;
  d["timings_ms"] = ToDict(p.timings_ms);
  d["counts"] = ToDict(p.counts);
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

}  // namespace

py::object PoseResultObject(PoseResult result, const Camera& camera0, const Camera& camera1,
                            py::object json, py::object matches) {
  return py::cast(
      PyPoseResult{std::move(result), camera0, camera1, std::move(json), std::move(matches)});
}

void RegisterResults(py::module_& m) {
  using R = PyPoseResult;
  py::class_<R>(
      m, "PoseResult",
      "A relative pose estimate: status 'ok' | 'degenerate' | 'failed' (with detail), the pose\n"
      "cam1_from_cam0 (R, t with |t| = 1), E and F (x1^T F x0 = 0 in pixels), the inlier flags\n"
      "per input match, counts and stage timings. pose() results carry the CLI's JSON too.")
      .def_property_readonly("status",
                             [](const R& r) { return std::string(ToString(r.result.status)); })
      .def_property_readonly("ok", [](const R& r) { return r.result.status == PoseStatus::kOk; })
      .def_property_readonly("detail", [](const R& r) { return r.result.detail; })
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
      .def_property_readonly("num_matches", [](const R& r) { return r.result.num_matches; })
      .def_property_readonly("num_inliers", [](const R& r) { return r.result.num_inliers; })
      .def_property_readonly("iterations", [](const R& r) { return r.result.ransac_iterations; })
      .def_property_readonly("timings_ms", [](const R& r) { return ToDict(r.result.timings_ms); })
      .def_property_readonly("counts", [](const R& r) { return ToDict(r.result.counts); })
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
      .def("as_dict", &AsDict, "The fields as a dict of numpy arrays and numbers.")
      .def("__repr__", &Repr)
      .def(py::pickle(
          [](const R& r) {
            const PoseResult& p = r.result;
            return py::make_tuple(AsDict(r), std::vector<int>(p.inliers.begin(), p.inliers.end()),
                                  r.camera0, r.camera1, r.json, r.matches);
          },
          [](const py::tuple& t) {
            if (t.size() != 6) throw std::runtime_error("PoseResult: bad pickle state");
            const py::dict d = t[0].cast<py::dict>();
            R r;
            r.result.status = StatusFromName(d["status"].cast<std::string>());
            r.result.detail = d["detail"].cast<std::string>();
            r.result.cam1_from_cam0.R = Matrix3(d["R"], "R");
            r.result.cam1_from_cam0.t =
                Eigen::Map<const Eigen::Vector3d>(Vector(d["t"], "t", 3).data());
            r.result.E = Matrix3(d["E"], "E");
            for (int f : t[1].cast<std::vector<int>>())
              r.result.inliers.push_back(static_cast<char>(f));
            r.result.num_matches = d["num_matches"].cast<int>();
            r.result.num_inliers = d["num_inliers"].cast<int>();
            r.result.ransac_iterations = d["iterations"].cast<int>();
            r.result.timings_ms = d["timings_ms"].cast<std::map<std::string, double>>();
            r.result.counts = d["counts"].cast<std::map<std::string, double>>();
            r.camera0 = t[2].cast<Camera>();
            r.camera1 = t[3].cast<Camera>();
            r.json = t[4];
            r.matches = t[5];
            return r;
          }));
}

}  // namespace twoview::python
