// Seven-point fundamental matrix (Hartley & Zisserman, Multiple View Geometry, 11.1.2).
#pragma once

#include <vector>

#include <Eigen/Core>

namespace twoview {

// Fundamental matrices F with x1[i]^T F x0[i] = 0 (homogeneous [x; 1]) for the seven
// correspondences, in pixels or normalized coordinates alike: Hartley normalisation is done
// inside. Appends the real solutions of det F = 0 on the two-dimensional null space (at most
// 3, rank 2, unit Frobenius norm, all entries finite) to *Fs and returns how many. Degenerate
// input (points on a plane, coincident points) gives some F of the family or none, never NaN.
int SevenPointFundamental(const Eigen::Vector2d x0[7], const Eigen::Vector2d x1[7],
                          std::vector<Eigen::Matrix3d>* Fs);

}  // namespace twoview
