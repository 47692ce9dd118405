// Shared pieces of the Python bindings: one Register* function per area (each in its own
// file), the argument converters (numpy arrays, cameras, poses) and the generic result record.
//
// Conventions of every binding:
//  - arrays are checked and converted with the GIL held, the C++ call runs without it
//    (py::gil_scoped_release), results are converted back with it;
//  - images and maps are read in place (zero copy) when their pixels are contiguous; point
//    lists are copied into the library's std::vector types (a memcpy for float64 arrays);
//  - bad input raises TypeError (wrong type or dtype) or ValueError (shape, size, NaN, an
//    option), naming the argument; degenerate geometry is a status on the result.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <nlohmann/json.hpp>

#include <opencv2/core.hpp>

#include "geometry/core/camera.h"
#include "geometry/core/types.h"
#include "geometry/solvers/essential_solver.h"
#include "geometry/solvers/model_solver.h"
#include "learned/flow/flow_matcher.h"

namespace twoview::python {

namespace py = pybind11;

void RegisterRecord(py::module_& m);
void RegisterRecordKinds(py::module_& m);
void RegisterOptions(py::module_& m);
void RegisterCameras(py::module_& m);
void RegisterResults(py::module_& m);
void RegisterEstimators(py::module_& m);
void RegisterModelFits(py::module_& m);  // model_fits.cc
// The documentation of x0, x1, camera0, camera1 shared by the estimators (estimators.cc).
extern const char* const kMatchesDoc;
void RegisterSolvers(py::module_& m);
void RegisterFlows(py::module_& m);
void RegisterMasks(py::module_& m);
void RegisterDepth(py::module_& m);
void RegisterPipeline(py::module_& m);
void RegisterMetrics(py::module_& m);
void RegisterExperiments(py::module_& m);
void RegisterReports(py::module_& m);
void RegisterPythonSolvers(py::module_& m);
void RegisterViz(py::module_& m);

// ---- exceptions -------------------------------------------------------------------------
[[noreturn]] void ThrowType(const std::string& message);   // TypeError
[[noreturn]] void ThrowValue(const std::string& message);  // ValueError

// ---- points and small matrices (copied) ---------------------------------------------------
// An N x 2 (N x 3) array of any real dtype and layout; TypeError for other dtypes, ValueError
// for another shape or a non-finite value, naming `name`.
Vec2List Points2(const py::handle& obj, const std::string& name);
Vec3List Points3(const py::handle& obj, const std::string& name);
// A 1-D array of `n` finite numbers (n < 0: any length).
std::vector<double> Vector(const py::handle& obj, const std::string& name, long n = -1);
// A rows x cols array of finite numbers.
Eigen::MatrixXd Matrix(const py::handle& obj, const std::string& name, int rows, int cols);
Eigen::Matrix3d Matrix3(const py::handle& obj, const std::string& name);
// Inlier flags (bool array of n) or indices (integer array) -> sorted indices.
std::vector<int> Indices(const py::handle& obj, const std::string& name, size_t n);

py::array_t<double> ToArray(const Vec2List& v);
py::array_t<double> ToArray(const Vec3List& v);
py::array_t<double> ToArray(const std::vector<double>& v);
py::array_t<double> ToArray(const Eigen::MatrixXd& m);   // row-major copy, shape (rows, cols)
py::array_t<double> ToVector(const Eigen::VectorXd& v);  // shape (n,)
py::array_t<bool> ToBoolArray(const std::vector<char>& flags);

// ---- images and maps (in place) -------------------------------------------------------------
// An 8-bit image as OpenCV sees it: H x W gray, H x W x 1, H x W x 3 (BGR) or H x W x 4
// (BGRA) uint8 with contiguous pixels (any row stride): a header over the array's memory.
// float32 / float64 images with values in [0, 1] are converted to 8 bits (a copy). The array
// memory stays alive as long as the returned HeldMat.
struct HeldMat {
  cv::Mat mat;
  py::object owner;  // keeps the memory `mat` points into alive
};
HeldMat Image8(const py::handle& obj, const std::string& name);
// A float map read in place when float32 with contiguous pixels (float64 is converted):
// H x W x channels (channels == 1 also accepts H x W). ValueError names the argument.
HeldMat FloatMap(const py::handle& obj, const std::string& name, int channels);
// A flow (H x W x 2, image 0 -> image 1) through FloatMap: NaN marks an unknown pixel (one NaN
// component makes the whole pixel unknown, as the flow files store it: a copy then); an
// infinite value is a ValueError naming `name` and the pixel.
HeldMat FlowValues(const py::handle& obj, const std::string& name);
// A map of finite values (H x W) of `size`, the size of `size_of` (ValueError naming `name`).
HeldMat FiniteMap(const py::handle& obj, const std::string& name, const cv::Size& size,
                  const std::string& size_of);
// A cv::Mat as a numpy array sharing its memory (the array keeps the Mat alive). An empty Mat
// gives None.
py::object ToNumpy(const cv::Mat& mat);

// A str or os.PathLike as a path string.
std::string PathArg(const py::handle& obj, const std::string& name);

// ---- cameras and poses ------------------------------------------------------------------------
// A twoview.Camera, or a 3 x 3 K matrix (a PINHOLE camera of unknown size).
Camera CameraArg(const py::handle& obj, const std::string& name);
// A twoview.Pose, a 4 x 4 / 3 x 4 [R | t] matrix (cam1_from_cam0), or an object whose
// `pose` attribute is a Pose (a PoseResult, a synthetic scene, a dataset pair).
RelativePose PoseArg(const py::handle& obj, const std::string& name);
py::object PoseObject(const RelativePose& pose);

// ---- results ----------------------------------------------------------------------------------
// A small read-only result object: attributes from `fields`, a repr listing them (arrays by
// shape), pickling, `as_dict()`. `kind` is the name shown in its repr.
py::object MakeRecord(const std::string& kind, py::dict fields);

// How a key of a result's JSON record becomes a Python value. Keys without a type keep their
// JSON value (dict, list, number, str; null is None).
enum class FieldType {
  kPose,    // {"R", "t"} -> twoview.Pose
  kVector,  // [numbers] -> float64 array (n,)
  kPoints,  // [[x, y], ...] -> float64 array N x 2 (also when empty)
  kMatrix,  // [[numbers], ...] -> float64 array rows x cols
  kBools,   // [booleans] -> bool array
  kPairs,   // [[name, count], ...] -> [(name, count), ...]
};

// The Python form of a result record (experiments/io/*ToJson): its name, the keys converted
// by type, the values of optional keys a record leaves out, the attributes Python adds that
// the JSON does not hold (`extras`: large arrays, conveniences) and deprecated names of keys.
// docs/schema/`schema` describes the record and, under "x-python", the extras and aliases;
// tests/python/test_records.py holds the two together.
struct RecordKind {
  std::string name;
  std::string schema;  // "solve.json", "records.json#/$defs/MaskResult", ...
  std::map<std::string, FieldType> types;
  std::map<std::string, nlohmann::json> defaults;
  std::vector<std::string> extras;
  std::map<std::string, std::string> aliases;  // deprecated name -> key
  bool null_is_nan = false;                    // metrics: null (not finite) reads as nan

  RecordKind(std::string kind_name, std::string schema_location)
      : name(std::move(kind_name)), schema(std::move(schema_location)) {}
  RecordKind& Types(std::map<std::string, FieldType> t) { return types = std::move(t), *this; }
  RecordKind& Defaults(std::map<std::string, nlohmann::json> d) {
    return defaults = std::move(d), *this;
  }
  RecordKind& Extras(std::vector<std::string> e) { return extras = std::move(e), *this; }
  RecordKind& Aliases(std::map<std::string, std::string> a) {
    return aliases = std::move(a), *this;
  }
  RecordKind& NullIsNan() { return null_is_nan = true, *this; }
};
// Keeps `kind` for `twoview._record_kinds()`; call once per kind (a static).
const RecordKind& DeclareRecordKind(RecordKind kind);

// The fields of `record` as `kind` converts them, with `values` set over them: Python values
// for record keys (a Camera for a camera's JSON) or for the kind's extras (anything else is a
// logic error: a Python name the schema does not know).
py::dict RecordFields(const RecordKind& kind, const nlohmann::json& record,
                      const py::dict& values = py::dict());
// A twoview.Record of those fields that keeps the record (`_record()`) and the aliases.
py::object MakeRecord(const RecordKind& kind, const nlohmann::json& record,
                      py::dict values = py::dict());
py::object JsonToPython(const nlohmann::json& j);
// DeprecationWarning "<kind>.<old> is deprecated: use .<key> ...".
void WarnDeprecated(const std::string& kind, const std::string& old, const std::string& key);

// PoseResult plus the cameras it was estimated with (for F), the ground truth it was scored
// against and, for pose(), the pipeline's JSON and matches. `fields` are its record's
// (experiments/io/pose_json.h, PoseResultToJson).
struct PyPoseResult {
  PoseResult result;
  Camera camera0, camera1;
  py::object json = py::none();
  py::object matches = py::none();  // pose(): the pipeline's matches (a Record), else None
  std::optional<RelativePose> gt;
  py::dict fields;
};
py::object PoseResultObject(PoseResult result, const Camera& camera0, const Camera& camera1,
                            py::object json = py::none(), py::object matches = py::none(),
                            const std::optional<RelativePose>& gt = std::nullopt);

// x0, x1 (N x 2 each, same N) and an optional confidence (N scores; every one NaN = none) as
// the library's matches; the names are the keywords in messages.
Correspondences MatchesArg(const py::handle& x0, const py::handle& x1, const py::handle& confidence,
                           const std::string& x0_name = "x0", const std::string& x1_name = "x1",
                           const std::string& confidence_name = "match_confidence");
// N scores per match (None: empty; every one NaN: empty, i.e. no score), finite otherwise.
std::vector<double> Scores(const py::handle& obj, const std::string& name, size_t n);

// A user's flow (H x W x 2, image 0 -> 1; FlowValues) and optional confidence (H x W,
// FiniteMap; its keyword `confidence_name`) read in place when float32 and contiguous; `keep`
// holds the arrays they point into.
FlowField FlowArg(const py::handle& flow, const py::handle& confidence, const std::string& name,
                  std::vector<py::object>* keep, const std::string& confidence_name = "confidence");

// `solver` as a solver for one call when it is a Python function (not a name): fn(f0, f1) on
// the sample's bearing vectors -> candidate E's (python_solvers.cc); its sample size is
// fn.sample_size when set, else 5. The entry borrows `solver`, which must outlive it.
std::optional<EssentialSolverEntry> CallableSolver(const py::handle& solver);

// find_fundamental's and find_homography's `solver`: a Python function fn(x0n, x1n) on the
// sample's normalized points -> candidate F's or H's (sample size fn.sample_size, else 7 for
// F and 4 for H; borrowed), or the name of one registered with register_solver(...,
// model="F"|"H"). model: "F" or "H".
ModelSolverEntry ModelSolverArg(const py::handle& solver, const std::string& model);

py::dict ToDict(const std::map<std::string, double>& values);
// JSON text through Python's json module.
py::object JsonLoads(const std::string& text);
std::string JsonDumps(const py::handle& obj);

}  // namespace twoview::python
