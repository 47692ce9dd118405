// Ceres refinement of cam1_from_cam0 on SO(3) x S^2: rotation as an Eigen quaternion on
// EigenQuaternionManifold, unit translation on SphereManifold<3>, one Sampson residual (in
// pixels) per match under a robust loss whose scale is in pixels.
#pragma once

#include <vector>

#include "geometry/pose/estimate_relative_pose.h"
#include "geometry/estimators/sampson_error.h"
#include "geometry/core/types.h"

namespace twoview {

struct RefineSummary {
  double initial_cost = 0, final_cost = 0;  // Ceres costs (robustified, px^2 / 2)
  int iterations = 0;
  bool usable = false;  // Ceres returned a usable solution
};

// At most `max_count` of `idx`, evenly spaced (deterministic, keeps the spatial spread of
// raster-ordered dense matches); max_count <= 0 keeps all. Picks the refinement set.
std::vector<int> EvenSubset(std::vector<int> idx, int max_count);

// Refines *pose (unit t) over the matches `idx` of `m`. Returns false (pose untouched) when
// there are too few matches or Ceres fails.
bool RefineRelativePose(const NormalizedMatches& m, const std::vector<int>& idx,
                        const RefineOptions& options, RelativePose* pose,
                        RefineSummary* summary = nullptr);

}  // namespace twoview
