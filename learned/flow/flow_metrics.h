// Optical-flow accuracy against a ground truth (Middlebury / KITTI conventions) and the
// Middlebury colour-wheel picture of a flow.
#pragma once

#include <opencv2/core.hpp>

namespace twoview {

struct FlowErrorStats {
  double epe = 0;         // mean end-point error (px) over pixels known in both flows
  double over1_pct = 0;   // % of those pixels with EPE > 1 px
  double over3_pct = 0;   // % with EPE > 3 px
  int num_evaluated = 0;  // pixels known in both
  int num_gt_valid = 0;   // pixels known in the ground truth
  double coverage() const { return num_gt_valid ? double(num_evaluated) / num_gt_valid : 0; }
};

// Both CV_32FC2 of equal size, NaN = unknown; throws std::invalid_argument otherwise.
FlowErrorStats CompareFlow(const cv::Mat& estimate, const cv::Mat& ground_truth);

// Middlebury colour coding (Baker et al. 2011): hue = direction, saturation = magnitude /
// max_flow (max_flow <= 0: the largest known magnitude), unknown flow black. 8-bit BGR.
cv::Mat FlowToColor(const cv::Mat& flow, double max_flow = 0);

}  // namespace twoview
