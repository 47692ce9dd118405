// Hartley's normalisation for the fundamental-matrix solvers (Hartley, PAMI 1997).
#pragma once

#include <Eigen/Core>

namespace twoview {

// The similarity T with T [x; 1] moving the points' centroid to the origin and their mean
// distance from it to sqrt(2); with `weights` (one per point, may be null) both are weighted.
// Returns a pure translation (scale 1) when the points coincide or the weights sum to zero.
Eigen::Matrix3d HartleyNormalization(const Eigen::Vector2d* x, int n,
                                     const double* weights = nullptr);

}  // namespace twoview
