#include "experiments/studies/study_trajectory.h"

#include <algorithm>
#include <optional>
#include <stdexcept>

#include "experiments/io/pose_json.h"
#include "geometry/trajectory/trajectory_chain.h"

namespace twoview {

Trajectory ChainStudyResults(const std::vector<nlohmann::json>& lines, const std::string& dataset,
                             const std::string& method, bool use_times) {
  std::vector<const nlohmann::json*> chain;
  for (const auto& l : lines)
    if (l.value("dataset", "") == dataset && l.value("method", "") == method) chain.push_back(&l);
  const std::string what = "results of dataset '" + dataset + "', method '" + method + "'";
  if (chain.empty()) throw std::invalid_argument("no " + what);
  for (const auto* l : chain) {
    if (!l->contains("frame0") || !l->contains("frame1"))
      throw std::invalid_argument(what + ": pair " + l->value("pair", "?") +
                                  " has no frame indices (not a sequence dataset)");
    if (!l->contains("gt_baseline"))
      throw std::invalid_argument(what + ": pair " + l->value("pair", "?") + " has no gt_baseline");
  }
  std::sort(chain.begin(), chain.end(), [](const auto* a, const auto* b) {
    return (*a)["frame0"].template get<int>() < (*b)["frame0"].template get<int>();
  });
  std::vector<std::optional<RelativePose>> poses;
  std::vector<double> scales;
  Trajectory traj;
  const bool times = use_times && chain.front()->contains("stamp0");
  auto stamp = [&](const nlohmann::json& l, int k) {
    return times ? l[k ? "stamp1" : "stamp0"].get<double>()
                 : l[k ? "frame1" : "frame0"].get<double>();
  };
  traj.stamps.push_back(stamp(*chain.front(), 0));
  for (size_t k = 0; k < chain.size(); ++k) {
    const nlohmann::json& l = *chain[k];
    if (k > 0 && l["frame0"].get<int>() != (*chain[k - 1])["frame1"].get<int>())
      throw std::invalid_argument(what + ": the chain breaks at frame " +
                                  std::to_string(l["frame0"].get<int>()) +
                                  " (pairs must link frame1 of one to frame0 of the next)");
    const bool ok = l.value("status", "") == "ok" && l.contains("cam1_from_cam0");
    poses.push_back(ok ? std::optional<RelativePose>(PoseFromJson(l["cam1_from_cam0"], what))
                       : std::nullopt);
    scales.push_back(l["gt_baseline"].get<double>());
    traj.stamps.push_back(stamp(l, 1));
  }
  traj.world_from_cam = ChainRelativePoses(poses, scales);
  return traj;
}

}  // namespace twoview
