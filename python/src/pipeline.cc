// The pipelines on two images: twoview.pose (RunPosePipeline, what `twoview pose` runs) and
// twoview.depth (RunDepthPipeline, what `twoview depth` runs after the pose).
#include "bindings.h"
#include "experiments/io/depth_record.h"
#include "experiments/pipelines/depth_pipeline.h"
#include "experiments/pipelines/pose_pipeline.h"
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

py::object PoseFn(const py::object& image0, const py::object& image1, const py::object& camera0,
                  const py::object& camera1, const py::object& gt_pose, const py::kwargs& kwargs) {
  PosePipelineInput in;
  std::vector<py::object> keep;  // the arrays the images point into
  ImageInto(image0, "image0", &in.image0_path, &in.image0, &keep);
  ImageInto(image1, "image1", &in.image1_path, &in.image1, &keep);
  in.camera0 = CameraArg(camera0, "camera0");
  in.camera1 = camera1.is_none() ? in.camera0 : CameraArg(camera1, "camera1");
  if (!gt_pose.is_none()) in.gt_cam1_from_cam0 = PoseArg(gt_pose, "gt_pose");
  const PosePipelineOptions o = OptionsFrom(PosePipelineOptions::Table(), kwargs, "pose");
  PosePipelineOutput out;
  {
    py::gil_scoped_release release;
    out = RunPosePipeline(in, o);
  }
  py::object matches = py::none();
  if (out.matches.matches.size() > 0 || o.baseline.empty()) {  // ours: even none is an answer
    py::dict f;
    f["x0"] = ToArray(out.matches.matches.x0);
    f["x1"] = ToArray(out.matches.matches.x1);
    f["inliers"] = ToBoolArray(out.matches.inliers);
    f["sampson_px"] = ToArray(out.matches.sampson_px);
    f["confidence"] = ToArray(out.matches.matches.confidence);
    matches = MakeRecord("PoseMatches", f);
  }
  return PoseResultObject(std::move(out.result), in.camera0, in.camera1, JsonToPython(out.json),
                          matches, in.gt_cam1_from_cam0);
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

py::object DepthFn(const py::object& image0, const py::object& image1, const py::object& camera0,
                   const py::object& camera1, const py::object& pose, const py::kwargs& kwargs) {
  std::string p0, p1;
  cv::Mat m0, m1;
  std::vector<py::object> keep;
  ImageInto(image0, "image0", &p0, &m0, &keep);
  ImageInto(image1, "image1", &p1, &m1, &keep);
  const Camera c0 = CameraArg(camera0, "camera0");
  const Camera c1 = camera1.is_none() ? c0 : CameraArg(camera1, "camera1");
  const RelativePose p = PoseArg(pose, "pose");
  const DepthPipelineOptions o = OptionsFrom(DepthPipelineOptions::Table(), kwargs, "depth");
  DepthPipelineOutput out;
  {
    py::gil_scoped_release release;
    out = RunDepthPipeline(m0, m1, c0, c1, p, o);
  }
  const nlohmann::json record = DepthResultToJson(out);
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
        DocWithOptions(
            "pose",
            "pose(image0, image1, camera0, camera1=None, *, gt_pose=None, **options) -> "
            "PoseResult\n\n"
            "The whole pose pipeline of `twoview pose`: dense matcher -> mask -> LO-RANSAC "
            "five-point ->\n"
            "refinement (or a baseline). Same inputs and seed give the CLI's pose bit for bit.\n"
            "image0, image1: uint8 BGR / gray arrays (OpenCV's layout; float in [0, 1] is "
            "converted), or\n"
            "paths. camera1 defaults to camera0. gt_pose: optional ground truth (Pose or 4 x 4) "
            "for the\n"
            "errors in result.json. result.json is the object the CLI writes.",
            {"pose_pipeline"}));
  m.def(
      "depth", &DepthFn, py::arg("image0"), py::arg("image1"), py::arg("camera0"),
      py::arg("camera1") = py::none(), py::kw_only(), py::arg("pose"),
      DocWithOptions(
          "depth",
          "depth(image0, image1, camera0, camera1=None, *, pose, **options) -> Record\n\n"
          "The depth path of `twoview depth` for a known pose (cam1_from_cam0; depth at unit\n"
          "baseline): optional pose polishing, d_min from triangulated matches, the depth method\n"
          "(depth_methods()). Gives the keys of `twoview depth`'s result (status, detail,\n"
          "cam1_from_cam0, hypotheses: num, d_min, d_max, ..., method, counts, pose_refinement,\n"
          "timings_ms) and depth (H x W float32, NaN = unknown), confidence, hypothesis_depths.",
          {"depth_pipeline"}));
}

}  // namespace twoview::python
