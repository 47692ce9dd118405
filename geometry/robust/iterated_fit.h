// Support of a model that explains a given set of data: fit on all of them, then refit on the
// model's own inliers a few times, so a model that explains most data is found even when some
// are off. Used by the degeneracy analysis (does a homography or a rotation explain the
// essential matrix's inliers?); any estimator with MinimalSolve and Refit
// (geometry/robust/lo_ransac.h) works.
#pragma once

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include "geometry/robust/samplers.h"

namespace twoview {

template <class Model>
struct FitSupport {
  Model model{};
  int num_inliers = 0;    // of the given data
  double fraction = 0.0;  // num_inliers / idx.size()
};

// `threshold_px`: inlier threshold on the estimator's residual. The first fit sees Model{}
// as its current model (estimators whose Refit weights by the model should not be used).
// `start`: the data of the first fit (default: all of idx).
template <class Estimator>
FitSupport<typename Estimator::Model> IteratedFitSupport(const Estimator& est,
                                                         const std::vector<int>& idx,
                                                         double threshold_px, int rounds = 5,
                                                         const std::vector<int>* start = nullptr) {
  using Model = typename Estimator::Model;
  FitSupport<Model> best;
  if (idx.empty()) return best;
  const double thr_sq = threshold_px * threshold_px;
  std::vector<int> subset = start ? *start : idx;
  Model current{};
  for (int round = 0; round < rounds; ++round) {
    Model model;
    if (!est.Refit(current, subset, &model)) break;
    std::vector<int> inliers;
    for (int i : idx) {
      if (est.ErrorSq(model, i) < thr_sq) inliers.push_back(i);
    }
    if (static_cast<int>(inliers.size()) <= best.num_inliers) break;
    best.model = model;
    best.num_inliers = static_cast<int>(inliers.size());
    current = model;
    subset.swap(inliers);
  }
  best.fraction = static_cast<double>(best.num_inliers) / idx.size();
  return best;
}

// IteratedFitSupport started from all of idx and from the support of `num_samples` minimal
// samples (drawn with a fixed seed, so the answer depends on the data only); the largest
// support wins. A least-squares start alone is pulled off the model by the few wrong matches
// among an E's inliers (synthetic planar scenes: 3 of 40 homographies found under 3 %
// support). With 90 % of the data on the model, 16 four-point samples all miss it with
// probability 0.35^16 < 1e-7.
template <class Estimator>
FitSupport<typename Estimator::Model> SampledFitSupport(const Estimator& est,
                                                        const std::vector<int>& idx,
                                                        double threshold_px, int num_samples = 16,
                                                        uint64_t seed = 0x5eed) {
  using Model = typename Estimator::Model;
  FitSupport<Model> best = IteratedFitSupport(est, idx, threshold_px);
  const int n = static_cast<int>(idx.size());
  const int k = est.SampleSize();
  if (n < 2 * k) return best;
  std::mt19937_64 rng(seed);
  std::vector<int> pos(k), sample(k), support;
  std::vector<Model> models;
  const double thr_sq = threshold_px * threshold_px;
  for (int trial = 0; trial < num_samples; ++trial) {
    DrawDistinct(rng, n, k, pos.data());
    for (int j = 0; j < k; ++j) sample[j] = idx[pos[j]];
    models.clear();
    est.MinimalSolve(sample, &models);
    for (const Model& model : models) {
      support.clear();
      for (int i : idx) {
        if (est.ErrorSq(model, i) < thr_sq) support.push_back(i);
      }
      // A sample's support no larger than the best so far cannot refit to more than it did.
      if (static_cast<int>(support.size()) <= std::max(best.num_inliers, k - 1)) continue;
      const auto fit = IteratedFitSupport(est, idx, threshold_px, 5, &support);
      if (fit.num_inliers > best.num_inliers) best = fit;
    }
  }
  return best;
}

}  // namespace twoview
