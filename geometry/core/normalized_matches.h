// Correspondences in normalized image coordinates (z = 1) plus the per-axis pixel scales that
// turn normalized residuals into pixels: the data every estimator of two calibrated views
// works on.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "geometry/core/camera.h"

namespace twoview {

struct NormalizedMatches {
  std::vector<Eigen::Vector2d> x0, x1;    // normalized image coordinates (z = 1)
  double inv_fx0_sq = 1, inv_fy0_sq = 1;  // 1 / f^2 of camera 0
  double inv_fx1_sq = 1, inv_fy1_sq = 1;  // 1 / f^2 of camera 1
  size_t size() const { return x0.size(); }
};

NormalizedMatches NormalizeMatches(const Camera& cam0, const Camera& cam1,
                                   const std::vector<Eigen::Vector2d>& px0,
                                   const std::vector<Eigen::Vector2d>& px1);

}  // namespace twoview
