// The plane sweep's SIMD kernels against plain scalar references on random data: the
// center-symmetric census Hamming distance and the SGM path recurrence (whichever
// instruction set the dispatcher picks on this machine).
#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "learned/depth/sweep_aggregation.h"
#include "learned/depth/sweep_cost.h"
#include "learned/depth/sweep_kernels.h"

namespace twoview {
namespace {

TEST(SweepKernels, CensusHammingMatchesScalarReference) {
  std::mt19937 rng(3);
  const int W = 77, H = 9, pad_l = 4, pad_r = 68, stride = W + pad_l + pad_r;
  std::vector<uint8_t> a(static_cast<size_t>(stride) * H), b(a.size());
  for (auto& v : a) v = static_cast<uint8_t>(rng() % 256);  // values on both sides of 128
  for (size_t i = 0; i < b.size(); ++i) b[i] = rng() % 3 ? a[i] : static_cast<uint8_t>(rng() % 256);
  std::vector<uint8_t> out(W);
  const int y = 4;
  CensusHammingRow(a.data() + y * stride + pad_l, b.data() + y * stride + pad_l, stride, W, out.data());
  for (int x = 0; x < W; ++x) {
    int ham = 0;
    for (int dy = 0; dy <= 3; ++dy)
      for (int dx = -4; dx <= 4; ++dx) {
        if (dy == 0 && dx <= 0) continue;
        auto at = [&](const std::vector<uint8_t>& m, int yy, int xx) { return m[yy * stride + pad_l + xx]; };
        const bool ba = at(a, y + dy, x + dx) > at(a, y - dy, x - dx);
        const bool bb = at(b, y + dy, x + dx) > at(b, y - dy, x - dx);
        ham += ba != bb;
      }
    ASSERT_EQ(out[x], ham) << "x = " << x;
  }
  SUCCEED() << "target " << SweepKernelTarget();
}

// Scalar SGM over the 8 paths of Hirschmueller's recurrence, with P1 for |dd| <= window.
std::vector<int> ReferenceSgm(const CostVolume& c, int p1, int p2, int window) {
  const int W = c.width, H = c.height, L = c.num;
  std::vector<int> total(static_cast<size_t>(W) * H * L, 0);
  const int dirs[8][2] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}, {-1, -1}, {0, -1}, {1, -1}};
  for (const auto& dir : dirs) {
    const int dx = dir[0], dy = dir[1];
    std::vector<int> Lr(static_cast<size_t>(W) * H * L, 0);
    // Visit pixels so that (x - dx, y - dy) comes first.
    for (int i = 0; i < H; ++i) {
      const int y = dy >= 0 ? i : H - 1 - i;
      for (int j = 0; j < W; ++j) {
        const int x = dx > 0 || (dx == 0 && dy >= 0) ? j : W - 1 - j;
        const int px = x - dx, py = y - dy;
        const bool start = px < 0 || py < 0 || px >= W || py >= H;
        int prev_min = 0;
        if (!start)
          prev_min = *std::min_element(&Lr[(static_cast<size_t>(py) * W + px) * L],
                                       &Lr[(static_cast<size_t>(py) * W + px) * L] + L);
        for (int d = 0; d < L; ++d) {
          const int cost = c.Pixel(x, y)[d];
          int v = cost;
          if (!start) {
            const int* p = &Lr[(static_cast<size_t>(py) * W + px) * L];
            int m = std::min(p[d], prev_min + p2);
            for (int w = 1; w <= window; ++w) {
              if (d - w >= 0) m = std::min(m, p[d - w] + p1);
              if (d + w < L) m = std::min(m, p[d + w] + p1);
            }
            v = cost + m - prev_min;
          }
          Lr[(static_cast<size_t>(y) * W + x) * L + d] = v;
          total[(static_cast<size_t>(y) * W + x) * L + d] += v;
        }
      }
    }
  }
  return total;
}

TEST(SweepKernels, SgmMatchesScalarReference) {
  for (const int L : {40, 64}) {  // 40: padded hypotheses must never leak into the result
    for (const int window : {1, 3}) {
      SCOPED_TRACE(testing::Message() << "L " << L << " window " << window);
      CostVolume c;
      c.width = 23, c.height = 11, c.num = L;
      c.stride = (L + kSweepLaneMultiple - 1) / kSweepLaneMultiple * kSweepLaneMultiple;
      c.data.reset(new uint8_t[c.Cells()]);
      std::mt19937 rng(L + window);
      for (size_t i = 0; i < c.Cells(); ++i) c.data[i] = static_cast<uint8_t>(rng() % 256);
      for (int y = 0; y < c.height; ++y)
        for (int x = 0; x < c.width; ++x)
          std::fill(c.data.get() + (static_cast<size_t>(y) * c.width + x) * c.stride + L,
                    c.data.get() + (static_cast<size_t>(y) * c.width + x + 1) * c.stride, kPaddingCost);
      SgmOptions o;
      o.p1 = 20, o.p2 = 90, o.window = window;
      const cv::Mat gray(c.height, c.width, CV_8U, cv::Scalar(100));
      for (int threads : {1, 2}) {
        const AggregatedVolume s = AggregateCosts(c, gray, o, threads);
        const std::vector<int> ref = ReferenceSgm(c, o.p1, o.p2, window);
        for (int y = 0; y < c.height; ++y)
          for (int x = 0; x < c.width; ++x)
            for (int d = 0; d < L; ++d)
              ASSERT_EQ(s.Pixel(x, y)[d], ref[(static_cast<size_t>(y) * c.width + x) * L + d])
                  << "x " << x << " y " << y << " d " << d;
      }
    }
  }
}

}  // namespace
}  // namespace twoview
