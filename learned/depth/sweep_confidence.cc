#include "learned/depth/sweep_confidence.h"

#include <algorithm>
#include <cmath>
#include <iterator>

#include <opencv2/core/utility.hpp>

#include "learned/depth/sweep_select.h"

namespace twoview {
namespace {

// P(match within 1 px of the truth) by peak ratio of accepted pixels, measured by
// scripts/calibrate_confidence.py on 12 rendered pairs (box rooms with texture contrast
// 0.15..1 and 1..4 gray levels of noise; 2.0 M accepted pixels): the fraction of hits in
// each peak-ratio bin, at the bin's centre. Linear in between, constant outside.
constexpr double kPeakRatio[] = {0.005, 0.015, 0.035, 0.075, 0.15, 0.25,
                                 0.35,  0.45,  0.55,  0.7,   0.9};
constexpr double kHit[] = {0.855, 0.909, 0.914, 0.918, 0.933, 0.954,
                           0.973, 0.985, 0.993, 0.998, 0.999};
// Pixels the fill completed (0.26 M of the same pixels).
constexpr double kFilledHit = 0.537;

double Calibrated(double r) {
  const double* end = std::end(kPeakRatio);
  const double* hi = std::upper_bound(std::begin(kPeakRatio), end, r);
  if (hi == std::begin(kPeakRatio)) return kHit[0];
  if (hi == end) return kHit[std::size(kHit) - 1];
  const size_t i = hi - std::begin(kPeakRatio);
  const double a = (r - kPeakRatio[i - 1]) / (kPeakRatio[i] - kPeakRatio[i - 1]);
  return kHit[i - 1] + a * (kHit[i] - kHit[i - 1]);
}

}  // namespace

cv::Mat SweepConfidence(const cv::Mat& status, const cv::Mat& peak_ratio, const cv::Mat& depth) {
  cv::Mat conf(status.size(), CV_32F);
  cv::parallel_for_(cv::Range(0, status.rows), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      const uint8_t* s = status.ptr<uint8_t>(y);
      const float* r = peak_ratio.ptr<float>(y);
      const float* d = depth.ptr<float>(y);
      float* c = conf.ptr<float>(y);
      for (int x = 0; x < status.cols; ++x) {
        if (!std::isfinite(d[x]))
          c[x] = 0.f;
        else
          c[x] = static_cast<float>(s[x] == kSweepValid ? Calibrated(r[x]) : kFilledHit);
      }
    }
  });
  return conf;
}

cv::Mat RawPeakRatio(const cv::Mat& status, const cv::Mat& peak_ratio) {
  cv::Mat conf = peak_ratio.clone();
  conf.setTo(0.f, status != kSweepValid);
  return conf;
}

}  // namespace twoview
