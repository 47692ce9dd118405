#include "experiments/cli/common.h"

#include <iostream>
#include <stdexcept>

namespace twoview::cli {

void AddEstimatorFlags(CLI::App& app, EstimatorFlags* f) {
  app.add_option("--threshold-px", f->options.ransac.threshold_px, "RANSAC Sampson threshold in pixels")
      ->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--seed", f->options.ransac.seed, "random seed (same seed, same result)")->capture_default_str()
      ->check(CLI::NonNegativeNumber);  // CLI11 would wrap -1 to 2^64 - 1
  app.add_option("--confidence", f->options.ransac.confidence, "RANSAC confidence for the adaptive iteration count")
      ->capture_default_str()->check(CLI::Range(0.5, 0.999999999));
  app.add_option("--max-iterations", f->options.ransac.max_iterations, "RANSAC iteration cap")
      ->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--refine-loss", f->loss, "robust loss of the refinement: none|huber|cauchy")->capture_default_str();
  app.add_flag("--no-refine", f->no_refine, "skip the Ceres refinement");
}

RelativePoseOptions ResolveEstimatorFlags(const EstimatorFlags& f) {
  RelativePoseOptions o = f.options;
  if (f.loss == "none") o.refine.loss = RobustLoss::kNone;
  else if (f.loss == "huber") o.refine.loss = RobustLoss::kHuber;
  else if (f.loss == "cauchy") o.refine.loss = RobustLoss::kCauchy;
  else throw std::invalid_argument("--refine-loss: unknown loss \"" + f.loss + "\" (none|huber|cauchy)");
  o.refine.loss_scale_px = o.ransac.threshold_px;
  o.refine.enabled = !f.no_refine;
  return o;
}

int ReportPoseStatus(const PoseResult& result, const std::string& what) {
  if (result.status == PoseStatus::kOk) return 0;
  std::cerr << "twoview: " << what << ": pose " << ToString(result.status)
            << (result.detail.empty() ? "" : ": " + result.detail) << "\n";
  return 3;
}

}  // namespace twoview::cli
