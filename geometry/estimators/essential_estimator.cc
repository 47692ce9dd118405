#include "geometry/estimators/essential_estimator.h"

#include <numeric>

#include "geometry/solvers/eight_point.h"

namespace twoview {

void EssentialEstimator::PrepareScoring(const std::vector<int>& order) {
  const size_t n = order.size();
  u0_.resize(n);
  v0_.resize(n);
  u1_.resize(n);
  v1_.resize(n);
  for (size_t k = 0; k < n; ++k) {
    const int i = order[k];
    u0_[k] = m_.x0[i].x();
    v0_[k] = m_.x0[i].y();
    u1_[k] = m_.x1[i].x();
    v1_[k] = m_.x1[i].y();
  }
}

void EssentialEstimator::RefitWeights(const Model& E, const std::vector<int>& inliers,
                                      std::vector<int>* idx, std::vector<double>* weights) const {
  const SampsonWeights sw = SampsonWeightsOf(m_);
  idx->clear();
  weights->clear();
  idx->reserve(inliers.size());
  weights->reserve(inliers.size());
  for (int i : inliers) {
    const SampsonTerms<double> s =
        SampsonTermsOf(E, m_.x0[i].x(), m_.x0[i].y(), m_.x1[i].x(), m_.x1[i].y(), sw);
    if (!SampsonMeasurable(s)) continue;  // an outlier: its weight would be infinite
    idx->push_back(i);
    weights->push_back(1.0 / s.den);
  }
}

bool EssentialEstimator::Refit(const Model& E, const std::vector<int>& inliers,
                               Model* refit) const {
  std::vector<int> idx;
  std::vector<double> w;
  RefitWeights(E, inliers, &idx, &w);
  if (idx.size() < 8) return false;
  // Normalize the weights to keep the normal matrix well scaled.
  const double mean_w = std::accumulate(w.begin(), w.end(), 0.0) / w.size();
  for (double& x : w) x /= mean_w;
  return EightPointWeighted(m_.x0, m_.x1, idx, w, refit);
}

}  // namespace twoview
