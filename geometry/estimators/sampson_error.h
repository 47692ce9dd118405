// Sampson error of an essential matrix measured in pixels: the first-order distance of a
// pixel correspondence to the epipolar manifold of F = K1^-T E K0^-1, evaluated from
// normalized points (the gradient terms are rescaled by the focal lengths per axis).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "geometry/core/normalized_matches.h"

namespace twoview {

// Squared Sampson error in pixels^2 of match i.
inline double SampsonErrorSqPx(const Eigen::Matrix3d& E, const NormalizedMatches& m, size_t i) {
  const double u0 = m.x0[i].x(), v0 = m.x0[i].y(), u1 = m.x1[i].x(), v1 = m.x1[i].y();
  // E x0 and E^T x1 (first two components) and x1^T E x0.
  const double a0 = E(0, 0) * u0 + E(0, 1) * v0 + E(0, 2);
  const double a1 = E(1, 0) * u0 + E(1, 1) * v0 + E(1, 2);
  const double a2 = E(2, 0) * u0 + E(2, 1) * v0 + E(2, 2);
  const double b0 = E(0, 0) * u1 + E(1, 0) * v1 + E(2, 0);
  const double b1 = E(0, 1) * u1 + E(1, 1) * v1 + E(2, 1);
  const double r = u1 * a0 + v1 * a1 + a2;
  const double den = a0 * a0 * m.inv_fx1_sq + a1 * a1 * m.inv_fy1_sq + b0 * b0 * m.inv_fx0_sq +
                     b1 * b1 * m.inv_fy0_sq;
  return den > 0 ? r * r / den : 0.0;
}

// Squared Sampson errors (pixels^2) of all matches.
void SampsonErrorsSqPx(const Eigen::Matrix3d& E, const NormalizedMatches& m,
                       std::vector<double>* errors_sq);

// Indices of the matches whose Sampson error is below thr_px.
std::vector<int> IndicesBelow(const Eigen::Matrix3d& E, const NormalizedMatches& m, double thr_px);

}  // namespace twoview
