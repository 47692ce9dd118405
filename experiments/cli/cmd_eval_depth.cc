// twoview eval-depth: KITTI / DeMoN depth metrics of a predicted depth map against ground
// truth (definitions in DESIGN.md and geometry/metrics/depth_metrics.h), printed as JSON.
// By default every valid ground-truth pixel is scored (holes as the median prediction) and
// the valid-pixels-only metrics follow under "valid_only".
#include <cmath>
#include <iostream>
#include <limits>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "experiments/cli/command.h"
#include "experiments/cli/option_flags.h"
#include "experiments/io/command_json.h"
#include "experiments/io/options_json.h"
#include "experiments/io/pose_json.h"
#include "experiments/pipelines/depth_pipeline.h"
#include "experiments/studies/study_depth.h"
#include "geometry/metrics/depth_eval_settings.h"
#include "geometry/metrics/depth_metrics.h"
#include "learned/depth/depth_estimator.h"
#include "learned/depth/depth_file_io.h"

namespace twoview::cli {
namespace {

struct EvalDepthArgs {
  std::string pred, gt, gt_format, output, same_pixels_as;
  double gt_scale = 1, pred_png_scale = 1000;
  DepthEvalSettings settings;
  std::unique_ptr<OptionFlags<DepthEvalSettings>> flags;
};

std::string GuessFormat(const std::string& path) {
  const auto dot = path.rfind('.');
  const std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  if (ext == "pfm") return "pfm";
  if (ext == "npy") return "npy";
  throw std::invalid_argument("--gt " + path +
                              ": give --gt-format (pfm, npy, tum-png, "
                              "middlebury-disparity, kitti-png)");
}

int RunEvalDepth(EvalDepthArgs& a) {
  a.flags->Apply(&a.settings);
  DepthEvalSettings& settings = a.settings;
  DepthEvalOptions o = settings.ToOptions();
  const DepthGtFormat format =
      DepthGtFormatFromString(a.gt_format.empty() ? GuessFormat(a.gt) : a.gt_format);
  const cv::Mat pred = ReadDepthFile(a.pred, a.pred_png_scale);
  // Middlebury disparity becomes depth = fb / d (fb = 1 when not given: depth up to scale).
  // The same fb turns depth back into the ground truth's disparity pixels, so the bad-N rates
  // and D1-all of a disparity ground truth need no --focal-baseline.
  const double fb = settings.focal_baseline > 0 ? settings.focal_baseline : 1.0;
  if (format == DepthGtFormat::kMiddleburyDisparity)
    o.focal_baseline = settings.focal_baseline = fb;
  cv::Mat gt = ReadGroundTruthDepth(a.gt, format, a.gt_scale, fb);
  if (pred.size() != gt.size())
    throw std::invalid_argument("--pred " + a.pred + ": size " + std::to_string(pred.cols) + "x" +
                                std::to_string(pred.rows) + " differs from --gt (" +
                                std::to_string(gt.cols) + "x" + std::to_string(gt.rows) + ")");
  if (!a.same_pixels_as.empty()) {
    // Compare methods at equal coverage: score only the pixels the other prediction has.
    const cv::Mat other = ReadDepthFile(a.same_pixels_as, a.pred_png_scale);
    if (other.size() != pred.size())
      throw std::invalid_argument("--same-pixels-as " + a.same_pixels_as +
                                  ": size differs from --pred");
    gt.setTo(std::numeric_limits<float>::quiet_NaN(), ValidDepthMask(other) == 0);
  }
  DepthMetrics m;
  const nlohmann::json metrics =
      DepthEvaluationJson(pred.ptr<float>(), gt.ptr<float>(), gt.cols, gt.rows, o, &m);
  nlohmann::json j;
  j["pred"] = a.pred;
  j["gt"] = a.gt;
  j["options"] = OptionsToJson(DepthEvalSettings::Table(), settings);
  j.update(metrics);
  WriteCommandJson("eval-depth", a.output, j);
  return m.num_valid > 0 ? 0 : 3;
}

std::function<int()> SetupEvalDepth(CLI::App& app) {
  auto a = std::make_shared<EvalDepthArgs>();
  app.add_option("--pred", a->pred,
                 "predicted depth (.pfm, .npy or 16-bit .png / --pred-png-scale)")
      ->required();
  app.add_option("--pred-png-scale", a->pred_png_scale, "PNG prediction: depth = value / scale")
      ->capture_default_str();
  app.add_option("--gt", a->gt, "ground truth file")->required();
  app.add_option("--gt-format", a->gt_format,
                 "pfm|npy|tum-png (/5000)|middlebury-disparity (/--gt-scale; without "
                 "--focal-baseline the ground truth's own pixels)|kitti-png (/256)");
  app.add_option("--gt-scale", a->gt_scale,
                 "middlebury-disparity: disparity = value / scale (tsukuba 16, venus 8, teddy 4)")
      ->capture_default_str();
  app.add_option("--same-pixels-as", a->same_pixels_as,
                 "score only pixels where this other prediction is known (equal coverage)");
  app.add_option("--output", a->output, "JSON file (stdout when absent)");
  a->flags =
      std::make_unique<OptionFlags<DepthEvalSettings>>(app, DepthEvalSettings::Table(), "Metrics");
  return [a]() { return RunEvalDepth(*a); };
}

TWOVIEW_REGISTER(Commands(),
                 (CommandEntry{"eval-depth",
                               "depth metrics (KITTI, DeMoN) of a depth map against ground truth",
                               SetupEvalDepth}))

}  // namespace
}  // namespace twoview::cli
