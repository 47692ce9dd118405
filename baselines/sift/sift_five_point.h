// The paper's "SIFT matches" row: SIFT matching with the ratio test (optionally a mutual
// check) + our five-point LO-RANSAC and refinement (EstimateRelativePose).
#pragma once

#include "baselines/baseline.h"
#include "geometry/core/types.h"

namespace twoview {

// `mutual` selects the sparse matcher "sift-mutual" instead of "sift".
PoseResult RunSiftFivePoint(const BaselineInput& input, bool mutual);

}  // namespace twoview
