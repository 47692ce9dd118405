// twoview depth: dense depth of image 0 at unit baseline (scale-invariant plane sweep, the
// triangulated-flow baseline, a TorchScript model or a file), from a pose file or a pose
// estimated first as `twoview pose` does. Writes the folder described in depth_outputs.h.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <tuple>

#include <opencv2/imgproc.hpp>

#include "experiments/cli/camera_args.h"
#include "experiments/cli/cli_messages.h"
#include "experiments/cli/command.h"
#include "experiments/cli/common.h"
#include "experiments/cli/option_flags.h"
#include "experiments/cli/progress.h"
#include "experiments/io/command_json.h"
#include "experiments/io/depth_record.h"
#include "experiments/io/output_dir.h"
#include "experiments/io/pose_json.h"
#include "experiments/pipelines/depth_outputs.h"
#include "experiments/pipelines/depth_pipeline.h"
#include "experiments/pipelines/pair_geometry.h"
#include "experiments/pipelines/pose_pipeline.h"
#include "geometry/structure/plane_sweep_geometry.h"
#include "geometry/util/timer.h"
#include "learned/depth/depth_estimator.h"
#include "learned/flow/flow_matcher.h"
#include "learned/image/undistort.h"
#include "learned/matching/min_image_size.h"

namespace twoview::cli {
namespace {

struct DepthArgs {
  std::string image0, image1, pose, output_dir, output;
  CameraArgs cameras;
  Progress progress;
  float min_confidence = 0;
  std::unique_ptr<OptionFlags<DepthPipelineOptions>> depth_flags;
  std::unique_ptr<OptionFlags<PosePipelineOptions>> pose_flags;
  DepthPipelineOptions depth;  // method, hypotheses, d_min, refine_pose (matcher: pipeline's)
  PosePipelineOptions pipeline;
  const CLI::App* app = nullptr;  // for the flags of the library's messages (cli_messages.h)
};

nlohmann::json CameraJson(const Camera& c) { return {c.fx, c.fy, c.cx, c.cy}; }

// A camera given without a size (fx,fy,cx,cy) takes its image's; undistortion needs it.
Camera SizedLike(Camera c, const cv::Mat& image) {
  if (c.width == 0 || c.height == 0) c.width = image.cols, c.height = image.rows;
  return c;
}

// The pose of --pose (a pose JSON), or nothing when the pose is to be estimated.
std::optional<nlohmann::json> ReadGivenPose(const DepthArgs& a, RelativePose* pose) {
  if (a.pose.empty()) return std::nullopt;
  nlohmann::json pose_file = ReadJsonFile(a.pose);
  if (!pose_file.is_object() || !pose_file.contains("cam1_from_cam0"))
    throw std::invalid_argument("--pose " + a.pose + ": no \"cam1_from_cam0\" object");
  if (pose_file.contains("status") && pose_file["status"] == "failed")
    throw std::invalid_argument("--pose " + a.pose +
                                ": the pose estimate failed (status \"failed\")");
  *pose = PoseFromJson(pose_file["cam1_from_cam0"], "--pose " + a.pose);
  if (!(pose->t.norm() > 0)) throw std::invalid_argument("--pose " + a.pose + ": zero translation");
  return pose_file;
}

// The images the depth path works on and their cameras.
struct DepthPair {
  cv::Mat image0, image1;
  Camera cam0, cam1;              // of image0, image1 (undistorted, image 1 at image 0's size)
  Camera input_cam0, input_cam1;  // as given
  bool undistorted = false;
};

DepthPair PrepareDepthPair(const DepthArgs& a, Camera input_cam0, Camera input_cam1) {
  // The depth path works on undistorted images (PINHOLE cameras of the same K and size); the
  // outputs are those of the undistorted image 0.
  const cv::Mat raw0 = ReadImageOrThrow(a.image0, "--image0"),
                raw1 = ReadImageOrThrow(a.image1, "--image1");
  CheckImagePair(raw0, raw1, input_cam0, input_cam1, {"image0 " + a.image0, "image1 " + a.image1},
                 a.depth.matcher);
  input_cam0 = SizedLike(input_cam0, raw0);
  input_cam1 = SizedLike(input_cam1, raw1);
  if (input_cam0.HasDistortion() || input_cam1.HasDistortion())
    a.progress("undistorting both images");
  cv::Mat image0 = UndistortImage(raw0, input_cam0);
  cv::Mat image1 = UndistortImage(raw1, input_cam1);
  Camera cam0 = input_cam0.Undistorted(), cam1 = input_cam1.Undistorted();
  // Image 1 of another size: resized to image 0's, its camera scaled per axis (exact).
  if (image0.size() != image1.size()) {
    const double sx = double(image0.cols) / image1.cols, sy = double(image0.rows) / image1.rows;
    a.progress("resizing image 1 to " + std::to_string(image0.cols) + "x" +
               std::to_string(image0.rows));
    cv::Mat resized;
    cv::resize(image1, resized, image0.size(), 0, 0,
               sx < 1 && sy < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
    image1 = resized;
    cam1 = ScaledPerAxis(cam1, sx, sy);
    cam1.width = image0.cols, cam1.height = image0.rows;
  }
  DepthPair p;
  p.undistorted = input_cam0.HasDistortion() || input_cam1.HasDistortion();
  p.image0 = image0, p.image1 = image1;
  p.cam0 = cam0, p.cam1 = cam1;
  p.input_cam0 = input_cam0, p.input_cam1 = input_cam1;
  return p;
}

void WriteDepthFolder(const DepthArgs& a, const DepthPair& pair, const RelativePose& pose,
                      const DepthPipelineOutput& d, const nlohmann::json& result) {
  DepthOutputs o;
  o.image0 = pair.image0;
  o.camera0 = pair.cam0, o.camera1 = pair.cam1;
  o.cam1_from_cam0 = pose;
  o.depth = d.depth;
  o.image0_name = std::filesystem::path(a.image0).filename().string();
  o.image1_name = std::filesystem::path(a.image1).filename().string();
  if (o.image1_name == o.image0_name) o.image1_name = "1_" + o.image1_name;
  o.min_confidence = a.min_confidence;
  o.result = result;
  a.progress("writing " + a.output_dir);
  WriteDepthOutputs(a.output_dir, o);
}

// The pose estimated on the depth path's images (no --pose); false when the estimate is not
// usable (the reason printed, exit 3).
bool EstimatePoseForDepth(const DepthArgs& a, const cv::Mat& image0, const cv::Mat& image1,
                          const Camera& cam0, const Camera& cam1, RelativePose* pose,
                          nlohmann::json* result, std::map<std::string, double>* timings) {
  Stopwatch t0;
  PosePipelineInput in;
  in.image0_path = a.image0, in.image1_path = a.image1;
  in.image0 = image0, in.image1 = image1;
  in.camera0 = cam0, in.camera1 = cam1;
  a.progress("estimating the pose");
  in.progress = a.progress.Callback();
  PosePipelineOptions pipeline = a.pipeline;
  pipeline.max_size = 0;  // the images are downsampled already
  const PosePipelineOutput p = RunPosePipeline(in, pipeline);
  (*timings)["pose"] = t0.ElapsedMs();
  (*result)["pose_estimate"] = p.json;
  if (p.result.status != PoseStatus::kOk) {
    std::cerr << "twoview: depth: pose estimation " << ToString(p.result.status)
              << (p.result.detail.empty() ? "" : ": " + p.result.detail) << "; no depth written\n";
    return false;
  }
  *pose = p.result.cam1_from_cam0;
  (*result)["pose_source"] = "estimated";
  return true;
}

int RunDepth(DepthArgs& a) {
  Stopwatch t_start;
  // Validate everything before any work, so bad input writes nothing.
  // The flow for --refine-pose and the d_min fallback: the pose matcher when it is dense.
  a.depth_flags->Apply(&a.depth);
  a.pose_flags->Apply(&a.pipeline);
  if (IsFlowMatcherSpec(a.pipeline.matcher)) a.depth.matcher = a.pipeline.matcher;
  if (a.depth_flags->Given("min_depth") && !(a.depth.min_depth > 0))
    throw std::invalid_argument("--min-depth: must be positive, got " +
                                std::to_string(a.depth.min_depth));
  a.depth.Validate();
  auto estimator = MakeDepthEstimator(a.depth.method);
  Camera input_cam0, input_cam1;
  std::tie(input_cam0, input_cam1) = ResolveCameras(a.cameras);
  RelativePose pose;
  const std::optional<nlohmann::json> pose_file = ReadGivenPose(a, &pose);
  DepthPair pair = PrepareDepthPair(a, input_cam0, input_cam1);
  cv::Mat& image0 = pair.image0;
  cv::Mat& image1 = pair.image1;
  Camera &cam0 = pair.cam0, &cam1 = pair.cam1;
  CheckOutputDir(a.output_dir, "--output-dir");  // experiments/io/output_dir.h, before any work

  double scale = DownsampleToMaxSize(a.pipeline.max_size, &image0, &image1, &cam0, &cam1);
  // Over the method's memory budget (the plane sweep's volumes): downsampled to fit, said on
  // stderr and in the JSON, rather than refused.
  const DepthBudgetFit fit =
      FitDepthToMemoryBudget(*estimator, a.depth.num_hypotheses, &image0, &image1, &cam0, &cam1);
  nlohmann::json result;
  if (fit.downsampled) {
    scale *= fit.scale;
    std::cerr << "twoview: depth: "
              << DepthBudgetFitMessage(fit, a.depth.num_hypotheses, estimator->Name(), "--max-size")
              << "\n";
    result["memory_downsample"] = DepthBudgetFitToJson(fit);
  }
  CheckImageSizeForMatcher(
      image0.size(), "--image0 " + a.image0, a.depth.matcher,
      scale != 1.0 ? (fit.downsampled ? "after downsampling to the memory budget"
                                      : "after --max-size " + std::to_string(a.pipeline.max_size))
                   : "");

  std::map<std::string, double> timings;
  if (pose_file) {
    result["pose_source"] = a.pose;
  } else if (!EstimatePoseForDepth(a, image0, image1, cam0, cam1, &pose, &result, &timings)) {
    return 3;
  }
  a.progress("depth of image 0 (" + std::to_string(image0.cols) + "x" +
             std::to_string(image0.rows) + ") by " + a.depth.method);
  const DepthPipelineOutput d =
      RunDepthPipeline(image0, image1, cam0, cam1, pose, a.depth, estimator.get());
  for (const auto& [k, v] : d.timings_ms) timings[k] = v;
  if (!d.ok) {
    std::cerr << "twoview: depth: " << KeysToFlags(d.detail, *a.app) << "; no depth written\n";
    return 3;
  }
  pose = d.cam1_from_cam0;

  // status, cam1_from_cam0, hypotheses, method, counts, pose_refinement; timings_ms below
  result.update(DepthResultToJson(d));
  result["images"] = {{"image0", a.image0},
                      {"image1", a.image1},
                      {"width", image0.cols},
                      {"height", image0.rows},
                      {"scale", scale}};
  result["intrinsics"] = {{"camera0", CameraJson(cam0)}, {"camera1", CameraJson(cam1)}};
  result["cameras"] = {{"camera0", CameraToJson(cam0)}, {"camera1", CameraToJson(cam1)}};
  result["input_cameras"] = {{"camera0", CameraToJson(pair.input_cam0)},
                             {"camera1", CameraToJson(pair.input_cam1)}};
  result["undistorted"] = pair.undistorted;
  result["outputs_for"] =
      pair.undistorted ? "undistorted image 0 (camera PINHOLE, cameras.camera0)" : "image 0";
  result["output_dir"] = a.output_dir;
  const auto [near, far] = DepthPreviewRange(d.depth.depth);
  result["depth_preview"] = {{"file", "depth.png"},
                             {"unit", "baselines (|t| = 1)"},
                             {"near", near},
                             {"far", far},
                             {"range", "2nd..98th percentile, colours linear in inverse depth"}};
  StampCommandJson("depth", &result);
  result["units"] = "depth at unit baseline (|t| = 1)";
  timings["total"] = t_start.ElapsedMs();
  result["timings_ms"] = timings;

  WriteDepthFolder(a, pair, pose, d, result);
  a.progress("done");
  WriteCommandJson("depth", a.output, result);
  return 0;
}

std::function<int()> SetupDepth(CLI::App& app) {
  auto a = std::make_shared<DepthArgs>();
  a->app = &app;
  app.footer(DepthMethodsHelp() + MatchersHelp() + MasksHelp() + SolversHelp());
  app.add_option("--image0", a->image0, "reference image (its depth is computed)")->required();
  app.add_option("--image1", a->image1,
                 "second image (any size: resized to image 0's, its camera following)")
      ->required();
  AddCameraOptions(app, &a->cameras);
  a->progress.AddFlag(app);
  app.add_option("--pose", a->pose,
                 "result JSON of `twoview pose` (cam1_from_cam0); estimated when absent");
  app.add_option("--min-confidence", a->min_confidence,
                 "leave less confident pixels out of cloud.ply and the COLMAP model")
      ->capture_default_str();
  app.add_option("--output-dir", a->output_dir, "output folder (replaced atomically)")->required();
  app.add_option("--output", a->output,
                 "result JSON (stdout when absent; result.json in --output-dir too)");
  a->depth_flags = std::make_unique<OptionFlags<DepthPipelineOptions>>(
      app, DepthPipelineOptions::Table(), "Depth");
  a->pose_flags = std::make_unique<OptionFlags<PosePipelineOptions>>(
      app, PosePipelineOptions::Table(),
      "Pose estimation (without --pose; --matcher also serves --refine-pose)",
      std::set<std::string>{"baseline"});
  // --max-size sizes the depth too (the images are downsampled once, before the pose): listed
  // with the depth flags.
  if (CLI::Option* max_size = app.get_option_no_throw("--max-size")) max_size->group("Depth");
  return [a]() { return RunDepth(*a); };
}

TWOVIEW_REGISTER(
    Commands(),
    (CommandEntry{"depth",
                  "dense depth of image 0 at unit baseline (plane sweep, triangulated flow, ...)",
                  SetupDepth}))

}  // namespace
}  // namespace twoview::cli
