// Relative pose from an essential matrix: the four decompositions (R1|R2) x (+t|-t) and the
// cheirality test that picks the one with most points in front of both cameras.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "geometry/core/types.h"

namespace twoview {

// The four candidate poses of E (x1^T E x0 = 0), unit t. Order: (R1,t), (R1,-t), (R2,t), (R2,-t).
std::array<RelativePose, 4> DecomposeEssential(const Eigen::Matrix3d& E);

// Number of the indexed matches (all when `idx` is empty) triangulated in front of both cameras.
int CountInFront(const RelativePose& pose, const std::vector<Eigen::Vector2d>& x0n,
                 const std::vector<Eigen::Vector2d>& x1n, const std::vector<int>& idx);

// Picks the decomposition with the most points in front of both cameras; returns that count
// through *num_in_front (optional).
RelativePose PoseFromEssential(const Eigen::Matrix3d& E, const std::vector<Eigen::Vector2d>& x0n,
                               const std::vector<Eigen::Vector2d>& x1n, const std::vector<int>& idx,
                               int* num_in_front = nullptr);

// The pose of a fundamental matrix between normalized points (x1n^T F x0n = 0): that of the
// nearest essential matrix, by cheirality on the matches flagged in `inliers` (one per match).
RelativePose PoseFromFundamental(const Eigen::Matrix3d& F, const std::vector<Eigen::Vector2d>& x0n,
                                 const std::vector<Eigen::Vector2d>& x1n,
                                 const std::vector<char>& inliers);

}  // namespace twoview
