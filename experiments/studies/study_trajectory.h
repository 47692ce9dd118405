// Visual odometry from a study: the results of consecutive pairs of a sequence dataset (TUM,
// KITTI, Strecha adjacent pairs) chained into a trajectory, each pair scaled by its GT
// baseline (as the paper does for KITTI VO), for `twoview eval-trajectory --results`.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "geometry/trajectory/trajectory_io.h"

namespace twoview {

// Lines of `dataset` and `method` with frame0/frame1 must form one chain (frame1 of a pair =
// frame0 of the next, in frame order). A pair whose status is not "ok" repeats the previous
// motion (see ChainRelativePoses). Stamps are the frames' times when the lines have them
// (TUM) and `use_times`, else the frame indices (KITTI). Throws std::invalid_argument when
// there is no such line, a line lacks frames or gt_baseline, or the chain has a gap.
Trajectory ChainStudyResults(const std::vector<nlohmann::json>& lines, const std::string& dataset,
                             const std::string& method, bool use_times);

}  // namespace twoview
