// The plane sweep's SIMD kernels against plain scalar references on random data: the
// center-symmetric census Hamming distance and the SGM path recurrence (whichever
// instruction set the dispatcher picks on this machine).
#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "learned/depth/sweep_aggregation.h"
#include "learned/depth/sweep_cost.h"
#include "learned/depth/sweep_kernels.h"
#include "tests/support/simd_targets.h"

namespace twoview {
namespace {

TEST(SweepKernels, CensusHammingMatchesScalarReference) {
  ForEachSimdTarget([&] {
    std::mt19937 rng(3);
    const int W = 77, H = 9, pad_l = 4, pad_r = 68, stride = W + pad_l + pad_r;
    std::vector<uint8_t> a(static_cast<size_t>(stride) * H), b(a.size());
    for (auto& v : a) v = static_cast<uint8_t>(rng() % 256);  // values on both sides of 128
    for (size_t i = 0; i < b.size(); ++i)
      b[i] = rng() % 3 ? a[i] : static_cast<uint8_t>(rng() % 256);
    std::vector<uint8_t> out(W);
    const int y = 4;
    for (const int tau : {0, 3, 250}) {
      SCOPED_TRACE(tau);
      CensusHammingRow(a.data() + y * stride + pad_l, b.data() + y * stride + pad_l, stride, W, tau,
                       out.data());
      auto state = [&](const std::vector<uint8_t>& m, int yy, int xx, int dy, int dx) {
        const int p = m[(yy + dy) * stride + pad_l + xx + dx],
                  q = m[(yy - dy) * stride + pad_l + xx - dx];
        if (tau == 0) return p > q ? 1 : 0;  // plain census: brighter or not
        return p > q + tau ? 1 : q > p + tau ? -1 : 0;
      };
      for (int x = 0; x < W; ++x) {
        int ham = 0;
        for (int dy = 0; dy <= 3; ++dy)
          for (int dx = -4; dx <= 4; ++dx) {
            if (dy == 0 && dx <= 0) continue;
            ham += state(a, y, x, dy, dx) != state(b, y, x, dy, dx);
          }
        ASSERT_EQ(out[x], 8 * ham) << "x = " << x;
      }
    }
    SUCCEED() << "target " << SweepKernelTarget();
  });
}

TEST(SweepKernels, WarpMatchesBilinearReference) {
  ForEachSimdTarget([&] {
    cv::Mat image(61, 83, CV_8U), padded;
    cv::randu(image, 0, 256);
    cv::copyMakeBorder(image, padded, 0, 1, 0, 4, cv::BORDER_REPLICATE);
    // Mild perspective with a shift, so part of the output samples outside (replicated border).
    const cv::Matx33d H(0.98, 0.03, 5.3, -0.02, 1.01, -3.7, 1e-4, -2e-4, 1.0);
    float Hf[9];
    for (int k = 0; k < 9; ++k) Hf[k] = static_cast<float>(H(k / 3, k % 3));
    std::vector<uint8_t> row(image.cols + 5);
    int worst = 0;
    for (int y = 0; y < image.rows; ++y) {
      const int n = image.cols + 5;  // a partial last vector
      WarpRowBilinear(padded.ptr<uint8_t>(), static_cast<ptrdiff_t>(padded.step), image.cols,
                      image.rows, Hf, -2.f, static_cast<float>(y), n, row.data());
      for (int i = 0; i < n; ++i) {
        const cv::Vec3d q = H * cv::Vec3d(i - 2.0, y, 1.0);
        const double u = std::clamp(q[0] / q[2], 0.0, image.cols - 1.0),
                     v = std::clamp(q[1] / q[2], 0.0, image.rows - 1.0);
        const int u0 = static_cast<int>(u), v0 = static_cast<int>(v);
        const int u1 = std::min(u0 + 1, image.cols - 1), v1 = std::min(v0 + 1, image.rows - 1);
        const double fu = u - u0, fv = v - v0;
        auto at = [&](int yy, int xx) { return static_cast<double>(image.at<uint8_t>(yy, xx)); };
        const double ref = (1 - fv) * ((1 - fu) * at(v0, u0) + fu * at(v0, u1)) +
                           fv * ((1 - fu) * at(v1, u0) + fu * at(v1, u1));
        worst = std::max(worst, static_cast<int>(std::ceil(std::abs(row[i] - ref) - 0.5 - 1e-3)));
      }
    }
    EXPECT_EQ(worst, 0);  // rounded to the nearest gray level
  });
}

TEST(SweepKernels, InterleaveIsATranspose) {
  ForEachSimdTarget([&] {
    for (const int L : {16, 40, 64}) {
      const int W = 37, Lp = (L + 31) / 32 * 32;
      std::vector<std::vector<uint8_t>> slices(L, std::vector<uint8_t>(W));
      std::vector<const uint8_t*> src(L);
      for (int l = 0; l < L; ++l) {
        for (int x = 0; x < W; ++x) slices[l][x] = static_cast<uint8_t>(l * 7 + x * 13);
        src[l] = slices[l].data();
      }
      std::vector<uint8_t> dst(static_cast<size_t>(W) * Lp, 0xAB);
      InterleaveHypotheses(src.data(), W, L, Lp, dst.data());
      for (int x = 0; x < W; ++x)
        for (int l = 0; l < Lp; ++l)
          ASSERT_EQ(dst[static_cast<size_t>(x) * Lp + l], l < L ? slices[l][x] : 0xAB)
              << "L " << L << " x " << x << " l " << l;
    }
  });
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

TEST(SweepKernels, AddTermRowMatchesScalarReference) {
  ForEachSimdTarget([&] {
    const int width = 37, Lp = 64, rows = 5;
    std::mt19937 rng(3);
    std::uniform_int_distribution<int> byte(0, 255), row(-1, rows - 1);
    std::vector<uint8_t> costs(static_cast<size_t>(width) * Lp),
        table(static_cast<size_t>(rows) * Lp);
    for (auto& c : costs) c = static_cast<uint8_t>(byte(rng));
    for (auto& t : table) t = static_cast<uint8_t>(byte(rng) < 64 ? 0 : byte(rng));
    std::vector<int32_t> offset(width);
    for (auto& o : offset) o = row(rng) < 0 ? -1 : row(rng) * Lp;
    std::vector<uint8_t> expected = costs;
    for (int x = 0; x < width; ++x)
      for (int l = 0; offset[x] >= 0 && l < Lp; ++l) {
        const int t = table[offset[x] + l];
        uint8_t& c = expected[static_cast<size_t>(x) * Lp + l];
        if (t > 0) c = static_cast<uint8_t>(std::min(254, c + t));
      }
    AddTermRow(costs.data(), table.data(), offset.data(), width, Lp, 254);
    EXPECT_EQ(costs, expected);
  });
}

TEST(SweepKernels, SgmMatchesScalarReference) {
  ForEachSimdTarget([&] {
    for (const int L : {40, 64}) {  // 40: padded hypotheses must never leak into the result
      for (const int window : {1, 3}) {
        SCOPED_TRACE(testing::Message() << "L " << L << " window " << window);
        CostVolume c;
        c.width = 23, c.height = 11, c.num = L;
        c.stride = (L + kSweepLaneMultiple - 1) / kSweepLaneMultiple * kSweepLaneMultiple;
        ReusableBuffer storage, sums, backward;
        c.data = storage.Get<uint8_t>(c.Cells());
        std::mt19937 rng(L + window);
        for (size_t i = 0; i < c.Cells(); ++i) c.data[i] = static_cast<uint8_t>(rng() % 256);
        for (int y = 0; y < c.height; ++y)
          for (int x = 0; x < c.width; ++x)
            std::fill(c.data + (static_cast<size_t>(y) * c.width + x) * c.stride + L,
                      c.data + (static_cast<size_t>(y) * c.width + x + 1) * c.stride, kPaddingCost);
        SgmOptions o;
        o.p1 = 20, o.p2 = 90, o.window = window;
        const cv::Mat gray(c.height, c.width, CV_8U, cv::Scalar(100));
        for (int threads : {1, 2}) {
          const AggregatedVolume s = AggregateCosts(c, gray, o, threads, &sums, &backward);
          const std::vector<int> ref = ReferenceSgm(c, o.p1, o.p2, window);
          for (int y = 0; y < c.height; ++y)
            for (int x = 0; x < c.width; ++x)
              for (int d = 0; d < L; ++d)
                ASSERT_EQ(s.Pixel(x, y)[d], ref[(static_cast<size_t>(y) * c.width + x) * L + d])
                    << "x " << x << " y " << y << " d " << d;
        }
      }
    }
  });
}

}  // namespace
}  // namespace twoview
