// The matches our pipeline estimates from (dense flow + mask, or a sparse matcher), so that
// baselines can run their estimators on exactly the same input.
#pragma once

#include <map>
#include <string>

#include "baselines/baseline.h"
#include "geometry/core/types.h"

namespace twoview {

// Computes input.matcher (+ input.mask for dense matchers) on input.image0/1 as the pose
// pipeline does. Adds "match"/"mask" timings and "keypoints0"/"raw_matches"-style counts to
// the maps when not null. Throws std::invalid_argument for an unknown matcher or mask spec.
Correspondences ComputeOurMatches(const BaselineInput& input,
                                  std::map<std::string, double>* timings_ms,
                                  std::map<std::string, double>* counts);

}  // namespace twoview
