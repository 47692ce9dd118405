// TrajectoryEvalOptions' keys: the flags of `twoview eval-trajectory` and the keyword arguments
// of twoview.eval_trajectory. "align" and "step" are the flags' older names.
#include "geometry/trajectory/trajectory_metrics.h"
#include "geometry/util/options.h"

namespace twoview {

const OptionTable<TrajectoryEvalOptions>& TrajectoryEvalOptions::Table() {
  using O = TrajectoryEvalOptions;
  static const OptionTable<O> table =
      OptionTable<O>()
          .AddChoice("alignment", &O::alignment,
                     {{"none", TrajectoryAlignment::kNone},
                      {"scale", TrajectoryAlignment::kScale},
                      {"6dof", TrajectoryAlignment::kSe3},
                      {"7dof", TrajectoryAlignment::kSim3}},
                     "Umeyama alignment of the estimate to the ground truth")
          .Alias("align")
          .Add("step_frames", &O::step_frames, "a segment starts every N ground-truth frames",
               AtLeast(1))
          .Alias("step")
          .Add("max_dt", &O::max_dt, "TUM association: largest |t_gt - t_est| (seconds)",
               Positive());
  return table;
}

}  // namespace twoview
