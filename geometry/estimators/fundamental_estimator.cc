#include "geometry/estimators/fundamental_estimator.h"

#include "geometry/solvers/eight_point_fundamental.h"
#include "geometry/solvers/seven_point.h"

namespace twoview {

void FundamentalEstimator::MinimalSolve(const std::vector<int>& sample,
                                        std::vector<Model>* models) const {
  if (solver_) return solver_->Solve(m_.x0, m_.x1, sample, models);
  if (sample.size() != 7) return;
  Eigen::Vector2d x0[7], x1[7];
  for (int k = 0; k < 7; ++k) {
    x0[k] = m_.x0[sample[k]];
    x1[k] = m_.x1[sample[k]];
  }
  SevenPointFundamental(x0, x1, models);
}

bool FundamentalEstimator::Refit(const Model& F, const std::vector<int>& inliers,
                                 Model* refit) const {
  std::vector<int> idx;
  std::vector<double> w;
  if (!scoring_.NormalizedRefitWeights(F, inliers, &idx, &w)) return false;
  Vec2List x0, x1;
  x0.reserve(idx.size());
  x1.reserve(idx.size());
  for (int i : idx) {
    x0.push_back(m_.x0[i]);
    x1.push_back(m_.x1[i]);
  }
  return EightPointFundamental(x0, x1, w, refit);
}

}  // namespace twoview
