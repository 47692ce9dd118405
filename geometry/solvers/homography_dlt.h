// Homography x1 ~ H x0 between normalized points by the normalized DLT (Hartley).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "geometry/core/normalized_matches.h"

namespace twoview {

// Normalized DLT homography over >= 4 indexed matches (unit Frobenius norm); false when
// degenerate.
bool FitHomography(const NormalizedMatches& m, const std::vector<int>& idx, Eigen::Matrix3d* H);

}  // namespace twoview
