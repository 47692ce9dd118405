// KITTI VO columns of report tables (terr, rerr): the consecutive pairs of each (dataset,
// method) group of a sequence dataset chained into a trajectory with the ground-truth scale of
// each pair (the paper's KITTI VO protocol, ChainStudyResults), the ground truth chained from
// the same lines' gt_cam1_from_cam0 and gt_baseline, then the devkit metric with the 7-DoF
// alignment (geometry/trajectory/trajectory_metrics.h).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/reports/report_table.h"
#include "geometry/trajectory/trajectory_io.h"

namespace twoview {

// Sets groups[i].values["terr"] and ["rerr"] for every group whose lines form one chain of
// one dataset and method with ground truth; other groups get no value ("-" in the table).
// `groups` must come from SummarizeResults(lines, group_by).
void AddTrajectoryErrors(const std::vector<nlohmann::json>& lines,
                         const std::vector<std::string>& group_by,
                         std::vector<GroupSummary>* groups);

// The ground-truth trajectory of the lines of `dataset` and `method` (frame indices as stamps,
// world = the first frame), or an empty one when a line lacks gt_cam1_from_cam0 or gt_baseline.
Trajectory ChainStudyGroundTruth(const std::vector<nlohmann::json>& lines,
                                 const std::string& dataset, const std::string& method);

}  // namespace twoview
