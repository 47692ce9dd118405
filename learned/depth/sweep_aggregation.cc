#include "learned/depth/sweep_aggregation.h"

#include <algorithm>
#include <cmath>
#include <thread>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "learned/depth/sweep_kernels.h"

namespace twoview {
namespace {

// P2 of the step into (x, y) from (x - dx, y - dy) for every x of row y (constant P2 at the
// image border, where the path starts anyway).
void RowP2(const cv::Mat& gray, int y, int dx, int dy, const SgmOptions& o, uint16_t* out) {
  const int W = gray.cols;
  const int py = y - dy;
  if (o.p2_tau <= 0 || py < 0 || py >= gray.rows) {
    std::fill(out, out + W, static_cast<uint16_t>(o.p2));
    return;
  }
  const uint8_t* a = gray.ptr<uint8_t>(y);
  const uint8_t* b = gray.ptr<uint8_t>(py);
  const double span = o.p2 - o.p1;
  uint16_t table[256];  // by |I(p) - I(p - r)|
  for (int g = 0; g < 256; ++g)
    table[g] = static_cast<uint16_t>(std::lround(o.p1 + span * o.p2_tau / (o.p2_tau + g)));
  for (int x = 0; x < W; ++x) {
    const int px = x - dx;
    out[x] = px < 0 || px >= W ? static_cast<uint16_t>(o.p2) : table[std::abs(a[x] - b[px])];
  }
}

// One pass (forward: rows top to bottom, x left to right; backward: the reverse) of the four
// paths that arrive from the already visited side, summed into `sum`.
void SgmPass(const CostVolume& c, const cv::Mat& gray0, const SgmOptions& o, bool reverse,
             bool diagonals, bool accumulate, uint16_t* sum) {
  const int W = c.width, H = c.height, Lp = c.stride, slot = Lp + 2 * kSgmMaxWindow;
  const size_t row_slots = 3 * static_cast<size_t>(W + 2);
  std::vector<uint16_t> prev(row_slots * slot, 0), cur(row_slots * slot, 0), h(2 * slot, 0);
  std::vector<uint16_t> prev_min(row_slots, 0), cur_min(row_slots, 0),
      p2(4 * static_cast<size_t>(W));
  auto set_sentinels = [&](std::vector<uint16_t>& buf) {
    for (size_t s = 0; s < buf.size() / slot; ++s) {
      uint16_t* b = buf.data() + s * slot;
      std::fill(b, b + kSgmMaxWindow, kSgmSentinel);
      std::fill(b + kSgmMaxWindow + Lp, b + slot, kSgmSentinel);
    }
  };
  set_sentinels(prev);
  set_sentinels(cur);
  set_sentinels(h);
  const int s = reverse ? -1 : 1;
  SgmRowArgs a;
  a.width = W, a.Lp = Lp, a.L = c.num, a.window = std::clamp(o.window, 1, kSgmMaxWindow);
  a.p1 = static_cast<uint16_t>(o.p1);
  a.p2 = p2.data();
  a.horizontal = h.data();
  a.reverse = reverse;
  a.diagonals = diagonals;
  a.accumulate = accumulate;
  for (int i = 0; i < H; ++i) {
    const int y = reverse ? H - 1 - i : i;
    // Path order of SgmRowArgs::p2: horizontal, diagonal against x, vertical, diagonal along x.
    RowP2(gray0, y, s, 0, o, p2.data());
    RowP2(gray0, y, s, s, o, p2.data() + W);
    RowP2(gray0, y, 0, s, o, p2.data() + 2 * W);
    RowP2(gray0, y, -s, s, o, p2.data() + 3 * W);
    a.cost = c.data + static_cast<size_t>(y) * W * Lp;
    a.sum = sum + static_cast<size_t>(y) * W * Lp;
    a.prev = prev.data(), a.cur = cur.data(), a.prev_min = prev_min.data(),
    a.cur_min = cur_min.data();
    SgmRow(a);
    std::swap(prev, cur);
    std::swap(prev_min, cur_min);
  }
}

void BoxAggregate(const CostVolume& c, int r, uint16_t* out) {
  const int W = c.width, H = c.height, Lp = c.stride;
  cv::parallel_for_(cv::Range(0, c.num), [&](const cv::Range& range) {
    cv::Mat slice(H, W, CV_32F), mean;
    for (int l = range.start; l < range.end; ++l) {
      for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) slice.at<float>(y, x) = c.Pixel(x, y)[l];
      cv::boxFilter(slice, mean, CV_32F, cv::Size(2 * r + 1, 2 * r + 1), cv::Point(-1, -1), true,
                    cv::BORDER_REFLECT_101);
      for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x)
          out[(static_cast<size_t>(y) * W + x) * Lp + l] =
              static_cast<uint16_t>(mean.at<float>(y, x) + 0.5f);
    }
  });
}

}  // namespace

AggregatedVolume AggregateCosts(const CostVolume& c, const cv::Mat& gray0, const SgmOptions& o,
                                int threads, ReusableBuffer* storage,
                                ReusableBuffer* backward_storage) {
  CV_Assert(gray0.type() == CV_8UC1 && gray0.cols == c.width && gray0.rows == c.height);
  AggregatedVolume v;
  v.width = c.width, v.height = c.height, v.num = c.num, v.stride = c.stride;
  const size_t n = c.Cells();
  v.data = storage->Get<uint16_t>(n);
  uint16_t* out = v.data;
  if (o.aggregation == SweepAggregation::kNone) {
    std::copy(c.data, c.data + n, out);
    return v;
  }
  if (o.aggregation == SweepAggregation::kBox) {
    if (o.box_radius > 0)
      BoxAggregate(c, o.box_radius, out);
    else
      std::copy(c.data, c.data + n, out);
    for (int y = 0; y < c.height; ++y)  // padded hypotheses never win
      for (int x = 0; x < c.width; ++x)
        std::fill(out + (static_cast<size_t>(y) * c.width + x) * c.stride + c.num,
                  out + (static_cast<size_t>(y) * c.width + x + 1) * c.stride, 0xFFFF);
    return v;
  }
  const bool diagonals = o.aggregation == SweepAggregation::kSgm8;
  if (threads < 2) {  // the backward pass adds to the forward pass's sums in place
    SgmPass(c, gray0, o, false, diagonals, false, out);
    SgmPass(c, gray0, o, true, diagonals, true, out);
    return v;
  }
  // Two threads: the passes run concurrently into two volumes, summed afterwards.
  uint16_t* backward = backward_storage->Get<uint16_t>(n);
  std::thread worker([&] { SgmPass(c, gray0, o, true, diagonals, false, backward); });
  SgmPass(c, gray0, o, false, diagonals, false, out);
  worker.join();
  const int W = c.width, Lp = c.stride;
  cv::parallel_for_(cv::Range(0, c.height), [&](const cv::Range& range) {
    for (int y = range.start; y < range.end; ++y)
      for (int x = 0; x < W; ++x) {
        const size_t i = (static_cast<size_t>(y) * W + x) * Lp;
        AddSaturated(out + i, backward + i, Lp, out + i);
      }
  });
  return v;
}

}  // namespace twoview
