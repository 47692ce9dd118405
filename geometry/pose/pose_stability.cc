#include "geometry/pose/pose_stability.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <numeric>
#include <random>
#include <thread>

#include "geometry/metrics/pose_metrics.h"

namespace twoview {

const OptionTable<StabilityOptions>& StabilityOptions::Table() {
  using O = StabilityOptions;
  static const OptionTable<O> table =
      OptionTable<O>()
          .Add("stability_resamples", &O::resamples,
               "random 80 % subsamples of the matches the pose is estimated again on to measure "
               "its spread; 0 = no check",
               AtLeast(0))
          .Add("max_pose_spread_deg", &O::max_spread_deg,
               "degenerate (pose not determined by the matches) when its spread (deg) exceeds this",
               Positive());
  return table;
}

double PoseSpreadDeg(const NormalizedMatches& m, const std::vector<double>& confidence,
                     const std::vector<RelativePose>& poses, uint64_t seed, int resamples,
                     int threads, const SubsampleEstimator& estimate) {
  const int n = static_cast<int>(m.size());
  if (resamples <= 0 || n == 0 || poses.empty()) return 0.0;
  std::mt19937_64 rng(seed ^ 0x9e3779b97f4a7c15ULL);
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  // Subsamples of 80 %: halves of a pose carried by 20 inliers hold 10, too few for RANSAC to
  // reproduce even a right pose (synthetic scenes: 17 of 38 right poses lost at 20 inliers,
  // 1 of 38 with 80 %). The delete-d jackknife scales the deviations to the estimate's own
  // error: Var(full) ~ k / (n - k) Var(sub - full).
  constexpr double kFraction = 0.8;
  const int k = static_cast<int>(kFraction * n);
  const double scale = std::sqrt(kFraction / (1 - kFraction));
  const bool with_confidence = confidence.size() == m.size();
  // Orders and seeds are drawn first, in sequence, so the spread does not depend on `threads`.
  std::vector<std::vector<int>> picks(resamples);
  std::vector<uint64_t> seeds(resamples);
  for (int b = 0; b < resamples; ++b) {
    std::shuffle(order.begin(), order.end(), rng);
    picks[b].assign(order.begin(), order.begin() + k);
    seeds[b] = rng();
  }
  std::vector<double> deviation(resamples, 180.0);
  const auto run = [&](int b) {
    NormalizedMatches sub = m;
    sub.x0.resize(k);
    sub.x1.resize(k);
    std::vector<double> sub_confidence(with_confidence ? k : 0);
    for (int i = 0; i < k; ++i) {
      sub.x0[i] = m.x0[picks[b][i]];
      sub.x1[i] = m.x1[picks[b][i]];
      if (with_confidence) sub_confidence[i] = confidence[picks[b][i]];
    }
    RelativePose p;
    if (!estimate(sub, sub_confidence, seeds[b], &p)) return;
    double nearest = 180.0;
    for (const RelativePose& q : poses) {
      nearest =
          std::min(nearest, std::max(RotationErrorDeg(q.R, p.R), TranslationErrorDeg(q.t, p.t)));
    }
    deviation[b] = std::min(180.0, scale * nearest);
  };
  const int workers = std::max(1, std::min(threads, resamples));
  // An exception of `estimate` (e.g. of a solver the caller gave) stops the workers and reaches
  // the caller after they are joined.
  std::exception_ptr failure;
  std::mutex failure_mutex;
  std::atomic<bool> failed{false};
  const auto share = [&](int first) {
    try {
      for (int b = first; b < resamples && !failed; b += workers) run(b);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      failed = true;
    }
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(share, w);
  share(0);
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  std::nth_element(deviation.begin(), deviation.begin() + deviation.size() / 2, deviation.end());
  return deviation[deviation.size() / 2];
}

}  // namespace twoview
