// Bilinear sampling of float maps (flow, confidence) and the forward-backward consistency
// check, point-wise (for masks) and dense (for pictures / uncertainty maps).
#pragma once

#include <cmath>
#include <limits>

#include <opencv2/core.hpp>

namespace twoview {

// Bilinear value of a CV_32FC1 / CV_32FC2 map at (x, y) (pixel centres at integers) into
// out[0..channels-1]. False when (x, y) lies outside [0, W-1] x [0, H-1] or a neighbour that
// carries weight is NaN. Exact at integer locations (neighbours of zero weight are ignored).
// Inline: the plane sweep's prior samples every pixel of two flows.
inline bool BilinearAt(const cv::Mat& map, double x, double y, float* out) {
  const int channels = map.channels();
  if (!(x >= 0 && y >= 0 && x <= map.cols - 1 && y <= map.rows - 1)) return false;
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const double ax = x - x0, ay = y - y0;
  const int x1 = ax > 0 ? x0 + 1 : x0, y1 = ay > 0 ? y0 + 1 : y0;
  const float* r0 = map.ptr<float>(y0);
  const float* r1 = map.ptr<float>(y1);
  for (int c = 0; c < channels; ++c) {
    double v = (1 - ax) * (1 - ay) * r0[x0 * channels + c];
    if (ax > 0) v += ax * (1 - ay) * r0[x1 * channels + c];
    if (ay > 0) v += (1 - ax) * ay * r1[x0 * channels + c];
    if (ax > 0 && ay > 0) v += ax * ay * r1[x1 * channels + c];
    if (std::isnan(v)) return false;
    out[c] = static_cast<float>(v);
  }
  return true;
}

// Forward-backward error at (x, y): | f(p) + b(p + f(p)) | in pixels, where f is the flow
// 0 -> 1 and b the flow 1 -> 0. NaN when either flow is unknown there or p + f(p) leaves
// image 1.
inline float ForwardBackwardErrorAt(const cv::Mat& forward, const cv::Mat& backward, double x,
                                    double y) {
  float f[2], b[2];
  if (!BilinearAt(forward, x, y, f)) return std::numeric_limits<float>::quiet_NaN();
  if (!BilinearAt(backward, x + f[0], y + f[1], b)) return std::numeric_limits<float>::quiet_NaN();
  // std::hypot's float value as glibc computes it (the root of the sum in double), without
  // the call.
  const double ex = f[0] + b[0], ey = f[1] + b[1];
  return static_cast<float>(std::sqrt(ex * ex + ey * ey));
}

// Dense version: CV_32FC1 map of the error above (NaN where unknown).
cv::Mat ForwardBackwardError(const cv::Mat& forward, const cv::Mat& backward);

// Confidence from the forward-backward error e (the uncertainty, in pixels): 1 / (1 + e),
// 0 where e is unknown. Monotone, so thresholds on it are thresholds on e.
cv::Mat ConfidenceFromForwardBackward(const cv::Mat& fb_error);

}  // namespace twoview
