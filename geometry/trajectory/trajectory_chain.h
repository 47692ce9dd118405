// Chaining pairwise relative poses of a sequence into a trajectory. Two-view poses have a unit
// translation, so each pair's scale comes from elsewhere: the paper takes it from the ground
// truth for KITTI VO (ConsecutiveBaselines).
#pragma once

#include <optional>
#include <vector>

#include "geometry/core/types.h"
#include "geometry/trajectory/trajectory_io.h"

namespace twoview {

// cam_b_from_cam_a of two world_from_cam poses (translation in world units, not unit).
RelativePose RelativePoseBetween(const Eigen::Matrix4d& world_from_a,
                                 const Eigen::Matrix4d& world_from_b);

// |t| of each consecutive pair (k, k+1) of a trajectory: size() - 1 values.
std::vector<double> ConsecutiveBaselines(const PoseList& world_from_cam);

// world_from_cam of frames 0..n (world = camera 0) from n relative poses
// cam_{k+1}_from_cam_k whose translation direction is scaled to scales[k]. A missing pose
// (failed pair) repeats the previous motion (constant velocity; identity rotation and zero
// motion for the first pair) so that the chain goes on. Throws std::invalid_argument when
// the sizes differ or a scale is negative or not finite.
PoseList ChainRelativePoses(const std::vector<std::optional<RelativePose>>& cam_next_from_cam,
                            const std::vector<double>& scales);

}  // namespace twoview
