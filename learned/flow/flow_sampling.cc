#include "learned/flow/flow_sampling.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace twoview {

bool BilinearAt(const cv::Mat& map, double x, double y, float* out) {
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

float ForwardBackwardErrorAt(const cv::Mat& forward, const cv::Mat& backward, double x, double y) {
  float f[2], b[2];
  if (!BilinearAt(forward, x, y, f)) return std::numeric_limits<float>::quiet_NaN();
  if (!BilinearAt(backward, x + f[0], y + f[1], b)) return std::numeric_limits<float>::quiet_NaN();
  return std::hypot(f[0] + b[0], f[1] + b[1]);
}

cv::Mat ForwardBackwardError(const cv::Mat& forward, const cv::Mat& backward) {
  if (forward.type() != CV_32FC2 || backward.type() != CV_32FC2 ||
      forward.size() != backward.size()) {
    throw std::invalid_argument("forward-backward check: flows must be CV_32FC2 of equal size");
  }
  cv::Mat err(forward.size(), CV_32FC1);
  cv::parallel_for_(cv::Range(0, forward.rows), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      float* e = err.ptr<float>(y);
      for (int x = 0; x < forward.cols; ++x) e[x] = ForwardBackwardErrorAt(forward, backward, x, y);
    }
  });
  return err;
}

cv::Mat ConfidenceFromForwardBackward(const cv::Mat& fb_error) {
  cv::Mat conf(fb_error.size(), CV_32FC1);
  fb_error.forEach<float>([&conf](const float& e, const int* p) {
    conf.at<float>(p[0], p[1]) = std::isnan(e) ? 0.0f : 1.0f / (1.0f + e);
  });
  return conf;
}

}  // namespace twoview
