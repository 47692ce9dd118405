#include "learned/depth/sweep_prior.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <thread>
#include <vector>

#include "geometry/util/timer.h"
#include "learned/depth/sweep_kernels.h"
#include "learned/depth/triangulated_flow_depth.h"
#include "learned/flow/flow_matcher.h"

namespace twoview {

cv::Mat DepthToHypothesisIndex(const cv::Mat& depth, double d_min, int num_hypotheses) {
  CV_Assert(depth.type() == CV_32FC1);
  cv::Mat index(depth.size(), CV_32F);
  const double scale = num_hypotheses * d_min;  // 1 / d = (i + 1) / (L d_min)
  for (int y = 0; y < depth.rows; ++y) {
    const float* d = depth.ptr<float>(y);
    float* i = index.ptr<float>(y);
    for (int x = 0; x < depth.cols; ++x)
      i[x] = std::isfinite(d[x]) && d[x] > 0 ? static_cast<float>(scale / d[x] - 1.0)
                                             : std::numeric_limits<float>::quiet_NaN();
  }
  return index;
}

namespace {

// The term as a function of the hypothesis for a prior index p: min(cap, weight * max(0,
// |l - p| - dead_zone)).
inline float Term(int l, float p, int weight, int cap, float dead_zone) {
  return std::min<float>(static_cast<float>(cap),
                         weight * std::max(0.0f, std::abs(static_cast<float>(l) - p) - dead_zone));
}

// Where the pixel's own costs have evidence the term shrinks (scalar: the gain is per pixel).
void AddScaledPrior(const CostVolume& v, const cv::Mat& index, int weight, int cap,
                    double evidence_scale, float dead_zone) {
  const int max_cost = kPaddingCost - 1;
  cv::parallel_for_(cv::Range(0, v.height), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      const float* p = index.ptr<float>(y);
      for (int x = 0; x < v.width; ++x) {
        if (!std::isfinite(p[x])) continue;
        uint8_t* c = const_cast<uint8_t*>(v.Pixel(x, y));
        int lo = 255, sum = 0;  // evidence: how far the best cost lies below the mean
        for (int l = 0; l < v.num; ++l) lo = std::min<int>(lo, c[l]), sum += c[l];
        const double evidence = static_cast<double>(sum) / v.num - lo;
        const float gain = static_cast<float>(std::max(0.0, 1.0 - evidence / evidence_scale));
        if (gain <= 0) continue;
        for (int l = 0; l < v.num; ++l) {
          const int term = static_cast<int>(gain * Term(l, p[x], weight, cap, dead_zone));
          if (term > 0) c[l] = static_cast<uint8_t>(std::min(max_cost, c[l] + term));
        }
      }
    }
  });
}

// Prior indices are quantized to this fraction of a hypothesis: the term's rows are then a
// table, added by a SIMD kernel (an error of at most weight / 32 cost units).
constexpr int kPriorSteps = 16;

}  // namespace

void AddFlowPrior(const CostVolume& v, const cv::Mat& index, int weight, int cap,
                  double evidence_scale, float dead_zone) {
  CV_Assert(index.type() == CV_32FC1 && index.cols == v.width && index.rows == v.height);
  if (weight <= 0 || cap <= 0) return;
  if (evidence_scale > 0) return AddScaledPrior(v, index, weight, cap, evidence_scale, dead_zone);
  // Beyond `reach` hypotheses outside the range every hypothesis pays the cap: indices are
  // clamped there without changing the term.
  const float reach = static_cast<float>(cap) / weight + dead_zone + 1;
  const float p_lo = -reach, p_hi = v.num - 1 + reach;
  const int rows = static_cast<int>(std::ceil((p_hi - p_lo) * kPriorSteps)) + 1;
  std::vector<uint8_t> table(static_cast<size_t>(rows) * v.stride, 0);  // padding lanes: 0
  for (int r = 0; r < rows; ++r)
    for (int l = 0; l < v.num; ++l)
      table[static_cast<size_t>(r) * v.stride + l] = static_cast<uint8_t>(
          Term(l, p_lo + static_cast<float>(r) / kPriorSteps, weight, cap, dead_zone));
  cv::parallel_for_(cv::Range(0, v.height), [&](const cv::Range& range) {
    std::vector<int32_t> offset(v.width);
    for (int y = range.start; y < range.end; ++y) {
      const float* p = index.ptr<float>(y);
      for (int x = 0; x < v.width; ++x)
        offset[x] = std::isfinite(p[x])
                        ? static_cast<int32_t>(
                              std::lround((std::clamp(p[x], p_lo, p_hi) - p_lo) * kPriorSteps)) *
                              v.stride
                        : -1;
      AddTermRow(const_cast<uint8_t*>(v.Pixel(0, y)), table.data(), offset.data(), v.width,
                 v.stride, kPaddingCost - 1);
    }
  });
}

namespace {

// With down > 1 only the pixels (down x, down y) inside PriorGridSize are triangulated, and the
// index is returned at that size.
cv::Mat ViewPriorIndex(const cv::Mat& forward, const cv::Mat& backward, const Camera& cam_a,
                       const Camera& cam_b, const RelativePose& b_from_a, double d_min, int L,
                       double max_fb_px, double* kept, int down = 1) {
  const cv::Mat depth = TriangulateFlowDepth(forward, cam_a, cam_b, b_from_a, {}, backward,
                                             max_fb_px, down, PriorGridSize(forward.size(), down));
  *kept = static_cast<double>(CountValidDepth(depth)) / depth.total();
  return DepthToHypothesisIndex(depth, d_min, L);
}

}  // namespace

cv::Size PriorGridSize(cv::Size full, int down) {
  if (down <= 1) return full;
  return {static_cast<int>(std::lround(static_cast<double>(full.width) / down)),
          static_cast<int>(std::lround(static_cast<double>(full.height) / down))};
}

FlowPrior ComputeFlowPrior(const cv::Mat& image0, const cv::Mat& image1, const Camera& cam0,
                           const Camera& cam1, const RelativePose& cam1_from_cam0, double d_min,
                           int num_hypotheses, const std::string& flow_spec, double max_fb_px,
                           bool both_views, int down1) {
  // The two flows side by side (a matcher per thread: they keep state between calls); the
  // backward one only when the check or image 1's prior needs it.
  Stopwatch clock;
  const bool backward_needed = both_views || max_fb_px > 0;
  const std::unique_ptr<FlowMatcher> forward = MakeFlowMatcher(flow_spec);
  const std::unique_ptr<FlowMatcher> backward =
      backward_needed ? MakeFlowMatcher(flow_spec) : nullptr;
  cv::Mat f01, f10;
  std::exception_ptr failure;
  std::thread worker;
  if (backward_needed)
    worker = std::thread([&] {
      try {
        f10 = backward->Compute(image1, image0).flow;
      } catch (...) {
        failure = std::current_exception();
      }
    });
  try {
    f01 = forward->Compute(image0, image1).flow;
  } catch (...) {
    if (worker.joinable()) worker.join();
    throw;
  }
  if (worker.joinable()) worker.join();
  if (failure) std::rethrow_exception(failure);
  FlowPrior prior;
  prior.flow_ms = clock.ElapsedMs();
  clock.Restart();
  prior.index0 = ViewPriorIndex(f01, f10, cam0, cam1, cam1_from_cam0, d_min, num_hypotheses,
                                max_fb_px, &prior.kept0);
  if (both_views) {
    prior.index1 = ViewPriorIndex(f10, f01, cam1, cam0, cam1_from_cam0.Inverse(), d_min,
                                  num_hypotheses, max_fb_px, &prior.kept1, std::max(1, down1));
  }
  prior.triangulation_ms = clock.ElapsedMs();
  return prior;
}

}  // namespace twoview
