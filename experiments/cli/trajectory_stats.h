// evo-style statistics of `twoview eval-trajectory`, next to the KITTI devkit numbers:
//   ATE: |p_gt - (s R p_est + t)| per associated pose after Umeyama alignment (as evo_ape);
//   RPE: E_i = inv(inv(G_i) G_{i+d}) inv(P_i) P_{i+d} over associated pose pairs d frames apart
//        (as evo_rpe, delta in frames, all pairs), translation |t_E| in metres (the estimate
//        scaled by the alignment's scale) and rotation angle(R_E) in degrees.
// Each as {rmse, mean, median, std, min, max, count} (std: population, as numpy's).
#pragma once

#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "geometry/trajectory/trajectory_metrics.h"

namespace twoview::cli {

nlohmann::json ErrorStatsJson(std::vector<double> errors);

// Associated (gt, est) index pairs: TUM by timestamps (max_dt), KITTI by equal frame index.
std::vector<std::pair<size_t, size_t>> AssociatedPoses(const Trajectory& gt, const Trajectory& est,
                                                       bool tum, double max_dt);

// {"ate": stats (metres), "rpe": {"delta_frames", "translation_m": stats, "rotation_deg": stats}}.
nlohmann::json EvoStyleErrors(const Trajectory& gt, const Trajectory& est,
                              const std::vector<std::pair<size_t, size_t>>& pairs,
                              TrajectoryAlignment alignment, int delta_frames);

}  // namespace twoview::cli
