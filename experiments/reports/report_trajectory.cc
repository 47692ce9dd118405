#include "experiments/reports/report_trajectory.h"

#include <algorithm>
#include <map>
#include <optional>
#include <stdexcept>

#include "experiments/io/pose_json.h"
#include "experiments/studies/study_trajectory.h"
#include "geometry/trajectory/trajectory_chain.h"
#include "geometry/trajectory/trajectory_metrics.h"

namespace twoview {

Trajectory ChainStudyGroundTruth(const std::vector<nlohmann::json>& lines,
                                 const std::string& dataset, const std::string& method) {
  std::vector<const nlohmann::json*> chain;
  for (const auto& l : lines)
    if (l.value("dataset", "") == dataset && l.value("method", "") == method) chain.push_back(&l);
  for (const auto* l : chain)
    if (!l->contains("frame0") || !l->contains("gt_cam1_from_cam0") || !l->contains("gt_baseline"))
      return {};
  std::sort(chain.begin(), chain.end(), [](const auto* a, const auto* b) {
    return (*a)["frame0"].template get<int>() < (*b)["frame0"].template get<int>();
  });
  Trajectory gt;
  if (chain.empty()) return gt;
  std::vector<std::optional<RelativePose>> poses;
  std::vector<double> scales;
  gt.stamps.push_back((*chain.front())["frame0"].get<double>());
  for (const auto* l : chain) {
    poses.push_back(
        PoseFromJson((*l)["gt_cam1_from_cam0"], "ground truth of " + l->value("pair", "?")));
    scales.push_back((*l)["gt_baseline"].get<double>());
    gt.stamps.push_back((*l)["frame1"].get<double>());
  }
  gt.world_from_cam = ChainRelativePoses(poses, scales);
  return gt;
}

void AddTrajectoryErrors(const std::vector<nlohmann::json>& lines,
                         const std::vector<std::string>& group_by,
                         std::vector<GroupSummary>* groups) {
  std::map<std::vector<std::string>, std::vector<nlohmann::json>> by_key;
  for (const auto& l : lines) {
    std::vector<std::string> key;
    for (const std::string& f : group_by) key.push_back(GroupField(l, f));
    by_key[key].push_back(l);
  }
  for (GroupSummary& g : *groups) {
    const auto it = by_key.find(g.key);
    if (g.reported || it == by_key.end()) continue;
    const std::vector<nlohmann::json>& group = it->second;
    const std::string dataset = GroupField(group.front(), "dataset"),
                      method = GroupField(group.front(), "method");
    bool one_chain = true;
    for (const auto& l : group)
      one_chain =
          one_chain && GroupField(l, "dataset") == dataset && GroupField(l, "method") == method;
    if (!one_chain) continue;
    try {
      const Trajectory gt = ChainStudyGroundTruth(group, dataset, method);
      if (gt.empty()) continue;
      const Trajectory est = ChainStudyResults(group, dataset, method, false);
      const TrajectoryErrors e = EvaluateKittiTrajectory(gt, est, TrajectoryEvalOptions());
      if (e.num_segments == 0) continue;  // shorter than the shortest segment (100 m)
      g.values["terr"] = e.t_err_percent;
      g.values["rerr"] = e.r_err_deg_per_100m;
    } catch (const std::invalid_argument&) {
      // Not a chain of consecutive pairs (no frames, a gap): no VO errors for this group.
    }
  }
}

}  // namespace twoview
