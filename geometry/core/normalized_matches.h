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

// Structure-of-arrays copy of the points x0[i], x1[i] with i = idx[k] (i = k where idx is null)
// for k < n, into u0, v0, u1, v1 (n entries each): what the vector kernels read.
void GatherCoordinates(const std::vector<Eigen::Vector2d>& x0,
                       const std::vector<Eigen::Vector2d>& x1, const int* idx, size_t n, double* u0,
                       double* v0, double* u1, double* v1);

}  // namespace twoview
