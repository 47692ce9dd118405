// The poses of a homography between normalized points.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "geometry/core/normalized_matches.h"
#include "geometry/core/types.h"

namespace twoview {

// The (up to) four poses cam1_from_cam0 of a homography between normalized points,
// H ~ R + t n^T / d for the plane n^T X0 = d (Ma, Soatto, Kosecka, Sastry, "An Invitation to
// 3-D Vision", sec. 5.3.3), unit t; all four are returned, cheirality is the caller's test.
// The sign of H is fixed with the matches `idx` of `m` (x1^T H x0 > 0 for points in front).
std::vector<RelativePose> DecomposeHomography(const Eigen::Matrix3d& H, const NormalizedMatches& m,
                                              const std::vector<int>& idx);

}  // namespace twoview
