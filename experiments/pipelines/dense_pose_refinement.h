// The pose pipeline's optional second stage: the RANSAC pose polished (R and the direction of
// t, geometry/refine/polish_pose.h) on forward-backward-consistent flow matches spread over the
// whole image, so that the few hundred keypoint matches are not the only evidence.
#pragma once

#include <string>

#include "geometry/core/camera.h"
#include "geometry/core/types.h"

namespace twoview {

// "none" or a mask spec for the dense matches (e.g. "grid+fb"); throws std::invalid_argument
// naming `what` when the spec is not a mask.
std::string CheckDenseRefineSpec(const std::string& spec);

// Replaces result->cam1_from_cam0 by the polished pose when the polish succeeds on `dense`;
// records what it did in result->counts / detail. No-op unless result->status is ok.
void RefinePoseOnDenseMatches(const Camera& cam0, const Camera& cam1, const Correspondences& dense,
                              PoseResult* result);

}  // namespace twoview
