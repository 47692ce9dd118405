// One-sided transfer error of a homography between normalized points, in pixels of image 1.
#pragma once

#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "geometry/core/normalized_matches.h"

namespace twoview {

// Squared transfer error |x1 - H x0| in pixels^2 of image 1 (H in normalized coordinates).
inline double TransferErrorSqPx(const Eigen::Matrix3d& H, const NormalizedMatches& m, size_t i) {
  const Eigen::Vector3d p = H * Eigen::Vector3d(m.x0[i].x(), m.x0[i].y(), 1.0);
  if (!(std::abs(p.z()) > 0)) return std::numeric_limits<double>::infinity();
  const double dx = (p.x() / p.z() - m.x1[i].x()), dy = (p.y() / p.z() - m.x1[i].y());
  return dx * dx / m.inv_fx1_sq + dy * dy / m.inv_fy1_sq;
}

}  // namespace twoview
