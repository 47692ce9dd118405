// Input checks shared by the baseline estimators that run on given matches.
#pragma once

#include <optional>

#include "geometry/core/camera.h"
#include "geometry/core/types.h"
#include "geometry/pose/estimate_relative_pose.h"

namespace twoview {

// Throws std::invalid_argument on invalid intrinsics, mismatched match lists or a bad
// threshold. Returns the degenerate result to give back when there are too few matches to
// estimate from, otherwise nullopt.
std::optional<PoseResult> CheckEstimatorInput(const Camera& camera0, const Camera& camera1,
                                              const Correspondences& matches,
                                              const RelativePoseOptions& options);

}  // namespace twoview
