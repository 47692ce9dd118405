#include "geometry/solvers/hartley_normalization.h"

#include <cmath>

namespace twoview {

Eigen::Matrix3d HartleyNormalization(const Eigen::Vector2d* x, int n, const double* weights) {
  double wsum = 0;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (int i = 0; i < n; ++i) {
    const double w = weights ? weights[i] : 1.0;
    centroid += w * x[i];
    wsum += w;
  }
  Eigen::Matrix3d T = Eigen::Matrix3d::Identity();
  if (!(wsum > 0)) return T;
  centroid /= wsum;
  double mean_distance = 0;
  for (int i = 0; i < n; ++i) {
    mean_distance += (weights ? weights[i] : 1.0) * (x[i] - centroid).norm();
  }
  mean_distance /= wsum;
  const bool spread = mean_distance > 0 && std::isfinite(mean_distance);
  const double s = spread ? M_SQRT2 / mean_distance : 1.0;
  T << s, 0, -s * centroid.x(), 0, s, -s * centroid.y(), 0, 0, 1;
  return T;
}

}  // namespace twoview
