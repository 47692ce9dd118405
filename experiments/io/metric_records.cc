#include "experiments/io/metric_records.h"

namespace twoview {

nlohmann::json TrajectoryErrorsToJson(const TrajectoryErrors& e, TrajectoryAlignment alignment) {
  // No segment (a trajectory shorter than the shortest length): the segment errors are null.
  const auto segment = [&](double v) { return e.num_segments ? nlohmann::json(v) : nullptr; };
  return {{"alignment", ToString(alignment)},
          {"num_segments", e.num_segments},
          {"t_err_percent", segment(e.t_err_percent)},
          {"r_err_deg_per_100m", segment(e.r_err_deg_per_100m)},
          {"ate_rmse_m", e.ate_rmse_m},
          {"num_matched", e.num_matched},
          {"alignment_scale", e.alignment_scale}};
}

}  // namespace twoview
