// Confidence of the plane sweep's depth: the probability that a pixel's match in image 1 is
// within one pixel of the true one (see sweep_confidence.cc for the calibration).
#pragma once

#include <opencv2/core.hpp>

namespace twoview {

// status: CV_8U SweepStatus; peak_ratio: CV_32F; depth: CV_32F (NaN = unknown, confidence 0).
cv::Mat SweepConfidence(const cv::Mat& status, const cv::Mat& peak_ratio, const cv::Mat& depth);

}  // namespace twoview
