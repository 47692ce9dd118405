#include "geometry/estimators/essential_estimator.h"

#include "geometry/solvers/eight_point.h"

namespace twoview {

bool EssentialEstimator::Refit(const Model& E, const std::vector<int>& inliers,
                               Model* refit) const {
  std::vector<int> idx;
  std::vector<double> w;
  if (!scoring_.NormalizedRefitWeights(E, inliers, &idx, &w)) return false;
  return EightPointWeighted(m_.x0, m_.x1, idx, w, refit);
}

}  // namespace twoview
