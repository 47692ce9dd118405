// PolishOptions' keys (the refinement's loss keys come from RefineOptions::Table()).
#include "geometry/refine/polish_pose.h"
#include "geometry/util/options.h"

namespace twoview {

const OptionTable<PolishOptions>& PolishOptions::Table() {
  using O = PolishOptions;
  static const OptionTable<O> table =
      OptionTable<O>()
          .Add("refine_translation", &O::refine_translation, "polish the translation direction too")
          .Add("gate_px", &O::gate_px, "first round: matches within this Sampson error", Positive())
          .Add("final_gate_px", &O::final_gate_px, "second round: gate around the polished pose",
               Positive())
          .Add("min_matches", &O::min_matches, "fewest matches within the gate", AtLeast(1))
          .Add("min_observability", &O::min_observability,
               "rotation only: eigenvalue ratio of the directions refined", InRange(0, 1))
          .Add("max_iterations", &O::max_iterations, "rotation only: Gauss-Newton steps per round",
               PositiveInt());
  return table;
}

}  // namespace twoview
