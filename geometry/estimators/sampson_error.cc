#include "geometry/estimators/sampson_error.h"

namespace twoview {

void SampsonErrorsSqPx(const Eigen::Matrix3d& E, const NormalizedMatches& m,
                       std::vector<double>* errors_sq) {
  errors_sq->resize(m.size());
  SampsonErrorsSqPx(E, m, 0, m.size(), errors_sq->data());
}

std::vector<int> IndicesBelow(const Eigen::Matrix3d& E, const NormalizedMatches& m, double thr_px) {
  std::vector<int> idx;
  const double thr_sq = thr_px * thr_px;
  for (size_t i = 0; i < m.size(); ++i) {
    if (SampsonErrorSqPx(E, m, i) < thr_sq) idx.push_back(static_cast<int>(i));
  }
  return idx;
}

}  // namespace twoview
