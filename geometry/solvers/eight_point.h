// Eight-point essential matrix: the weighted linear solve used by local optimisation, and
// OpenGV's eight-point for reference. Registered as the solver "eight-point" (8 points).
#pragma once

#include <vector>

#include <Eigen/Core>
#include <opengv/types.hpp>

namespace twoview {

// Weighted eight-point on normalized image points (z = 1): the smallest eigenvector of the
// 9x9 normal matrix sum w_i a_i a_i^T, projected onto the essential manifold (singular values
// 1, 1, 0). `weights` empty means all ones, else one per entry of `idx`. Needs >= 8 points;
// returns false otherwise or when the system is degenerate. Linear in n (about 40 us for
// 2000 points), so usable for local optimisation.
bool EightPointWeighted(const std::vector<Eigen::Vector2d>& x0n,
                        const std::vector<Eigen::Vector2d>& x1n, const std::vector<int>& idx,
                        const std::vector<double>& weights, Eigen::Matrix3d* E);

// OpenGV's eight-point over the indexed bearing vectors (kept for reference; it takes an SVD of
// the full n x 9 system, 34 ms for 2000 points here, too slow inside RANSAC).
Eigen::Matrix3d EightPointOpenGV(const opengv::bearingVectors_t& f0,
                                 const opengv::bearingVectors_t& f1, const std::vector<int>& idx);

}  // namespace twoview
