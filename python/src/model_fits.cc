// The robust model fits on the user's matches: find_fundamental and find_homography (the
// library's loop, FitTwoViewModel: the record of `twoview solve --model`) and find_rotation.
#include "bindings.h"
#include "experiments/io/estimate_records.h"
#include "geometry/core/camera_io.h"
#include "geometry/core/normalized_matches.h"
#include "geometry/estimators/rotation_estimator.h"
#include "geometry/pose/fit_two_view_model.h"
#include "geometry/robust/lo_ransac.h"
#include "options.h"

namespace twoview::python {

namespace {

// A robust fit of `Estimator` (homography or rotation) on the matches: the model in
// normalized coordinates, its inliers and the loop's statistics.
template <class Estimator>
py::dict RobustFit(const py::object& x0, const py::object& x1, const Camera& c0, const Camera& c1,
                   const py::object& confidence, const py::kwargs& kwargs, const std::string& where,
                   Eigen::Matrix3d* model, bool* success) {
  const Correspondences m = MatchesArg(x0, x1, confidence);
  const RansacOptions o = OptionsFrom(RansacOptions::Table(), kwargs, where);
  RansacResult<Eigen::Matrix3d> r;
  {
    py::gil_scoped_release release;
    const NormalizedMatches nm = NormalizeMatches(c0, c1, m.x0, m.x1);
    Estimator est(nm);
    r = RunLoRansac(est, o, m.confidence, MsacScorer(o.threshold_px));
  }
  *model = r.model;
  *success = r.success;
  py::dict d;
  d["status"] = r.success ? "ok" : "failed";
  d["inliers"] = ToBoolArray(r.inliers.empty() ? std::vector<char>(m.size(), 0) : r.inliers);
  d["num_inliers"] = r.num_inliers;
  d["iterations"] = r.iterations;
  d["cost"] = r.cost;
  return d;
}

// The kind of find_fundamental's and find_homography's records (records.json#/$defs/ModelFit).
const RecordKind& ModelFitKind() {
  static const RecordKind& kind =
      DeclareRecordKind(RecordKind("ModelFit", "records.json#/$defs/ModelFit")
                            .Types({{"F", FieldType::kMatrix},
                                    {"F_normalized", FieldType::kMatrix},
                                    {"H", FieldType::kMatrix},
                                    {"H_normalized", FieldType::kMatrix},
                                    {"cam1_from_cam0", FieldType::kPose}})
                            .Defaults({{"F", nullptr},
                                       {"F_normalized", nullptr},
                                       {"H", nullptr},
                                       {"H_normalized", nullptr},
                                       {"cam1_from_cam0", nullptr}})
                            .Extras({"inliers"})
                            .Aliases({{"iterations", "ransac_iterations"}}));
  return kind;
}

// F or H by the library's loop (FitTwoViewModel): the record `twoview solve --model` writes.
py::object ModelFitFn(TwoViewModel model, const py::object& x0, const py::object& x1,
                      const py::object& camera0, const py::object& camera1,
                      const py::object& confidence, const py::kwargs& kwargs,
                      const std::string& where) {
  const Camera c0 = CameraArg(camera0, "camera0"), c1 = CameraArg(camera1, "camera1");
  const Correspondences m = MatchesArg(x0, x1, confidence);
  // solver=fn or a name registered for this model (python_solvers.cc) in place of the
  // seven- or four-point solver.
  std::optional<ModelSolverEntry> solver;
  py::kwargs options;
  for (const auto& [k, v] : kwargs) {
    if (py::cast<std::string>(k) == "solver")
      solver = ModelSolverArg(v, ToString(model));
    else
      options[k] = v;
  }
  const RansacOptions o = OptionsFrom(RansacOptions::Table(), options, where);
  ModelFitResult r;
  {
    py::gil_scoped_release release;
    r = FitTwoViewModel(model, c0, c1, m, o, solver ? &*solver : nullptr);
  }
  py::dict d;
  d["inliers"] = ToBoolArray(r.inliers);
  return MakeRecord(ModelFitKind(), ModelFitToJson(r), d);
}

py::object FundamentalFn(const py::object& x0, const py::object& x1, const py::object& camera0,
                         const py::object& camera1, const py::object& confidence,
                         const py::kwargs& kwargs) {
  return ModelFitFn(TwoViewModel::kFundamental, x0, x1, camera0, camera1, confidence, kwargs,
                    "find_fundamental");
}

py::object HomographyFn(const py::object& x0, const py::object& x1, const py::object& camera0,
                        const py::object& camera1, const py::object& confidence,
                        const py::kwargs& kwargs) {
  return ModelFitFn(TwoViewModel::kHomography, x0, x1, camera0, camera1, confidence, kwargs,
                    "find_homography");
}

py::object RotationFn(const py::object& x0, const py::object& x1, const py::object& camera0,
                      const py::object& camera1, const py::object& confidence,
                      const py::kwargs& kwargs) {
  const Camera c0 = CameraArg(camera0, "camera0"), c1 = CameraArg(camera1, "camera1");
  Eigen::Matrix3d R;
  bool ok = false;
  py::dict d =
      RobustFit<RotationEstimator>(x0, x1, c0, c1, confidence, kwargs, "find_rotation", &R, &ok);
  d["R"] = ok ? py::object(ToArray(Eigen::MatrixXd(R))) : py::none();
  return MakeRecord("RotationResult", d);
}

}  // namespace

void RegisterModelFits(py::module_& m) {
  const std::string matches = kMatchesDoc;
  m.def("find_homography", &HomographyFn, py::arg("x0"), py::arg("x1"), py::arg("camera0"),
        py::arg("camera1"), py::kw_only(), py::arg("match_confidence") = py::none(),
        DocWithOptions(
            "find_homography",
            "find_homography(x0, x1, camera0, camera1, *, match_confidence=None, **options) -> "
            "Record\n\n"
            "Robust homography x1 ~ H x0 (the pose estimator's LO-RANSAC with 4-point samples,\n"
            "DLT refit, transfer error in pixels of image 1): H in pixels (H[2, 2] = 1),\n"
            "H_normalized between normalized points, inliers, median_error_px; None when\n"
            "status is 'failed'. The record of `twoview solve --model H --model-only`.\n"
            "solver=fn (or a name of register_solver(..., model='H')): your minimal solver,\n"
            "fn(x0n, x1n) on the sample's normalized points -> candidate H's.\n" +
                matches,
            {"ransac"}));
  ModelFitKind();
  m.def("find_fundamental", &FundamentalFn, py::arg("x0"), py::arg("x1"), py::arg("camera0"),
        py::arg("camera1"), py::kw_only(), py::arg("match_confidence") = py::none(),
        DocWithOptions(
            "find_fundamental",
            "find_fundamental(x0, x1, camera0, camera1, *, match_confidence=None, **options) -> "
            "Record\n\n"
            "Robust fundamental matrix x1^T F x0 = 0 (the pose estimator's LO-RANSAC with\n"
            "7-point samples, reweighted 8-point refit, Sampson error in pixels): F in pixels\n"
            "(unit Frobenius norm), F_normalized between normalized points, inliers,\n"
            "median_error_px, and cam1_from_cam0 from the essential matrix nearest F_normalized\n"
            "(cheirality on the inliers); None when status is 'failed'. The record of\n"
            "`twoview solve --model F --model-only`.\n"
            "solver=fn (or a name of register_solver(..., model='F')): your minimal solver,\n"
            "fn(x0n, x1n) on the sample's normalized points (fn.sample_size of them, else 7)\n"
            "-> candidate F's in normalized coordinates.\n" +
                matches,
            {"ransac"}));
  m.def("find_rotation", &RotationFn, py::arg("x0"), py::arg("x1"), py::arg("camera0"),
        py::arg("camera1"), py::kw_only(), py::arg("match_confidence") = py::none(),
        DocWithOptions("find_rotation",
                       "find_rotation(x0, x1, camera0, camera1, *, match_confidence=None, "
                       "**options) -> Record\n\n"
                       "Robust pure rotation x1 ~ K1 R K0^-1 x0 (LO-RANSAC, 2-point samples): R\n"
                       "(cam1_from_cam0), inliers.\n" +
                           matches,
                       {"ransac"}));
}

}  // namespace twoview::python
