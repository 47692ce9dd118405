#include "learned/flow/flow_metrics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace twoview {

FlowErrorStats CompareFlow(const cv::Mat& estimate, const cv::Mat& ground_truth) {
  if (estimate.type() != CV_32FC2 || ground_truth.type() != CV_32FC2) {
    throw std::invalid_argument("flow comparison: both flows must be CV_32FC2");
  }
  if (estimate.size() != ground_truth.size()) {
    throw std::invalid_argument("flow comparison: estimate is " + std::to_string(estimate.cols) +
                                "x" + std::to_string(estimate.rows) + " but ground truth is " +
                                std::to_string(ground_truth.cols) + "x" +
                                std::to_string(ground_truth.rows));
  }
  FlowErrorStats s;
  double sum = 0;
  long over1 = 0, over3 = 0;
  for (int y = 0; y < estimate.rows; ++y) {
    const cv::Vec2f* e = estimate.ptr<cv::Vec2f>(y);
    const cv::Vec2f* g = ground_truth.ptr<cv::Vec2f>(y);
    for (int x = 0; x < estimate.cols; ++x) {
      if (!std::isfinite(g[x][0]) || !std::isfinite(g[x][1])) continue;
      ++s.num_gt_valid;
      if (!std::isfinite(e[x][0]) || !std::isfinite(e[x][1])) continue;
      const double d = std::hypot(double(e[x][0]) - g[x][0], double(e[x][1]) - g[x][1]);
      sum += d;
      over1 += d > 1.0;
      over3 += d > 3.0;
      ++s.num_evaluated;
    }
  }
  if (s.num_evaluated > 0) {
    s.epe = sum / s.num_evaluated;
    s.over1_pct = 100.0 * over1 / s.num_evaluated;
    s.over3_pct = 100.0 * over3 / s.num_evaluated;
  }
  return s;
}

namespace {

// The Middlebury colour wheel: red, yellow, green, cyan, blue, magenta with 15, 6, 4, 11, 13,
// 6 steps between them (perceptually tuned by the benchmark's authors).
std::vector<cv::Vec3f> ColorWheel() {
  std::vector<cv::Vec3f> wheel;  // RGB in [0, 1]
  const int steps[6] = {15, 6, 4, 11, 13, 6};
  const cv::Vec3f keys[7] = {{1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 1, 1},
                             {0, 0, 1}, {1, 0, 1}, {1, 0, 0}};
  for (int k = 0; k < 6; ++k) {
    for (int i = 0; i < steps[k]; ++i) {
      const float a = float(i) / steps[k];
      wheel.push_back(keys[k] * (1 - a) + keys[k + 1] * a);
    }
  }
  return wheel;
}

}  // namespace

cv::Mat FlowToColor(const cv::Mat& flow, double max_flow) {
  if (flow.type() != CV_32FC2) throw std::invalid_argument("flow picture: flow must be CV_32FC2");
  if (max_flow <= 0) {
    for (int y = 0; y < flow.rows; ++y) {
      for (int x = 0; x < flow.cols; ++x) {
        const cv::Vec2f f = flow.at<cv::Vec2f>(y, x);
        if (std::isfinite(f[0]) && std::isfinite(f[1])) {
          max_flow = std::max(max_flow, double(std::hypot(f[0], f[1])));
        }
      }
    }
    if (max_flow <= 0) max_flow = 1;
  }
  static const std::vector<cv::Vec3f> wheel = ColorWheel();
  const int n = static_cast<int>(wheel.size());
  cv::Mat out(flow.size(), CV_8UC3);
  for (int y = 0; y < flow.rows; ++y) {
    for (int x = 0; x < flow.cols; ++x) {
      const cv::Vec2f f = flow.at<cv::Vec2f>(y, x);
      if (!std::isfinite(f[0]) || !std::isfinite(f[1])) {
        out.at<cv::Vec3b>(y, x) = cv::Vec3b(0, 0, 0);
        continue;
      }
      const double u = f[0] / max_flow, v = f[1] / max_flow;
      const double rad = std::hypot(u, v);
      const double angle = std::atan2(-v, -u) / M_PI;  // in [-1, 1]
      const double fk = (angle + 1) / 2 * (n - 1);
      const int k0 = static_cast<int>(fk), k1 = (k0 + 1) % n;
      const double a = fk - k0;
      cv::Vec3b px;
      for (int c = 0; c < 3; ++c) {
        double col = (1 - a) * wheel[k0][c] + a * wheel[k1][c];
        // Saturation grows with the magnitude; beyond max_flow the colour darkens.
        col = rad <= 1 ? 1 - rad * (1 - col) : col * 0.75;
        px[2 - c] = static_cast<uchar>(std::lround(255 * std::clamp(col, 0.0, 1.0)));
      }
      out.at<cv::Vec3b>(y, x) = px;
    }
  }
  return out;
}

}  // namespace twoview
