#include "learned/depth/sweep_fill.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/utility.hpp>

#include "learned/depth/sweep_select.h"

namespace twoview {

int RemoveSpeckles(const cv::Mat& index, cv::Mat& status, int max_size, double max_diff) {
  if (max_size <= 0) return 0;
  constexpr int kScale = 16, kInvalid = -kScale;  // fixed point as StereoSGBM's disparities
  cv::Mat fixed(index.size(), CV_16S);
  for (int y = 0; y < index.rows; ++y) {
    const float* i = index.ptr<float>(y);
    const uint8_t* s = status.ptr<uint8_t>(y);
    int16_t* f = fixed.ptr<int16_t>(y);
    for (int x = 0; x < index.cols; ++x)
      f[x] = s[x] == kSweepValid ? static_cast<int16_t>(std::lround(i[x] * kScale))
                                 : static_cast<int16_t>(kInvalid);
  }
  cv::filterSpeckles(fixed, kInvalid, max_size, max_diff * kScale);
  int marked = 0;
  for (int y = 0; y < index.rows; ++y) {
    const int16_t* f = fixed.ptr<int16_t>(y);
    uint8_t* s = status.ptr<uint8_t>(y);
    for (int x = 0; x < index.cols; ++x)
      if (s[x] == kSweepValid && f[x] == kInvalid) {
        s[x] = kSweepMismatch;
        ++marked;
      }
  }
  return marked;
}

int FillAlongPaths(cv::Mat& index, const cv::Mat& status) {
  const int W = index.cols, H = index.rows;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  static const int kDirs[8][2] = {{1, 0}, {-1, 0},  {0, 1},  {0, -1},
                                  {1, 1}, {-1, -1}, {1, -1}, {-1, 1}};
  // last[k](x, y): the accepted index first met walking from (x, y) against direction k.
  // The eight walks are independent: one per task (each walk runs in row order).
  std::vector<cv::Mat> last(8);
  cv::parallel_for_(cv::Range(0, 8), [&](const cv::Range& walks) {
    for (int k = walks.start; k < walks.end; ++k) {
      const int dx = kDirs[k][0], dy = kDirs[k][1];
      cv::Mat& m = last[k];
      m.create(H, W, CV_32F);
      for (int i = 0; i < H; ++i) {
        const int y = dy >= 0 ? i : H - 1 - i;
        const float* src = index.ptr<float>(y);
        const uint8_t* st = status.ptr<uint8_t>(y);
        float* out = m.ptr<float>(y);
        const int py = y - dy;
        const float* prev_row = py >= 0 && py < H ? m.ptr<float>(py) : nullptr;
        for (int j = 0; j < W; ++j) {
          const int x = dx >= 0 ? j : W - 1 - j;
          if (st[x] == kSweepValid) {
            out[x] = src[x];
            continue;
          }
          const int px = x - dx;
          if (px < 0 || px >= W || (dy != 0 && !prev_row))
            out[x] = nan;
          else
            out[x] = dy == 0 ? out[px] : prev_row[px];
        }
      }
    }
  });
  // Rows in parallel, the count of each row's filled pixels summed after.
  std::vector<int> filled_in_row(H, 0);
  cv::parallel_for_(cv::Range(0, H), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      float* idx = index.ptr<float>(y);
      const uint8_t* st = status.ptr<uint8_t>(y);
      for (int x = 0; x < W; ++x) {
        if (st[x] == kSweepValid) continue;
        float c[8];
        int n = 0;
        for (int k = 0; k < 8; ++k) {
          const float v = last[k].at<float>(y, x);
          if (std::isfinite(v)) c[n++] = v;
        }
        if (n == 0) {
          idx[x] = nan;
          continue;
        }
        std::sort(c, c + n);
        if (st[x] == kSweepOccluded || st[x] == kSweepOutOfView)
          idx[x] = c[n >= 2 ? 1 : 0];  // background
        else
          idx[x] = n % 2 ? c[n / 2] : 0.5f * (c[n / 2 - 1] + c[n / 2]);
        ++filled_in_row[y];
      }
    }
  });
  int filled = 0;
  for (int n : filled_in_row) filled += n;
  return filled;
}

void WeightedMedianFill(cv::Mat& index, const cv::Mat& filled, const cv::Mat& gray0, int L,
                        int radius, double sigma_color, double filled_weight) {
  if (radius <= 0) return;
  // Every other pixel of the window (the median needs a sample of it, not all of it) and a
  // histogram at half a hypothesis: a quarter of the work of the full window, same result
  // to a fraction of a hypothesis.
  constexpr int kStep = 2, kBinsPerHypothesis = 2;
  const int W = index.cols, H = index.rows, bins = kBinsPerHypothesis * L;
  const cv::Mat src = index.clone();
  float color_weight[256];
  for (int g = 0; g < 256; ++g) color_weight[g] = static_cast<float>(std::exp(-g / sigma_color));
  const float fw = static_cast<float>(filled_weight);
  cv::parallel_for_(cv::Range(0, H), [&](const cv::Range& range) {
    std::vector<float> hist(bins, 0.f);
    std::vector<int> used;
    for (int y = range.start; y < range.end; ++y) {
      const uint8_t* f = filled.ptr<uint8_t>(y);
      float* out = index.ptr<float>(y);
      for (int x = 0; x < W; ++x) {
        if (!f[x]) continue;
        const int g0 = gray0.at<uint8_t>(y, x);
        float total = 0;
        int lo = bins, hi = -1;
        for (int v = std::max(0, y - radius); v <= std::min(H - 1, y + radius); v += kStep) {
          const float* s = src.ptr<float>(v);
          const uint8_t* g = gray0.ptr<uint8_t>(v);
          const uint8_t* fv = filled.ptr<uint8_t>(v);
          for (int u = std::max(0, x - radius); u <= std::min(W - 1, x + radius); u += kStep) {
            if (!(s[u] >= 0)) continue;  // NaN: nothing to fill from
            const float w = color_weight[std::abs(g[u] - g0)] * (fv[u] ? fw : 1.f);
            const int b = std::min(bins - 1, static_cast<int>(s[u] * kBinsPerHypothesis + 0.5f));
            hist[b] += w;
            total += w;
            lo = std::min(lo, b), hi = std::max(hi, b);
          }
        }
        if (!(total > 0)) continue;
        float acc = 0;
        int b = lo;
        for (; b < hi; ++b) {
          acc += hist[b];
          if (acc >= 0.5f * total) break;
        }
        out[x] = static_cast<float>(b) / kBinsPerHypothesis;
        std::fill(hist.begin() + lo, hist.begin() + hi + 1, 0.f);
      }
    }
  });
}

}  // namespace twoview
