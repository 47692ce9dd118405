#include "experiments/pipelines/pose_pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "baselines/baseline.h"
#include "experiments/io/pose_json.h"
#include "geometry/util/input_error.h"
#include "learned/io/image_file.h"
#include "learned/matching/min_image_size.h"
#include "learned/matching/compute_matches.h"

namespace twoview {
namespace {

using Clock = std::chrono::steady_clock;
double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

std::string SizeText(const cv::Mat& m) { return std::to_string(m.cols) + "x" + std::to_string(m.rows); }

nlohmann::json CameraJson(const Camera& c) { return {c.fx, c.fy, c.cx, c.cy}; }

}  // namespace

cv::Mat ReadImageOrThrow(const std::string& path, const std::string& what) {
  if (path.empty()) throw InputError(what, "no image path given");
  return ReadImageFile(path, cv::IMREAD_COLOR, what + " " + path);
}

PosePipelineOutput RunPosePipeline(const PosePipelineInput& input, const PosePipelineOptions& options) {
  const auto t_start = Clock::now();
  std::map<std::string, double> timings;

  auto t0 = Clock::now();
  const cv::Mat original0 = input.image0.empty() ? ReadImageOrThrow(input.image0_path, "--image0") : input.image0;
  const cv::Mat original1 = input.image1.empty() ? ReadImageOrThrow(input.image1_path, "--image1") : input.image1;
  timings["load"] = MsSince(t0);
  if (original0.size() != original1.size())
    throw std::invalid_argument("--image1 " + input.image1_path + ": size " + SizeText(original1) +
                                " differs from --image0 " + input.image0_path + " (" + SizeText(original0) + ")");
  input.camera0.Validate("--intrinsics");
  input.camera1.Validate("--intrinsics1");
  if (options.max_size < 0) throw std::invalid_argument("--max-size: must be positive, got " + std::to_string(options.max_size));

  // Downsample so that the longer side is at most max_size; intrinsics follow, the pose is
  // unaffected.
  cv::Mat image0 = original0, image1 = original1;
  Camera cam0 = input.camera0, cam1 = input.camera1;
  t0 = Clock::now();
  const double scale = DownsampleToMaxSize(options.max_size, &image0, &image1, &cam0, &cam1);
  if (scale != 1.0) timings["resize"] = MsSince(t0);
  CheckImageSizeForMatcher(image0.size(), "--image0 " + input.image0_path, options.matcher,
                           scale != 1.0 ? "after --max-size " + std::to_string(options.max_size) : "");

  PosePipelineOutput out;
  nlohmann::json method;
  PoseResult& result = out.result;
  if (!options.baseline.empty()) {
    BaselineInput b;
    b.image0_path = input.image0_path;
    b.image1_path = input.image1_path;
    b.image0 = image0;
    b.image1 = image1;
    b.camera0 = cam0;
    b.camera1 = cam1;
    b.scale = scale;
    b.matcher = options.matcher;
    b.mask = options.mask;
    b.estimator = options.estimator;
    result = RunBaseline(options.baseline, b);
    method = {{"baseline", options.baseline}, {"matcher", options.matcher}, {"mask", options.mask}};
  } else {
    MatchingOutput m = ComputeMatches(image0, image1, options.matcher, options.mask, options.estimator.ransac.seed);
    for (const auto& [k, v] : m.timings_ms) timings[k] = v;
    method = {{"matcher", m.matcher_name}, {"matcher_parameters", m.matcher_parameters},
              {"mask", m.mask}, {"mask_parameters", m.mask_parameters}};
    result = EstimateRelativePose(cam0, cam1, m.matches, options.estimator);
    for (const auto& [k, v] : m.counts) result.counts[k] = v;
  }
  for (const auto& [k, v] : timings) result.timings_ms[k] = v;
  result.timings_ms["total"] = MsSince(t_start);

  std::optional<RelativePose> gt = input.gt_cam1_from_cam0;
  out.json = PoseResultToJson(result, gt);
  out.json["method"] = method;
  out.json["estimator"] = {{"threshold_px", options.estimator.ransac.threshold_px},
                           {"seed", options.estimator.ransac.seed},
                           {"refine", options.estimator.refine.enabled}};
  out.json["images"] = {{"image0", input.image0_path}, {"image1", input.image1_path},
                        {"width", image0.cols}, {"height", image0.rows}, {"scale", scale}};
  out.json["intrinsics"] = {{"camera0", CameraJson(cam0)}, {"camera1", CameraJson(cam1)}};
  return out;
}

double DownsampleToMaxSize(int max_size, cv::Mat* image0, cv::Mat* image1, Camera* camera0, Camera* camera1) {
  double scale = 1.0;
  const int longer = std::max(image0->cols, image0->rows);
  if (max_size > 0 && longer > max_size) {
    const double s = static_cast<double>(max_size) / longer;
    const cv::Size size(static_cast<int>(std::lround(image0->cols * s)), static_cast<int>(std::lround(image0->rows * s)));
    scale = static_cast<double>(size.width) / image0->cols;
    cv::Mat small0, small1;
    cv::resize(*image0, small0, size, 0, 0, cv::INTER_AREA);
    cv::resize(*image1, small1, size, 0, 0, cv::INTER_AREA);
    *image0 = small0;
    *image1 = small1;
    *camera0 = camera0->Scaled(scale);
    *camera1 = camera1->Scaled(scale);
  }
  camera0->width = camera1->width = image0->cols;
  camera0->height = camera1->height = image0->rows;
  return scale;
}

}  // namespace twoview
