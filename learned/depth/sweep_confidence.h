// Confidence of the plane sweep's depth: the probability that a pixel's match in image 1 is
// within 1 px of the true match (equivalently, that its depth is not a bad-1 pixel),
// calibrated on rendered pairs by scripts/calibrate_confidence.py: accepted pixels by their
// peak ratio, filled pixels as one class. On real pairs it is optimistic (docs/depth.md).
#pragma once

#include <opencv2/core.hpp>

namespace twoview {

// status: CV_8U SweepStatus; peak_ratio: CV_32F; depth: CV_32F (NaN = unknown, confidence 0).
cv::Mat SweepConfidence(const cv::Mat& status, const cv::Mat& peak_ratio, const cv::Mat& depth);

// The uncalibrated feature: peak ratio of accepted pixels, 0 elsewhere.
cv::Mat RawPeakRatio(const cv::Mat& status, const cv::Mat& peak_ratio);

}  // namespace twoview
