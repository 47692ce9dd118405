// Bilinear sampling of float maps (flow, confidence) and the forward-backward consistency
// check, point-wise (for masks) and dense (for pictures / uncertainty maps).
#pragma once

#include <opencv2/core.hpp>

namespace twoview {

// Bilinear value of a CV_32FC1 / CV_32FC2 map at (x, y) (pixel centres at integers) into
// out[0..channels-1]. False when (x, y) lies outside [0, W-1] x [0, H-1] or a neighbour that
// carries weight is NaN. Exact at integer locations (neighbours of zero weight are ignored).
bool BilinearAt(const cv::Mat& map, double x, double y, float* out);

// Forward-backward error at (x, y): | f(p) + b(p + f(p)) | in pixels, where f is the flow
// 0 -> 1 and b the flow 1 -> 0. NaN when either flow is unknown there or p + f(p) leaves
// image 1.
float ForwardBackwardErrorAt(const cv::Mat& forward, const cv::Mat& backward, double x, double y);

// Dense version: CV_32FC1 map of the error above (NaN where unknown).
cv::Mat ForwardBackwardError(const cv::Mat& forward, const cv::Mat& backward);

// Confidence from the forward-backward error e (the uncertainty, in pixels): 1 / (1 + e),
// 0 where e is unknown. Monotone, so thresholds on it are thresholds on e.
cv::Mat ConfidenceFromForwardBackward(const cv::Mat& fb_error);

}  // namespace twoview
