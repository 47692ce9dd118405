// Support of a model that explains a given set of data: fit on all of them, then refit on the
// model's own inliers a few times, so a model that explains most data is found even when some
// are off. Used by the degeneracy analysis (does a homography or a rotation explain the
// essential matrix's inliers?); any estimator with Refit (geometry/robust/lo_ransac.h) works.
#pragma once

#include <vector>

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
FitSupport<typename Estimator::Model> IteratedFitSupport(const Estimator& est, const std::vector<int>& idx,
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

}  // namespace twoview
