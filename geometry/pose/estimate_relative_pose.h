// The pose path of the paper after matching: robust essential-matrix estimation (a registered
// minimal solver inside LO-RANSAC) -> pose from E with cheirality -> Ceres refinement, with
// degeneracy checks. Thresholds are in pixels.
#pragma once

#include <string>

#include "geometry/core/camera.h"
#include "geometry/core/types.h"
#include "geometry/pose/relative_pose_options.h"

namespace twoview {

// Estimates cam1_from_cam0 from pixel correspondences. Never throws on degenerate geometry
// (that is a status); throws std::invalid_argument on invalid input (sizes differ, NaN, bad
// intrinsics, an invalid option, naming its key). Fills timings_ms with "ransac", "refine",
// "degeneracy".
PoseResult EstimateRelativePose(const Camera& cam0, const Camera& cam1,
                                const Correspondences& matches,
                                const RelativePoseOptions& options = {});

}  // namespace twoview
