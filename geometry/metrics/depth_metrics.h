// Depth metrics as published: the KITTI set (monodepth2's compute_errors), D1-all (KITTI 2015
// devkit) and the DeMoN set; see DESIGN.md. Depth images are row-major float arrays;
// a ground-truth pixel is valid when finite and inside (min_depth, max_depth), a prediction
// when finite and > 0.
//
// Dense protocol (the default, DESIGN.md "Coverage"): every valid ground-truth pixel is
// scored; one the prediction leaves empty (a hole) is scored as the median of the valid
// predictions on valid ground truth (before scaling), so a method cannot improve its numbers
// by leaving hard pixels out. Filling with that median leaves the median unchanged, so median
// scaling is the same in both protocols. `DepthHoles::kSkip` scores only predicted pixels
// (the valid-pixels-only numbers, a second column).
#pragma once

#include <string>
#include <vector>

namespace twoview {

enum class DepthScaleMode { kNone, kMedian, kGroundTruth };
enum class DepthCrop { kNone, kGarg, kEigen };
enum class DepthHoles { kMedian, kSkip };

struct DepthScale {
  DepthScaleMode mode = DepthScaleMode::kMedian;
  double alpha = 1.0;  // kGroundTruth: prediction (at unit baseline) times |t_gt|
  // "none" | "median" | "gt:ALPHA"; throws std::invalid_argument naming the value.
  static DepthScale Parse(const std::string& text);
};
// "none" | "garg" | "eigen"; throws std::invalid_argument.
DepthCrop DepthCropFromString(const std::string& text);
// "median" (dense protocol) | "skip" (valid pixels only); throws std::invalid_argument.
DepthHoles DepthHolesFromString(const std::string& text);
const char* ToString(DepthHoles holes);

struct DepthEvalOptions {
  DepthScale scale;
  double min_depth = 1e-3, max_depth = 80.0;  // KITTI caps; predictions are clamped to them
  DepthCrop crop = DepthCrop::kNone;
  double focal_baseline = 0;  // > 0 enables D1-all and the bad-pixel rates (disparity = fb / z)
  std::vector<double> bad_thresholds_px = {1.0, 2.0, 3.0};
  DepthHoles holes = DepthHoles::kMedian;  // how ground-truth pixels without a prediction score
};

struct DepthMetrics {
  // KITTI set.
  double abs_rel = 0, sq_rel = 0, rmse = 0, rmse_log = 0, a1 = 0, a2 = 0, a3 = 0;
  // DeMoN set.
  double l1_inv = 0, sc_inv = 0, l1_rel = 0;
  // With focal_baseline > 0: D1-all (|dd| > 3 px and |dd| / d > 5 %) and bad-N rates
  // (|dd| > N px), fractions in [0, 1], disparity d = focal_baseline / depth after the scaling.
  // Dense protocol: a hole counts as bad at every N (Middlebury), while D1-all scores it as
  // the median prediction like the other metrics (KITTI's devkit interpolates holes).
  bool has_disparity = false;
  double d1_all = 0;
  std::vector<std::pair<double, double>> bad_rates;  // (threshold px, fraction)
  double scale = 1;                                  // factor applied to the prediction
  int num_valid = 0;      // pixels with valid GT and a valid prediction in the crop
  int num_gt_valid = 0;   // valid GT pixels in the crop
  int num_scored = 0;     // pixels the metrics average over: num_gt_valid (dense) or num_valid
  double coverage = 0;    // num_valid / num_gt_valid
  double hole_depth = 0;  // kMedian: the (unscaled) depth a hole scores as; NaN when no hole
};

// Throws std::invalid_argument when the size is not positive. With no valid prediction on
// valid ground truth the metrics are NaN and num_valid is 0 (in both protocols).
DepthMetrics ComputeDepthMetrics(const float* pred, const float* gt, int width, int height,
                                 const DepthEvalOptions& options);

}  // namespace twoview
