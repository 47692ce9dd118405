// Depth: any DepthEstimators() spec (plane sweep, triangulated flow, files, TorchScript) for a
// known pose, depth triangulated from a user's flow array, d_min from sparse matches, and
// the depth and disparity file formats (learned/depth/depth_file_io.h).
#include "bindings.h"
#include "experiments/io/estimate_records.h"
#include "experiments/pipelines/depth_pipeline.h"
#include "extra_tables.h"
#include "geometry/core/camera_io.h"
#include "learned/depth/depth_estimator.h"
#include "learned/depth/depth_file_io.h"
#include "learned/depth/triangulated_flow_depth.h"
#include "options.h"

namespace twoview::python {

namespace {

// The keys of the depth result's "hypotheses" for the same numbers.
const RecordKind& MinDepthKind() {
  static const RecordKind& kind =
      DeclareRecordKind(RecordKind("MinDepth", "records.json#/$defs/MinDepth")
                            .Aliases({{"num_points", "triangulated_points"},
                                      {"num_near_outliers", "near_outliers"},
                                      {"median_depth", "median_sparse_depth"}}));
  return kind;
}

py::object DepthRecord(const DepthMap& d, const std::string& name, const std::string& parameters) {
  py::dict r;
  r["depth"] = ToNumpy(d.depth);
  r["confidence"] = ToNumpy(d.confidence);
  r["hypotheses"] = ToArray(d.hypotheses);
  r["timings_ms"] = ToDict(d.timings_ms);
  r["counts"] = ToDict(d.counts);
  r["name"] = name;
  r["parameters"] = parameters;
  r["unusable"] = d.unusable;  // non-empty: the method cannot work on this geometry (why)
  return MakeRecord("DepthMap", r);
}

py::object EstimateDepthFn(const py::object& image0, const py::object& image1,
                           const py::object& camera0, const py::object& camera1,
                           const py::object& pose, const std::string& method, double min_depth,
                           int num_hypotheses, const py::kwargs& params) {
  const HeldMat a = Image8(image0, "image0"), b = Image8(image1, "image1");
  DepthInput in;
  in.image0 = a.mat;
  in.image1 = b.mat;
  in.camera0 = CameraArg(camera0, "camera0");
  in.camera1 = camera1.is_none() ? in.camera0 : CameraArg(camera1, "camera1");
  in.cam1_from_cam0 = PoseArg(pose, "pose");
  in.min_depth = min_depth;
  in.num_hypotheses = num_hypotheses;
  const std::unique_ptr<DepthEstimator> est =
      MakeDepthEstimator(SpecWithParams(method, params, "method"));
  if (est->UsesHypotheses()) {
    if (!(min_depth > 0))
      ThrowValue("min_depth: must be positive for '" + method +
                 "' (d_min at unit baseline; see min_depth_from_matches), got " +
                 ShortestNumber(min_depth));
    if (num_hypotheses < 2)
      ThrowValue("num_hypotheses: must be at least 2, got " + std::to_string(num_hypotheses));
  }
  in.Validate(est->UsesHypotheses());
  DepthMap d;
  {
    py::gil_scoped_release release;
    d = est->Estimate(in);
  }
  return DepthRecord(d, est->Name(), est->Parameters());
}

py::object TriangulateFlowFn(const py::object& flow, const py::object& camera0,
                             const py::object& camera1, const py::object& pose,
                             const py::kwargs& kwargs) {
  std::vector<py::object> keep;
  const FlowField f = FlowArg(flow, py::none(), "flow", &keep);
  const Camera c0 = CameraArg(camera0, "camera0");
  const Camera c1 = camera1.is_none() ? c0 : CameraArg(camera1, "camera1");
  const RelativePose p = PoseArg(pose, "pose");
  if (!(p.t.norm() > 0)) ThrowValue("pose: the translation is zero");
  const TriangulatedFlowOptions o =
      OptionsFrom(TriangulatedFlowOptions::Table(), kwargs, "triangulate_flow");
  DepthMap d;
  {
    py::gil_scoped_release release;
    d = TriangulateFlow(f.flow, c0, c1, p, o);
  }
  return DepthRecord(d, "triangulate", "");
}

py::object MinDepthFn(const py::object& x0, const py::object& x1, const py::object& camera0,
                      const py::object& camera1, const py::object& pose, const py::kwargs& kwargs) {
  const Correspondences m = MatchesArg(x0, x1, py::none());
  const Camera c0 = CameraArg(camera0, "camera0"), c1 = CameraArg(camera1, "camera1");
  const RelativePose p = PoseArg(pose, "pose");
  const MinDepthOptions o = OptionsFrom(MinDepthOptions::Table(), kwargs, "min_depth_from_matches");
  return MakeRecord(MinDepthKind(), MinDepthToJson(MinDepthFromMatches(c0, c1, p, m, o)));
}

}  // namespace

void RegisterDepth(py::module_& m) {
  m.def(
      "depth_methods",
      [] {
        py::list out;
        for (const DepthEstimatorEntry& e : DepthEstimators().entries()) {
          py::dict d;
          d["name"] = e.name;
          d["help"] = e.help;
          d["takes_path"] = e.takes_path;
          out.append(MakeRecord("DepthMethod", d));
        }
        return out;
      },
      "The registered depth methods (DepthEstimators()): name, help, takes_path.");
  MinDepthKind();
  // The depth pipeline's method, d_min and hypotheses are the defaults (DepthPipelineOptions).
  const auto& table = DepthPipelineOptions::Table();
  const py::object method = OptionDefault(table, "method"),
                   min_depth = OptionDefault(table, "min_depth"),
                   num_hypotheses = OptionDefault(table, "num_hypotheses");
  static const std::string estimate_doc =
      "estimate_depth(image0, image1, camera0, camera1=None, *, pose, method=" +
      std::string(py::repr(method)) + ", min_depth=" + std::string(py::repr(min_depth)) +
      ",\n"
      "               num_hypotheses=" +
      std::string(py::repr(num_hypotheses)) +
      ", **params) -> Record(depth, confidence, hypotheses, ...)\n\n"
      "Depth of image 0 at unit baseline (|t| normalized) with any depth_methods() spec; params "
      "are the\n"
      "method's own (plane-sweep: cost='census', ...). Sweeping methods need min_depth > 0 "
      "(d_min at\n"
      "unit baseline, e.g. from min_depth_from_matches). depth is H x W float32, NaN = unknown.\n"
      "unusable is non-empty (the reason; depth all NaN) when the method cannot work on the "
      "pair's\n"
      "geometry, e.g. opencv-sgbm with an epipole inside the image.";
  m.def("estimate_depth", &EstimateDepthFn, py::arg("image0"), py::arg("image1"),
        py::arg("camera0"), py::arg("camera1") = py::none(), py::kw_only(), py::arg("pose"),
        py::arg("method") = method, py::arg("min_depth") = min_depth,
        py::arg("num_hypotheses") = num_hypotheses, estimate_doc.c_str());
  m.def(
      "triangulate_flow", &TriangulateFlowFn, py::arg("flow"), py::arg("camera0"),
      py::arg("camera1") = py::none(), py::kw_only(), py::arg("pose"),
      DocWithOptions(
          "triangulate_flow",
          "triangulate_flow(flow, camera0, camera1=None, *, pose, **options) -> Record(depth, "
          "confidence)\n\n"
          "Depth of image 0 (unit baseline) from a given dense flow H x W x 2 (e.g. a network's),\n"
          "every pixel triangulated with `pose` (midpoint).",
          {"triangulated_flow"}));
  m.def(
      "min_depth_from_matches", &MinDepthFn, py::arg("x0"), py::arg("x1"), py::arg("camera0"),
      py::arg("camera1"), py::arg("pose"),
      DocWithOptions("min_depth_from_matches",
                     "min_depth_from_matches(x0, x1, camera0, camera1, pose, **options) -> "
                     "Record(d_min, ...)\n\n"
                     "d_min of the plane sweep at unit baseline from triangulated sparse matches.",
                     {"min_depth"}));
  m.def(
      "read_depth",
      [](const py::object& path, double png_scale) {
        return ToNumpy(ReadDepthFile(PathArg(path, "path"), png_scale));
      },
      py::arg("path"), py::arg("png_scale") = 1000.0,
      "A depth file (.pfm, .npy, 16-bit .png divided by png_scale) as H x W float32, NaN = "
      "unknown.");
  m.def(
      "write_depth",
      [](const py::object& path, const py::object& depth, double png_scale) {
        const std::string p = PathArg(path, "path");
        const HeldMat d = FloatMap(depth, "depth", 1);
        const std::string ext = p.size() >= 4 ? p.substr(p.size() - 4) : "";
        if (ext == ".pfm")
          WritePfm(p, d.mat);
        else if (ext == ".npy")
          WriteNpy(p, d.mat);
        else if (ext == ".png")
          WriteScaledPng(p, d.mat, png_scale);
        else
          ThrowValue("path: " + p + ": unknown depth format (.pfm, .npy or .png)");
      },
      py::arg("path"), py::arg("depth"), py::arg("png_scale") = 1000.0,
      "Writes an H x W depth map (.pfm, .npy, or 16-bit .png times png_scale).");
  m.def(
      "read_ground_truth_depth",
      [](const py::object& path, const std::string& format, double disparity_scale,
         double focal_baseline) {
        return ToNumpy(ReadGroundTruthDepth(PathArg(path, "path"), DepthGtFormatFromString(format),
                                            disparity_scale, focal_baseline));
      },
      py::arg("path"), py::arg("format"), py::arg("disparity_scale") = 1.0,
      py::arg("focal_baseline") = 1.0,
      "Ground-truth depth: format 'pfm' | 'npy' | 'tum-png' | 'middlebury-disparity' | "
      "'kitti-png'.");
}

}  // namespace twoview::python
