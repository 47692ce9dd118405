// Normalized eight-point fundamental matrix, optionally weighted (for the local optimisation
// of a robust estimator, e.g. IRLS weights).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "geometry/core/types.h"

namespace twoview {

// F with x1[i]^T F x0[i] ~ 0 in the least-squares sense over n >= 8 correspondences (pixels
// or normalized coordinates; Hartley normalisation, weighted, is done inside): the smallest
// eigenvector of the 9x9 matrix sum_i w_i a_i a_i^T, made rank 2 by zeroing its smallest
// singular value, unit Frobenius norm. `weights` empty means all ones. Returns false when
// fewer than 8 points have a positive weight or the result is not finite. Throws
// std::invalid_argument when x0, x1 and weights differ in size or a weight is negative or
// not finite. Linear in n: usable on every inlier set of a RANSAC.
bool EightPointFundamental(const Vec2List& x0, const Vec2List& x1,
                           const std::vector<double>& weights, Eigen::Matrix3d* F);

}  // namespace twoview
