// Records of metrics that `twoview eval-trajectory` writes and Python's eval_trajectory returns
// (docs/schema/eval-trajectory.json). The pose errors are PoseErrorsToJson (pose_json.h), the
// depth metrics DepthEvaluationJson (studies/study_depth.h).
#pragma once

#include <nlohmann/json.hpp>

#include "geometry/trajectory/trajectory_metrics.h"

namespace twoview {

// {"alignment" (the mode), "num_segments", "t_err_percent", "r_err_deg_per_100m" (null without
//  a segment), "ate_rmse_m", "num_matched", "alignment_scale"}.
nlohmann::json TrajectoryErrorsToJson(const TrajectoryErrors& errors,
                                      TrajectoryAlignment alignment);

}  // namespace twoview
