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
  // The inliers' coordinates as structure of arrays, their denominators in vector registers
  // (sampson_block.h), then the measurable ones kept.
  const size_t n = inliers.size();
  std::vector<double> buffer(6 * n);
  double *u0 = buffer.data(), *v0 = u0 + n, *u1 = v0 + n, *v1 = u1 + n, *den = v1 + n,
         *inv = den + n;
  for (size_t k = 0; k < n; ++k) {
    const int i = inliers[k];
    u0[k] = m_.x0[i].x();
    v0[k] = m_.x0[i].y();
    u1[k] = m_.x1[i].x();
    v1[k] = m_.x1[i].y();
  }
  double row_major[9];
  for (int j = 0; j < 9; ++j) row_major[j] = M(j / 3, j % 3);
  SampsonDenominators(row_major, SampsonWeightsOf(m_), u0, v0, u1, v1, n, den, inv);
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
