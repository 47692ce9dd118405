#include "learned/depth/sweep_select.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "learned/depth/sweep_kernels.h"

#include <Eigen/LU>

#include "geometry/structure/plane_sweep_geometry.h"

namespace twoview {

namespace {

// Offset of the minimum from the middle of three costs, within +-0.5 (0 when flat).
double SubHypothesisOffset(double cm, double c0, double cp, int subpixel) {
  if (subpixel == 1) {
    const double den = cm - 2 * c0 + cp;
    return den > 0 ? std::clamp(0.5 * (cm - cp) / den, -0.5, 0.5) : 0.0;
  }
  const double rise = std::max(cm, cp) - c0;  // the steeper side sets the slope
  return rise > 0 ? std::clamp(0.5 * (cm - cp) / rise, -0.5, 0.5) : 0.0;
}

}  // namespace

SweepWinners SelectWinners(const AggregatedVolume& s, int exclusion, int subpixel) {
  const int W = s.width, H = s.height, L = s.num;
  SweepWinners w;
  w.index.create(H, W, CV_32F);
  w.best.create(H, W, CV_16U);
  w.peak_ratio.create(H, W, CV_32F);
  cv::parallel_for_(cv::Range(0, H), [&](const cv::Range& range) {
    std::vector<uint16_t> second(W);
    for (int y = range.start; y < range.end; ++y) {
      uint16_t* best = w.best.ptr<uint16_t>(y);
      WinnerRow(s.Pixel(0, y), W, s.stride, L, exclusion, best, second.data());
      float* index = w.index.ptr<float>(y);
      float* ratio = w.peak_ratio.ptr<float>(y);
      for (int x = 0; x < W; ++x) {
        const uint16_t* c = s.Pixel(x, y);
        const int b = best[x];
        const double offset = subpixel != 0 && b > 0 && b < L - 1
                                  ? SubHypothesisOffset(c[b - 1], c[b], c[b + 1], subpixel)
                                  : 0.0;
        index[x] = static_cast<float>(b + offset);
        ratio[x] = second[x] == 0xFFFF || second[x] == 0
                       ? 0.f
                       : static_cast<float>(
                             std::clamp(1.0 - static_cast<double>(c[b]) / second[x], 0.0, 1.0));
      }
    }
  });
  return w;
}

cv::Mat RightWinners(const AggregatedVolume& s, const std::vector<Eigen::Matrix3d>& homographies,
                     int W1, int H1) {
  const int W = s.width, H = s.height, L = s.num;
  std::vector<Eigen::Matrix3f> inv(L);
  for (int l = 0; l < L; ++l) inv[l] = homographies[l].inverse().cast<float>();
  cv::Mat winners(H1, W1, CV_16S);
  cv::parallel_for_(cv::Range(0, H1), [&](const cv::Range& range) {
    std::vector<uint16_t> best_cost(W1);
    std::vector<int> src(W1);
    for (int v = range.start; v < range.end; ++v) {
      int16_t* out = winners.ptr<int16_t>(v);
      std::fill(out, out + W1, static_cast<int16_t>(-1));
      std::fill(best_cost.begin(), best_cost.end(), std::numeric_limits<uint16_t>::max());
      for (int l = 0; l < L; ++l) {
        const Eigen::Matrix3f& M = inv[l];
        // p = M (u, v, 1): each coordinate is linear in u for the row.
        const float ax = M(0, 0), bx = M(0, 1) * v + M(0, 2), ay = M(1, 0),
                    by = M(1, 1) * v + M(1, 2);
        const float aw = M(2, 0), bw = M(2, 1) * v + M(2, 2);
        for (int u = 0; u < W1; ++u) {
          const float w = aw * u + bw;
          const float px = (ax * u + bx) / w, py = (ay * u + by) / w;
          const bool inside = w > 0 && px > -0.5f && py > -0.5f && px < W - 0.5f && py < H - 0.5f;
          src[u] = inside ? static_cast<int>(py + 0.5f) * W + static_cast<int>(px + 0.5f) : -1;
        }
        for (int u = 0; u < W1; ++u) {
          if (src[u] < 0) continue;
          const uint16_t c = s.data[static_cast<size_t>(src[u]) * s.stride + l];
          if (c < best_cost[u]) {
            best_cost[u] = c;
            out[u] = static_cast<int16_t>(l);
          }
        }
      }
    }
  });
  return winners;
}

cv::Mat ClassifyLeftRight(const SweepWinners& w, const cv::Mat& right,
                          const std::vector<Eigen::Matrix3d>& homographies, double tolerance,
                          double min_peak_ratio) {
  const int W = w.index.cols, H = w.index.rows, L = static_cast<int>(homographies.size());
  const int W1 = right.empty() ? W : right.cols, H1 = right.empty() ? H : right.rows;
  cv::Mat status(H, W, CV_8U);
  cv::parallel_for_(cv::Range(0, H), [&](const cv::Range& range) {
    for (int y = range.start; y < range.end; ++y) {
      const uint16_t* best = w.best.ptr<uint16_t>(y);
      const float* ratio = w.peak_ratio.ptr<float>(y);
      uint8_t* out = status.ptr<uint8_t>(y);
      for (int x = 0; x < W; ++x) {
        const int b = best[x];
        if (b == 0 || b == L - 1 || !(ratio[x] > min_peak_ratio)) {
          out[x] = b == 0 ? kSweepFarBound : b == L - 1 ? kSweepNearBound : kSweepTie;
          continue;
        }
        const Eigen::Vector3d q = homographies[b] * Eigen::Vector3d(x, y, 1);
        const double u = q.x() / q.z(), v = q.y() / q.z();
        if (!(q.z() > 0) || u <= -0.5 || v <= -0.5 || u >= W1 - 0.5 || v >= H1 - 0.5) {
          out[x] = kSweepOutOfView;
          continue;
        }
        if (right.empty()) {
          out[x] = kSweepValid;
          continue;
        }
        const int r = right.at<int16_t>(static_cast<int>(v + 0.5), static_cast<int>(u + 0.5));
        if (r >= 0 && std::abs(r - b) <= tolerance)
          out[x] = kSweepValid;
        else if (r > b)
          out[x] = kSweepOccluded;
        else
          out[x] = kSweepMismatch;
      }
    }
  });
  return status;
}

void ClassifyAgainstSecondSweep(const cv::Mat& index0, const cv::Mat& index1,
                                const cv::Mat& status1, const Camera& cam0, const Camera& cam1,
                                const RelativePose& cam1_from_cam0, double d_min, int L,
                                double tolerance, cv::Mat& status0) {
  const RelativePose pose = NormalizedPose(cam1_from_cam0);
  const Eigen::Matrix3d K0_inv = cam0.K().inverse();
  const double step = 1.0 / (L * d_min);  // inverse depth per hypothesis
  cv::parallel_for_(cv::Range(0, index0.rows), [&](const cv::Range& range) {
    for (int y = range.start; y < range.end; ++y) {
      const float* i0 = index0.ptr<float>(y);
      uint8_t* s0 = status0.ptr<uint8_t>(y);
      for (int x = 0; x < index0.cols; ++x) {
        if (s0[x] != kSweepValid) continue;
        const double z = 1.0 / HypothesisInverseDepth(i0[x], d_min, L);
        const Eigen::Vector3d X1 = pose.R * (z * (K0_inv * Eigen::Vector3d(x, y, 1))) + pose.t;
        const Eigen::Vector2d q = cam1.Project(X1);
        const int u = static_cast<int>(std::lround(q.x())),
                  v = static_cast<int>(std::lround(q.y()));
        if (!(X1.z() > 0) || u < 0 || v < 0 || u >= index1.cols || v >= index1.rows) {
          s0[x] = kSweepOutOfView;
          continue;
        }
        if (status1.at<uint8_t>(v, u) != kSweepValid) {
          s0[x] = kSweepMismatch;
          continue;
        }
        const double diff = HypothesisInverseDepth(index1.at<float>(v, u), d_min, L) - 1.0 / X1.z();
        if (std::abs(diff) <= tolerance * step) continue;
        s0[x] = diff > 0 ? kSweepOccluded : kSweepMismatch;
      }
    }
  });
}

}  // namespace twoview
