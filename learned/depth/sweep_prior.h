// A data term of the plane sweep from triangulated dense flow: every hypothesis l of a pixel
// whose flow gives a depth pays min(weight * |l - l_flow|, cap) cost units, l_flow the
// (fractional) hypothesis index of that depth. Where the census sees texture its costs differ
// by far more than the term; where it has no evidence (low texture, a few pixels of parallax)
// the flow's depth decides, and the aggregation, the checks and the fill run as before.
// Matches that fail the forward-backward check (occlusions, wrong flow) give no term.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "geometry/core/camera.h"
#include "geometry/core/types.h"
#include "learned/depth/sweep_cost.h"

namespace twoview {

// Hypothesis index (0-based, fractional: depth = L d_min / (i + 1)) of every pixel's depth,
// NaN where the depth is unknown.
cv::Mat DepthToHypothesisIndex(const cv::Mat& depth, double d_min, int num_hypotheses);

// Adds the term to every pixel of `volume` with a finite `index` (CV_32FC1 of the volume's
// size, quantized to 1/16 hypothesis); costs saturate below the padding cost.
// With evidence_scale > 0 the term shrinks with the pixel's own evidence e (its mean cost
// minus its best cost): by the factor max(0, 1 - e / evidence_scale).
void AddFlowPrior(const CostVolume& volume, const cv::Mat& index, int weight, int cap,
                  double evidence_scale = 0, float dead_zone = 0);

// The prior of image 0 and, with `both_views`, of image 1: the flows 0 -> 1 and 1 -> 0 of
// `flow_spec`, each triangulated with its pose (unit baseline) where its forward-backward
// error is at most `max_fb_px` (0 = every match), as hypothesis indices of image 0's planes
// and of image 1's (the same depths, the second sweep's). With down1 > 1 image 1's prior is
// only triangulated at every down1-th pixel of every down1-th row, for a second sweep at
// 1/down1 of the resolution: index1 is then of that size (PriorGridSize).
struct FlowPrior {
  cv::Mat index0, index1;                    // index1 empty without both_views
  double kept0 = 0, kept1 = 0;               // fraction of the pixels with a prior
  double flow_ms = 0, triangulation_ms = 0;  // the two flows; triangulations and checks
};
FlowPrior ComputeFlowPrior(const cv::Mat& image0, const cv::Mat& image1, const Camera& cam0,
                           const Camera& cam1, const RelativePose& cam1_from_cam0, double d_min,
                           int num_hypotheses, const std::string& flow_spec, double max_fb_px,
                           bool both_views, int down1 = 1);

// The size of an image at 1/down of the resolution (the rounding of Camera::Scaled).
cv::Size PriorGridSize(cv::Size full, int down);

}  // namespace twoview
