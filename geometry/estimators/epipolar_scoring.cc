#include "geometry/estimators/epipolar_scoring.h"

#include <numeric>

namespace twoview {

void EpipolarScoring::PrepareScoring(const std::vector<int>& order) {
  const size_t n = order.size();
  u0_.resize(n);
  v0_.resize(n);
  u1_.resize(n);
  v1_.resize(n);
  GatherCoordinates(m_.x0, m_.x1, order.data(), n, u0_.data(), v0_.data(), u1_.data(), v1_.data());
}

void EpipolarScoring::RefitWeights(const Eigen::Matrix3d& M, const std::vector<int>& inliers,
                                   std::vector<int>* idx, std::vector<double>* weights) const {
  // The inliers' coordinates as structure of arrays, their denominators in vector registers
  // (sampson_block.h), then the measurable ones kept.
  const size_t n = inliers.size();
  std::vector<double> buffer(6 * n);
  double *u0 = buffer.data(), *v0 = u0 + n, *u1 = v0 + n, *v1 = u1 + n, *den = v1 + n,
         *inv = den + n;
  GatherCoordinates(m_.x0, m_.x1, inliers.data(), n, u0, v0, u1, v1);
  SampsonDenominators(M, SampsonWeightsOf(m_), u0, v0, u1, v1, n, den, inv);
  idx->clear();
  weights->clear();
  idx->reserve(n);
  weights->reserve(n);
  for (size_t k = 0; k < n; ++k) {
    if (!(den[k] > 0)) continue;  // not measurable (SampsonMeasurable): an outlier
    idx->push_back(inliers[k]);
    weights->push_back(inv[k]);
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
