#include "learned/depth/sweep_confidence.h"

#include <cmath>

#include "learned/depth/sweep_select.h"

namespace twoview {

cv::Mat SweepConfidence(const cv::Mat& status, const cv::Mat& peak_ratio, const cv::Mat& depth) {
  cv::Mat conf(status.size(), CV_32F);
  for (int y = 0; y < status.rows; ++y) {
    const uint8_t* s = status.ptr<uint8_t>(y);
    const float* r = peak_ratio.ptr<float>(y);
    const float* d = depth.ptr<float>(y);
    float* c = conf.ptr<float>(y);
    for (int x = 0; x < status.cols; ++x) c[x] = s[x] == kSweepValid && std::isfinite(d[x]) ? r[x] : 0.f;
  }
  return conf;
}

}  // namespace twoview
