#include "learned/flow/flow_sampling.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace twoview {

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
