// twoview depth: dense depth of image 0 at unit baseline (scale-invariant plane sweep, the
// triangulated-flow baseline, a TorchScript model or a file), from a pose file or a pose
// estimated first as `twoview pose` does. Writes the folder described in depth_outputs.h.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>

#include <opencv2/imgproc.hpp>

#include "experiments/cli/command.h"
#include "experiments/cli/common.h"
#include "experiments/depth_outputs.h"
#include "experiments/pose_json.h"
#include "experiments/pose_pipeline.h"
#include "geometry/plane_sweep_geometry.h"
#include "geometry/polish_pose.h"
#include "learned/compute_matches.h"
#include "learned/depth_estimator.h"
#include "learned/flow_matcher.h"
#include "learned/sparse_matcher.h"

namespace twoview::cli {
namespace {

using Clock = std::chrono::steady_clock;
double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct DepthArgs {
  std::string image0, image1, intrinsics, intrinsics1, pose, method = "plane-sweep", output_dir;
  int num_hypotheses = 64;
  double min_depth = 0;  // 0 = from triangulated sparse matches
  bool min_depth_given = false;
  int max_size = 0;
  float min_confidence = 0;
  std::string refine_pose = "none";  // none | rotation | full
  PosePipelineOptions pipeline;
  EstimatorFlags estimator;
};

// Matches for d_min: SIFT, and a grid of DIS flow matches when SIFT finds too few.
MinDepthResult ChooseMinDepth(const cv::Mat& image0, const cv::Mat& image1, const Camera& cam0,
                              const Camera& cam1, const RelativePose& pose, std::string* source) {
  Correspondences sift = MakeSparseMatcher("sift")->Match(image0, image1);
  MinDepthResult r = MinDepthFromMatches(cam0, cam1, pose, sift);
  *source = "sift";
  if (r.d_min > 0) return r;
  const FlowField flow = MakeFlowMatcher("dis")->Compute(image0, image1);
  Correspondences grid;
  for (int y = 4; y < flow.flow.rows; y += 8)
    for (int x = 4; x < flow.flow.cols; x += 8) {
      const cv::Vec2f f = flow.flow.at<cv::Vec2f>(y, x);
      if (!std::isfinite(f[0]) || !std::isfinite(f[1])) continue;
      grid.x0.emplace_back(x, y);
      grid.x1.emplace_back(x + f[0], y + f[1]);
    }
  *source = "dis-grid";
  return MinDepthFromMatches(cam0, cam1, pose, grid);
}

nlohmann::json CameraJson(const Camera& c) { return {c.fx, c.fy, c.cx, c.cy}; }

int RunDepth(DepthArgs& a) {
  const auto t_start = Clock::now();
  // Validate everything before any work, so bad input writes nothing.
  if (a.num_hypotheses < 2)
    throw std::invalid_argument("--num-hypotheses: must be at least 2, got " + std::to_string(a.num_hypotheses));
  if (a.min_depth < 0 || !std::isfinite(a.min_depth) || (a.min_depth == 0 && a.min_depth_given))
    throw std::invalid_argument("--min-depth: must be positive, got " + std::to_string(a.min_depth));
  if (a.refine_pose != "none" && a.refine_pose != "rotation" && a.refine_pose != "full")
    throw std::invalid_argument("--refine-pose: must be none, rotation or full, got '" + a.refine_pose + "'");
  auto estimator = MakeDepthEstimator(a.method);
  Camera cam0 = Camera::FromString(a.intrinsics, "--intrinsics");
  Camera cam1 = a.intrinsics1.empty() ? cam0 : Camera::FromString(a.intrinsics1, "--intrinsics1");
  cam0.Validate("--intrinsics");
  cam1.Validate("--intrinsics1");
  std::optional<nlohmann::json> pose_file;
  RelativePose pose;
  if (!a.pose.empty()) {
    pose_file = ReadJsonFile(a.pose);
    if (!pose_file->is_object() || !pose_file->contains("cam1_from_cam0"))
      throw std::invalid_argument("--pose " + a.pose + ": no \"cam1_from_cam0\" object");
    if (pose_file->contains("status") && (*pose_file)["status"] == "failed")
      throw std::invalid_argument("--pose " + a.pose + ": the pose estimate failed (status \"failed\")");
    pose = PoseFromJson((*pose_file)["cam1_from_cam0"], "--pose " + a.pose);
    if (!(pose.t.norm() > 0)) throw std::invalid_argument("--pose " + a.pose + ": zero translation");
  }
  cv::Mat image0 = ReadImageOrThrow(a.image0, "--image0");
  cv::Mat image1 = ReadImageOrThrow(a.image1, "--image1");
  if (image0.size() != image1.size())
    throw std::invalid_argument("--image1 " + a.image1 + ": size " + std::to_string(image1.cols) + "x" +
                                std::to_string(image1.rows) + " differs from --image0 (" +
                                std::to_string(image0.cols) + "x" + std::to_string(image0.rows) + ")");
  if (a.max_size < 0) throw std::invalid_argument("--max-size: must be positive");
  const std::filesystem::path out_parent =
      std::filesystem::absolute(std::filesystem::path(a.output_dir)).lexically_normal().parent_path();
  if (!std::filesystem::is_directory(out_parent))
    throw std::invalid_argument("--output-dir " + a.output_dir + ": parent folder does not exist");

  double scale = 1.0;
  const int original_width = image0.cols;
  const int longer = std::max(image0.cols, image0.rows);
  if (a.max_size > 0 && longer > a.max_size) {
    const double s = static_cast<double>(a.max_size) / longer;
    const cv::Size size(static_cast<int>(std::lround(image0.cols * s)), static_cast<int>(std::lround(image0.rows * s)));
    cv::resize(image0, image0, size, 0, 0, cv::INTER_AREA);
    cv::resize(image1, image1, size, 0, 0, cv::INTER_AREA);
    scale = static_cast<double>(size.width) / original_width;
    cam0 = cam0.Scaled(scale);
    cam1 = cam1.Scaled(scale);
  }
  cam0.width = cam1.width = image0.cols;
  cam0.height = cam1.height = image0.rows;

  nlohmann::json result;
  std::map<std::string, double> timings;
  auto t0 = Clock::now();
  if (pose_file) {
    result["pose_source"] = a.pose;
  } else {
    PosePipelineInput in;
    in.image0_path = a.image0, in.image1_path = a.image1;
    in.image0 = image0, in.image1 = image1;
    in.camera0 = cam0, in.camera1 = cam1;
    a.pipeline.estimator = ResolveEstimatorFlags(a.estimator);
    a.pipeline.max_size = 0;
    const PosePipelineOutput p = RunPosePipeline(in, a.pipeline);
    timings["pose"] = MsSince(t0);
    result["pose_estimate"] = p.json;
    if (p.result.status != PoseStatus::kOk) {
      std::cerr << "twoview: depth: pose estimation " << ToString(p.result.status)
                << (p.result.detail.empty() ? "" : ": " + p.result.detail) << "; no depth written\n";
      return 3;
    }
    pose = p.result.cam1_from_cam0;
    result["pose_source"] = "estimated";
  }
  if (a.refine_pose != "none") {
    // Polish the pose on dense matches (grid of the flow, forward-backward checked): a pose
    // from another source can be off the images' epipolar geometry by pixels at short baselines.
    t0 = Clock::now();
    const MatchingOutput mo = ComputeMatches(image0, image1, a.pipeline.matcher, "grid+fb", 0);
    PolishOptions po;
    po.refine_translation = a.refine_pose == "full";
    const PolishResult pr = PolishPose(cam0, cam1, mo.matches, pose, po);
    timings["refine_pose"] = MsSince(t0);
    result["pose_refinement"] = {{"mode", a.refine_pose}, {"ok", pr.ok}, {"matches", pr.num_matches},
                                 {"median_sampson_before_px", pr.median_sampson_before_px},
                                 {"median_sampson_after_px", pr.median_sampson_after_px},
                                 {"rotation_change_deg", pr.rotation_change_deg},
                                 {"translation_change_deg", pr.translation_change_deg},
                                 {"cam1_from_cam0_given", PoseToJson(pose)}};
    if (!pr.ok) {
      std::cerr << "twoview: depth: " << pr.detail << "; no depth written\n";
      return 3;
    }
    pose = pr.cam1_from_cam0;
  }
  pose = NormalizedPose(pose);

  DepthInput in;
  in.image0 = image0, in.image1 = image1;
  in.camera0 = cam0, in.camera1 = cam1;
  in.cam1_from_cam0 = pose;
  in.num_hypotheses = a.num_hypotheses;
  nlohmann::json hyp = {{"num", a.num_hypotheses}};
  if (a.min_depth > 0) {
    in.min_depth = a.min_depth;
    hyp["d_min_source"] = "--min-depth";
  } else if (estimator->UsesHypotheses()) {
    t0 = Clock::now();
    std::string source;
    const MinDepthResult r = ChooseMinDepth(image0, image1, cam0, cam1, pose, &source);
    timings["min_depth"] = MsSince(t0);
    if (!(r.d_min > 0)) {
      std::cerr << "twoview: depth: too few triangulated matches to choose d_min (" << r.num_points
                << "); give --min-depth\n";
      return 3;
    }
    in.min_depth = r.d_min;
    hyp["d_min_source"] = source;
    hyp["triangulated_points"] = r.num_points;
    hyp["median_sparse_depth"] = r.median_depth;
  }
  if (in.min_depth > 0) {
    hyp["d_min"] = in.min_depth;
    hyp["d_max"] = in.min_depth * in.num_hypotheses;
  }
  t0 = Clock::now();
  DepthMap depth = estimator->Estimate(in);
  timings["depth"] = MsSince(t0);
  for (const auto& [k, v] : depth.timings_ms) timings["depth_" + k] = v;

  result["status"] = "ok";
  result["method"] = {{"spec", a.method}, {"name", estimator->Name()}, {"parameters", estimator->Parameters()}};
  result["cam1_from_cam0"] = PoseToJson(pose);
  result["hypotheses"] = hyp;
  result["images"] = {{"image0", a.image0}, {"image1", a.image1}, {"width", image0.cols},
                      {"height", image0.rows}, {"scale", scale}};
  result["intrinsics"] = {{"camera0", CameraJson(cam0)}, {"camera1", CameraJson(cam1)}};
  result["units"] = "depth at unit baseline (|t| = 1)";
  result["counts"] = depth.counts;
  timings["total"] = MsSince(t_start);
  result["timings_ms"] = timings;

  DepthOutputs o;
  o.image0 = image0;
  o.camera0 = cam0, o.camera1 = cam1;
  o.cam1_from_cam0 = pose;
  o.depth = std::move(depth);
  o.image0_name = std::filesystem::path(a.image0).filename().string();
  o.image1_name = std::filesystem::path(a.image1).filename().string();
  if (o.image1_name == o.image0_name) o.image1_name = "1_" + o.image1_name;
  o.min_confidence = a.min_confidence;
  o.result = result;
  WriteDepthOutputs(a.output_dir, o);
  return 0;
}

std::function<int()> SetupDepth(CLI::App& app) {
  auto a = std::make_shared<DepthArgs>();
  app.add_option("--image0", a->image0, "reference image (its depth is computed)")->required();
  app.add_option("--image1", a->image1, "second image (same size)")->required();
  app.add_option("--intrinsics", a->intrinsics, "fx,fy,cx,cy of image 0 (and of image 1 unless --intrinsics1)")->required();
  app.add_option("--intrinsics1", a->intrinsics1, "fx,fy,cx,cy of image 1");
  app.add_option("--pose", a->pose, "result JSON of `twoview pose` (cam1_from_cam0); estimated when absent");
  app.add_option("--method", a->method,
                 "plane-sweep[:key=value,...] | triangulate[:flow=SPEC] | torchscript:PATH | file:PATH[,scale=S]")
      ->capture_default_str();
  app.add_option("--num-hypotheses", a->num_hypotheses, "L, planes d_l = L * d_min / l")->capture_default_str();
  app.add_option("--min-depth", a->min_depth, "d_min at unit baseline (default: from triangulated SIFT matches)");
  app.add_option("--max-size", a->max_size, "downsample so the longer side is at most PX (intrinsics follow)");
  app.add_option("--min-confidence", a->min_confidence, "leave less confident pixels out of cloud.ply and the COLMAP model")
      ->capture_default_str();
  app.add_option("--refine-pose", a->refine_pose,
                 "polish the pose on dense flow matches before the depth: none | rotation (t direction kept) | full")
      ->capture_default_str();
  app.add_option("--matcher", a->pipeline.matcher, "flow for pose estimation (without --pose) and --refine-pose")->capture_default_str();
  app.add_option("--mask", a->pipeline.mask, "pose estimation without --pose: mask")->capture_default_str();
  app.add_option("--output-dir", a->output_dir, "output folder (replaced atomically)")->required();
  AddEstimatorFlags(app, &a->estimator);
  CLI::App* sub = &app;
  return [a, sub]() {
    a->min_depth_given = sub->count("--min-depth") > 0;
    return RunDepth(*a);
  };
}

CommandRegistrar reg{"depth", "dense depth of image 0 at unit baseline (plane sweep, triangulated flow, ...)",
                     SetupDepth};

}  // namespace
}  // namespace twoview::cli
