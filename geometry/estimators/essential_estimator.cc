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

bool EssentialEstimator::Refit(const Model& E, const std::vector<int>& inliers,
                               Model* refit) const {
  std::vector<int> idx;
  std::vector<double> w;
  idx.reserve(inliers.size());
  w.reserve(inliers.size());
  for (int i : inliers) {
    const Eigen::Vector3d x0h(m_.x0[i].x(), m_.x0[i].y(), 1.0);
    const Eigen::Vector3d x1h(m_.x1[i].x(), m_.x1[i].y(), 1.0);
    const Eigen::Vector3d a = E * x0h, b = E.transpose() * x1h;
    const double den = a.x() * a.x() * m_.inv_fx1_sq + a.y() * a.y() * m_.inv_fy1_sq +
                       b.x() * b.x() * m_.inv_fx0_sq + b.y() * b.y() * m_.inv_fy0_sq;
    if (!(den > 0)) continue;
    idx.push_back(i);
    w.push_back(1.0 / den);
  }
  if (idx.size() < 8) return false;
  // Normalize the weights to keep the normal matrix well scaled.
  const double mean_w = std::accumulate(w.begin(), w.end(), 0.0) / w.size();
  for (double& x : w) x /= mean_w;
  return EightPointWeighted(m_.x0, m_.x1, idx, w, refit);
}

}  // namespace twoview
