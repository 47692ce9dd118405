#include "geometry/estimators/epipolar_scoring.h"

#include <numeric>

namespace twoview {

void EpipolarScoring::PrepareScoring(const std::vector<int>& order) {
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

void EpipolarScoring::RefitWeights(const Eigen::Matrix3d& M, const std::vector<int>& inliers,
                                   std::vector<int>* idx, std::vector<double>* weights) const {
  const SampsonWeights sw = SampsonWeightsOf(m_);
  idx->clear();
  weights->clear();
  idx->reserve(inliers.size());
  weights->reserve(inliers.size());
  for (int i : inliers) {
    const SampsonTerms<double> s =
        SampsonTermsOf(M, m_.x0[i].x(), m_.x0[i].y(), m_.x1[i].x(), m_.x1[i].y(), sw);
    if (!SampsonMeasurable(s)) continue;  // an outlier: its weight would be infinite
    idx->push_back(i);
    weights->push_back(1.0 / s.den);
  }
}

bool EpipolarScoring::NormalizedRefitWeights(const Eigen::Matrix3d& M,
                                             const std::vector<int>& inliers, std::vector<int>* idx,
                                             std::vector<double>* weights) const {
  RefitWeights(M, inliers, idx, weights);
  if (idx->size() < 8) return false;
  const double mean_w = std::accumulate(weights->begin(), weights->end(), 0.0) / weights->size();
  for (double& x : *weights) x /= mean_w;
  return true;
}

}  // namespace twoview
