// The pipelines on two images: twoview.pose (RunPosePipeline, what `twoview pose` runs) and
// twoview.depth (RunDepthPipeline, what `twoview depth` runs after the pose).
#include "bindings.h"
#include "experiments/io/depth_record.h"
#include "experiments/pipelines/depth_pipeline.h"
#include "experiments/pipelines/pose_pipeline.h"
#include "geometry/util/spec_params.h"
#include "learned/depth/triangulated_flow_depth.h"
#include "learned/flow/array_flow.h"
#include "options.h"

namespace twoview::python {
namespace {

bool IsPath(const py::handle& obj) {
  return py::isinstance<py::str>(obj) || py::hasattr(obj, "__fspath__");
}

// An image argument: a path (read as the CLI reads it) or an array (read in place).
void ImageInto(const py::handle& obj, const std::string& name, std::string* path, cv::Mat* mat,
               std::vector<py::object>* keep) {
  if (IsPath(obj)) {
    *path = PathArg(obj, name);
    *mat = ReadImageOrThrow(*path, name);
    return;
  }
  HeldMat held = Image8(obj, name);
  *mat = held.mat;
  *path = name;
  keep->push_back(held.owner);
}

bool Given(const py::kwargs& kwargs, const char* key) { return kwargs.contains(key); }

// flow=, backward_flow=, flow_confidence= as a matcher in place of `matcher`'s (the arrays in
// `keep`). (`confidence` is RANSAC's option.)
std::shared_ptr<FlowMatcher> FlowSource(const py::object& flow, const py::object& backward,
                                        const py::object& confidence, const py::kwargs& kwargs,
                                        std::vector<py::object>* keep) {
  if (flow.is_none()) {
    if (!backward.is_none()) ThrowValue("backward_flow: needs the forward flow (`flow`)");
    if (!confidence.is_none()) ThrowValue("flow_confidence: needs the forward flow (`flow`)");
    return nullptr;
  }
  if (Given(kwargs, "matcher"))
    ThrowValue("matcher: the matches come from `flow`; leave `matcher` out");
  const FlowField forward = FlowArg(flow, confidence, "flow", keep, "flow_confidence");
  FlowField back;
  if (!backward.is_none()) {
    const HeldMat held = FlowValues(backward, "backward_flow");
    back.flow = held.mat;
    keep->push_back(held.owner);
    if (back.flow.size() != forward.flow.size())
      ThrowValue("backward_flow: size " + std::to_string(back.flow.cols) + "x" +
                 std::to_string(back.flow.rows) + " differs from flow's (" +
                 std::to_string(forward.flow.cols) + "x" + std::to_string(forward.flow.rows) + ")");
  }
  return std::shared_ptr<FlowMatcher>(MakeArrayFlowMatcher(forward, back));
}

// matches=(x0, x1), scores= (N x 2 pixels of the input images, N scores).
std::optional<Correspondences> GivenMatches(const py::object& matches, const py::object& scores,
                                            const py::kwargs& kwargs) {
  if (matches.is_none()) {
    if (!scores.is_none()) ThrowValue("scores: needs the matches (`matches`)");
    return std::nullopt;
  }
  for (const char* key : {"matcher", "mask"})
    if (Given(kwargs, key))
      ThrowValue(std::string(key) + ": the matches come from `matches`; leave `" + key + "` out");
  if (!py::isinstance<py::sequence>(matches) || py::isinstance<py::str>(matches) ||
      py::len(matches) != 2)
    ThrowType("matches: expected a pair (x0, x1) of N x 2 pixel arrays, got " +
              std::string(py::str(py::type::of(matches))));
  const py::sequence pair = matches;
  return MatchesArg(pair[0], pair[1], scores, "matches[0]", "matches[1]", "scores");
}

py::object PoseFn(const py::object& image0, const py::object& image1, const py::object& camera0,
                  const py::object& camera1, const py::object& gt_pose, const py::object& flow,
                  const py::object& backward_flow, const py::object& confidence,
                  const py::object& matches, const py::object& scores, const py::kwargs& kwargs) {
  PosePipelineInput in;
  std::vector<py::object> keep;  // the arrays the images and flows point into
  ImageInto(image0, "image0", &in.image0_path, &in.image0, &keep);
  ImageInto(image1, "image1", &in.image1_path, &in.image1, &keep);
  in.camera0 = CameraArg(camera0, "camera0");
  in.camera1 = camera1.is_none() ? in.camera0 : CameraArg(camera1, "camera1");
  if (!gt_pose.is_none()) in.gt_cam1_from_cam0 = PoseArg(gt_pose, "gt_pose");
  if (!flow.is_none() && !matches.is_none())
    ThrowValue("matches: give a flow (`flow`) or sparse matches (`matches`), not both");
  in.flow = FlowSource(flow, backward_flow, confidence, kwargs, &keep);
  in.matches = GivenMatches(matches, scores, kwargs);
  const PosePipelineOptions o = OptionsFrom(PosePipelineOptions::Table(), kwargs, "pose");
  PosePipelineOutput out;
  {
    py::gil_scoped_release release;
    out = RunPosePipeline(in, o);
  }
  py::object saved = py::none();
  if (out.matches.matches.size() > 0 || o.baseline.empty()) {  // ours: even none is an answer
    py::dict f;
    f["x0"] = ToArray(out.matches.matches.x0);
    f["x1"] = ToArray(out.matches.matches.x1);
    f["inliers"] = ToBoolArray(out.matches.inliers);
    f["sampson_px"] = ToArray(out.matches.sampson_px);
    f["confidence"] = ToArray(out.matches.matches.confidence);
    saved = MakeRecord("PoseMatches", f);
  }
  return PoseResultObject(std::move(out.result), in.camera0, in.camera1, JsonToPython(out.json),
                          saved, in.gt_cam1_from_cam0);
}

// depth(): the depth record (DepthResultToJson, docs/schema/depth.json) with the maps beside it.
const RecordKind& DepthKind() {
  static const RecordKind& kind = DeclareRecordKind(
      RecordKind("DepthResult", "depth.json")
          .Types({{"cam1_from_cam0", FieldType::kPose}})
          .Defaults({{"detail", ""},
                     {"cam1_from_cam0", nullptr},
                     {"hypotheses", nullptr},
                     {"method", nullptr},
                     {"counts", nlohmann::json::object()},
                     {"pose_refinement", nullptr}})
          .Extras({"ok", "pose", "depth", "confidence", "hypothesis_depths", "json"}));
  return kind;
}

// depth(flow=...): the triangulate method (`method`'s parameters) on the given flow.
std::unique_ptr<DepthEstimator> TriangulateGivenFlow(const py::object& flow,
                                                     const DepthPipelineOptions& o,
                                                     std::vector<py::object>* keep) {
  const SpecParams spec = ParseSpecParams(o.method, "method");
  if (spec.name != "triangulate")
    ThrowValue("method: `flow` is the flow of method 'triangulate', got '" + o.method + "'");
  if (spec.Has("flow"))
    ThrowValue("method '" + o.method + "': the flow comes from `flow`; leave its flow= out");
  TriangulatedFlowOptions to = TriangulatedFlowOptionsOf(spec);
  to.flow = "arrays";
  const FlowField f = FlowArg(flow, py::none(), "flow", keep);
  return std::make_unique<TriangulatedFlowDepth>(
      to, std::shared_ptr<FlowMatcher>(MakeArrayFlowMatcher(f)));
}

py::object DepthFn(const py::object& image0, const py::object& image1, const py::object& camera0,
                   const py::object& camera1, const py::object& pose, const py::object& flow,
                   const py::kwargs& kwargs) {
  std::string p0, p1;
  cv::Mat m0, m1;
  std::vector<py::object> keep;
  ImageInto(image0, "image0", &p0, &m0, &keep);
  ImageInto(image1, "image1", &p1, &m1, &keep);
  Camera c0 = CameraArg(camera0, "camera0");
  Camera c1 = camera1.is_none() ? c0 : CameraArg(camera1, "camera1");
  const RelativePose p = PoseArg(pose, "pose");
  DepthPipelineOptions defaults;
  if (!flow.is_none()) defaults.method = "triangulate";  // the method that takes a flow
  const DepthPipelineOptions o =
      OptionsFrom(DepthPipelineOptions::Table(), kwargs, "depth", {}, defaults);
  std::unique_ptr<DepthEstimator> given =
      flow.is_none() ? MakeDepthEstimator(o.method) : TriangulateGivenFlow(flow, o, &keep);
  // Over the method's memory budget: both images downsampled to fit, as `twoview depth` does
  // (the depth is then of the smaller image 0; a warning says so).
  DepthBudgetFit fit;
  if (!m0.empty() && !m1.empty() && m0.size() == m1.size())
    fit = FitDepthToMemoryBudget(*given, o.num_hypotheses, &m0, &m1, &c0, &c1);
  if (fit.downsampled)
    py::module_::import("warnings")
        .attr("warn")("depth: " +
                      DepthBudgetFitMessage(fit, o.num_hypotheses, given->Name(), "max_size"));
  DepthPipelineOutput out;
  {
    py::gil_scoped_release release;
    out = RunDepthPipeline(m0, m1, c0, c1, p, o, given.get());
  }
  nlohmann::json record = DepthResultToJson(out);
  if (fit.downsampled) record["memory_downsample"] = DepthBudgetFitToJson(fit);
  py::dict d;
  d["ok"] = out.ok;
  d["pose"] = PoseObject(out.cam1_from_cam0);
  d["depth"] = ToNumpy(out.depth.depth);
  d["confidence"] = ToNumpy(out.depth.confidence);
  d["hypothesis_depths"] = ToArray(out.depth.hypotheses);
  d["json"] = JsonToPython(record);
  return MakeRecord(DepthKind(), record, d);
}

}  // namespace

void RegisterPipeline(py::module_& m) {
  DepthKind();
  m.def("pose", &PoseFn, py::arg("image0"), py::arg("image1"), py::arg("camera0"),
        py::arg("camera1") = py::none(), py::kw_only(), py::arg("gt_pose") = py::none(),
        py::arg("flow") = py::none(), py::arg("backward_flow") = py::none(),
        py::arg("flow_confidence") = py::none(), py::arg("matches") = py::none(),
        py::arg("scores") = py::none(),
        DocWithOptions(
            "pose",
            "pose(image0, image1, camera0, camera1=None, *, gt_pose=None, flow=None, "
            "backward_flow=None,\n"
            "     flow_confidence=None, matches=None, scores=None, **options) -> PoseResult\n\n"
            "The whole pose pipeline of `twoview pose`: dense matcher -> mask -> LO-RANSAC "
            "five-point ->\n"
            "refinement (or a baseline). Same inputs and seed give the CLI's pose bit for bit.\n"
            "image0, image1: uint8 BGR / gray arrays (OpenCV's layout; float in [0, 1] is "
            "converted), or\n"
            "paths. camera1 defaults to camera0. gt_pose: optional ground truth (Pose or 4 x 4) "
            "for the\n"
            "errors in result.json. result.json is the object the CLI writes.\n"
            "flow: your dense flow in place of `matcher`'s (H x W x 2 float32, image 0 -> 1 at "
            "image 0's\n"
            "working size, NaN = unknown), with optional backward_flow (image 1 -> 0, for the fb "
            "check) and\n"
            "flow_confidence (H x W): the same mask, Lucas-Kanade refinement, sparse fallback and "
            "estimator as\n"
            "matcher='file:F.flo' with those arrays in files, bit for bit. matches=(x0, x1): "
            "your sparse\n"
            "matches (N x 2 pixels of the input images) with optional scores (N, higher first) "
            "instead.",
            {"pose_pipeline"}));
  m.def(
      "depth", &DepthFn, py::arg("image0"), py::arg("image1"), py::arg("camera0"),
      py::arg("camera1") = py::none(), py::kw_only(), py::arg("pose"), py::arg("flow") = py::none(),
      DocWithOptions(
          "depth",
          "depth(image0, image1, camera0, camera1=None, *, pose, flow=None, **options) -> "
          "Record\n\n"
          "flow: your dense flow (H x W x 2 float32) for method 'triangulate' (the default "
          "with a flow),\n"
          "as method='triangulate:flow=file:F.flo' with it in a file.\n"
          "The depth path of `twoview depth` for a known pose (cam1_from_cam0; depth at unit\n"
          "baseline): optional pose polishing, d_min from triangulated matches, the depth method\n"
          "(depth_methods()). Gives the keys of `twoview depth`'s result (status, detail,\n"
          "cam1_from_cam0, hypotheses: num, d_min, d_max, ..., method, counts, pose_refinement,\n"
          "timings_ms) and depth (H x W float32, NaN = unknown), confidence, hypothesis_depths.",
          {"depth_pipeline"}));
}

}  // namespace twoview::python
