// The pose path of the paper after matching: robust essential-matrix estimation (a registered
// minimal solver inside LO-RANSAC) -> pose from E with cheirality -> Ceres refinement, with
// degeneracy checks. Thresholds are in pixels.
#pragma once

#include <string>

#include "geometry/core/camera.h"
#include "geometry/core/types.h"
#include "geometry/pose/degeneracy.h"
#include "geometry/refine/refine_relative_pose.h"
#include "geometry/robust/ransac_options.h"
#include "geometry/util/options.h"

namespace twoview {

struct RelativePoseOptions {
  RansacOptions ransac;
  std::string solver = "stewenius";  // a name of EssentialSolvers()
  RefineOptions refine;
  DegeneracyOptions degeneracy;

  // Every field above, with flat keys (threshold_px, solver, refine_loss, min_inliers, ...).
  static const OptionTable<RelativePoseOptions>& Table();
};

// Estimates cam1_from_cam0 from pixel correspondences. Never throws on degenerate geometry
// (that is a status); throws std::invalid_argument on invalid input (sizes differ, NaN, bad
// intrinsics, an invalid option, naming its key). Fills timings_ms with "ransac", "refine",
// "degeneracy".
PoseResult EstimateRelativePose(const Camera& cam0, const Camera& cam1,
                                const Correspondences& matches,
                                const RelativePoseOptions& options = {});

}  // namespace twoview
