#include "experiments/studies/study_depth.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "experiments/datasets/kitti_raw.h"
#include "experiments/io/pose_json.h"
#include "experiments/pipelines/depth_pipeline.h"
#include "experiments/pipelines/pose_pipeline.h"
#include "geometry/metrics/demon_metrics.h"
#include "geometry/metrics/depth_metrics.h"
#include "learned/depth/ground_truth_depth.h"

namespace twoview {

nlohmann::json DepthEvaluationJson(const float* pred, const float* gt, int width, int height,
                                   const DepthEvalOptions& options, DepthMetrics* metrics) {
  const DepthMetrics m = ComputeDepthMetrics(pred, gt, width, height, options);
  nlohmann::json j = DepthMetricsToJson(m);
  j["holes"] = ToString(options.holes);
  j["num_scored"] = m.num_scored;
  if (options.holes == DepthHoles::kMedian) {
    j["hole_depth"] =
        std::isfinite(m.hole_depth) ? nlohmann::json(m.hole_depth) : nlohmann::json(nullptr);
    DepthEvalOptions valid_only = options;
    valid_only.holes = DepthHoles::kSkip;
    nlohmann::json v = DepthMetricsToJson(ComputeDepthMetrics(pred, gt, width, height, valid_only));
    v["num_scored"] = v["num_valid"];
    j["valid_only"] = v;
  }
  if (metrics) *metrics = m;
  return j;
}

bool HasDepthGroundTruth(const DatasetPair& pair) {
  return !pair.synthetic && pair.gt_map0 &&
         (pair.gt_map0->kind == GroundTruthMap::Kind::kDepth ||
          pair.gt_map0->kind == GroundTruthMap::Kind::kDisparity);
}

cv::Mat ReadGroundTruthDepthMap(const DatasetPair& pair, double* focal_baseline) {
  if (!HasDepthGroundTruth(pair))
    throw std::invalid_argument("pair " + pair.id +
                                ": no ground-truth depth or disparity of image 0");
  const GroundTruthMap& map = *pair.gt_map0;
  const bool disparity = map.kind == GroundTruthMap::Kind::kDisparity;
  // Depth benchmarks with a stereo rig (KITTI) give their own focal * baseline for D1-all.
  const double metric_fb = map.disparity_focal_baseline > 0 ? map.disparity_focal_baseline
                           : pair.gt_baseline > 0           ? pair.camera0.fx * pair.gt_baseline
                                                            : 0.0;
  const double fb = disparity ? (metric_fb > 0 ? metric_fb : 1.0) : metric_fb;
  // The reader of eval-depth and Python (learned/depth/ground_truth_depth.h); velodyne scans
  // are projected here first.
  GroundTruthEncoding e;
  e.file = map.format == "pfm"         ? GroundTruthEncoding::File::kPfm
           : map.format == "kitti-png" ? GroundTruthEncoding::File::kKittiPng
                                       : GroundTruthEncoding::File::kImage;
  e.scale = map.scale;
  e.disparity = disparity;
  e.offset = map.offset;
  e.focal_baseline = fb;
  cv::Mat depth;
  if (map.format == "kitti-velodyne" || map.format == "kitti-velodyne-z") {
    depth = GroundTruthValuesToDepth(datasets::KittiVelodyneDepth(map.path, map.calib, map.camera,
                                                                  map.format == "kitti-velodyne"),
                                     e);
  } else {
    depth = ReadGroundTruthMap(map.path, e);
  }
  *focal_baseline = fb;
  return depth;
}

void RunDepthStudyJob(const StudyMethod& method, const DatasetPair& pair, int max_size,
                      nlohmann::json* line) {
  double focal_baseline = 0;
  const cv::Mat gt = ReadGroundTruthDepthMap(pair, &focal_baseline);
  (*line)["depth_scale"] = method.depth_gt_scale ? "gt" : "median";
  if (method.depth_gt_scale && !(pair.gt_baseline > 0)) {
    (*line)["status"] = "failed";
    (*line)["detail"] = "depth_scale gt: the pair has no metric baseline";
    return;
  }
  cv::Mat image0 = ReadImageOrThrow(pair.image0, "image0");
  cv::Mat image1 = ReadImageOrThrow(pair.image1, "image1");
  if (image0.size() != gt.size())
    throw std::invalid_argument("ground truth " + pair.gt_map0->path +
                                ": size differs from image " + pair.image0);
  Camera cam0 = pair.camera0, cam1 = pair.camera1;
  DownsampleToMaxSize(max_size, &image0, &image1, &cam0, &cam1);

  RelativePose pose;
  if (method.depth_gt_pose) {
    if (!pair.cam1_from_cam0 || !(pair.cam1_from_cam0->t.norm() > 0))
      throw std::invalid_argument("pair " + pair.id +
                                  ": no ground-truth pose with a translation (depth_pose: gt)");
    pose = *pair.cam1_from_cam0;
    (*line)["pose_source"] = "gt";
  } else {
    PosePipelineInput in;
    in.image0_path = pair.image0, in.image1_path = pair.image1;
    in.image0 = image0, in.image1 = image1;
    in.camera0 = cam0, in.camera1 = cam1;
    in.gt_cam1_from_cam0 = pair.cam1_from_cam0;
    PosePipelineOptions options = method.options;
    options.max_size = 0;  // resized above
    const PosePipelineOutput p = RunPosePipeline(in, options);
    (*line)["pose_source"] = "estimated";
    (*line)["pose_estimate"] = {{"status", p.json.value("status", "")}};
    if (p.json.contains("errors")) (*line)["pose_estimate"]["errors"] = p.json["errors"];
    if (p.result.status != PoseStatus::kOk) {
      (*line)["status"] = ToString(p.result.status);
      (*line)["detail"] = "pose estimation: " + p.result.detail;
      return;
    }
    pose = p.result.cam1_from_cam0;
  }
  // Over the method's memory budget: downsampled to fit (the depth is scored at the ground
  // truth's size), as `twoview depth` does.
  const std::unique_ptr<DepthEstimator> estimator = MakeDepthEstimator(method.depth.method);
  const DepthBudgetFit fit = FitDepthToMemoryBudget(*estimator, method.depth.num_hypotheses,
                                                    &image0, &image1, &cam0, &cam1);
  if (fit.downsampled) (*line)["memory_downsample"] = DepthBudgetFitToJson(fit);
  const DepthPipelineOutput d =
      RunDepthPipeline(image0, image1, cam0, cam1, pose, method.depth, estimator.get());
  for (const auto& [k, v] : d.json.items()) {
    if (k == "method")
      (*line)["resolved"] = v;  // "method" is the study's method name
    else
      (*line)[k] = v;
  }
  (*line)["timings_ms"] = d.timings_ms;
  if (!d.ok) {
    (*line)["status"] = "failed";
    (*line)["detail"] = d.detail;
    return;
  }
  cv::Mat pred = d.depth.depth;
  if (pred.size() != gt.size()) cv::resize(pred, pred, gt.size(), 0, 0, cv::INTER_NEAREST);
  DepthEvalOptions eval;  // monodepth2's caps
  eval.focal_baseline = focal_baseline;
  eval.crop = DepthCropFromString(pair.gt_map0->crop);
  if (method.depth_gt_scale) {
    eval.scale.mode = DepthScaleMode::kGroundTruth;  // depth at unit baseline times |t_gt|
    eval.scale.alpha = pair.gt_baseline;
  }
  DepthMetrics m;
  (*line)["depth_metrics"] =
      DepthEvaluationJson(pred.ptr<float>(), gt.ptr<float>(), gt.cols, gt.rows, eval, &m);
  // DeMoN's errors: the unit-baseline prediction against the ground truth / |t_gt|.
  const DemonDepthErrors de =
      ComputeDemonDepthErrors(pred.ptr<float>(), gt.ptr<float>(), gt.cols, gt.rows,
                              pair.gt_baseline > 0 ? pair.gt_baseline : 1.0);
  if (de.num_valid > 0) {
    (*line)["depth_metrics"]["demon_l1_inv"] = de.l1_inv;
    (*line)["depth_metrics"]["demon_sc_inv"] = de.sc_inv;
    (*line)["depth_metrics"]["demon_l1_rel"] = de.l1_rel;
  }
  (*line)["status"] = m.num_valid > 0 ? "ok" : "failed";
  if (m.num_valid == 0) (*line)["detail"] = "no pixel with both a prediction and ground truth";
}

}  // namespace twoview
