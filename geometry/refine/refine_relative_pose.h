// Ceres refinement of cam1_from_cam0 on SO(3) x S^2: rotation as an Eigen quaternion on
// EigenQuaternionManifold, unit translation on SphereManifold<3>, one Sampson residual (in
// pixels) per match under a robust loss whose scale is in pixels.
#pragma once

#include <vector>

#include "geometry/core/normalized_matches.h"
#include "geometry/core/types.h"
#include "geometry/util/even_subset.h"
#include "geometry/util/options.h"

namespace twoview {

enum class RobustLoss { kNone, kHuber, kCauchy };

struct RefineOptions {
  bool enabled = true;
  RobustLoss loss = RobustLoss::kCauchy;
  double loss_scale_px = 1.0;
  // Refinement uses the matches within threshold_factor * RANSAC threshold (a looser set
  // than RANSAC's inliers; refining on the tight set biases the result).
  double threshold_factor = 3.0;
  int max_iterations = 50;
  // At most this many matches (evenly spread over the looser set) enter the refinement; dense
  // matchers give 10^5 matches whose extra precision is far below their systematic errors.
  // 0 = no limit.
  int max_matches = 20000;
  // false: the translation direction stays fixed and only the rotation is refined.
  bool refine_translation = true;

  static const OptionTable<RefineOptions>& Table();
};

struct RefineSummary {
  double initial_cost = 0, final_cost = 0;  // Ceres costs (robustified, px^2 / 2)
  int iterations = 0;
  bool usable = false;  // Ceres returned a usable solution
};

// The refinement's robust loss at s = r^2 (r in pixels), Ceres' convention: rho[0] = rho(s),
// rho[1] = rho'(s), rho[2] = rho''(s); the identity (s, 1, 0) for no loss.
void EvaluateRefineLoss(const RefineOptions& options, double s, double rho[3]);

// Refines *pose (unit t) over the matches `idx` of `m`. Returns false (pose untouched) when
// there are too few matches or Ceres fails.
bool RefineRelativePose(const NormalizedMatches& m, const std::vector<int>& idx,
                        const RefineOptions& options, RelativePose* pose,
                        RefineSummary* summary = nullptr);

}  // namespace twoview
