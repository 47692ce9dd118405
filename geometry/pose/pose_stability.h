// How firmly the matches determine an estimated pose: the pose estimated again on random
// subsamples of 80 % of the matches (the delete-d jackknife). The deviations of the
// subsamples' estimates from the full estimate, scaled by sqrt(k / (n - k)) = 2, estimate
// the full estimate's own error. A pose that a few lucky inliers carry (a dozen matches on
// one wall, wrong matches that happen to lie on their epipolar lines) moves by tens of
// degrees from one subsample to the next; a pose the matches determine moves by a fraction
// of a degree. The refinement's covariance cannot tell these apart: it is computed at the
// estimate, from the same inliers, and is as tight for a confident wrong pose.
#pragma once

#include <vector>

#include "geometry/core/normalized_matches.h"
#include "geometry/core/types.h"
#include "geometry/refine/refine_relative_pose.h"
#include "geometry/robust/ransac_options.h"
#include "geometry/solvers/essential_solver.h"
#include "geometry/util/options.h"

namespace twoview {

struct StabilityOptions {
  // Subsamples; 0 = no check. Off for the bare estimator, where it would cost ten times the
  // estimate; the pose pipeline (PosePipelineOptions) runs it with 10.
  int resamples = 0;
  double max_spread_deg = 10;  // spread above this: the pose is not determined
  // Threads the subsamples run on (not an option of the table: the caller's thread budget;
  // the pose pipeline passes its own). The spread does not depend on it.
  int threads = 1;

  static const OptionTable<StabilityOptions>& Table();
};

// The spread in degrees: twice the median over `resamples` random 80 % subsamples of the
// matches of max(rotation angle, translation-direction angle) between the pose estimated on
// the subsample (RANSAC with the same options and seeds derived from ransac.seed, pose by
// cheirality, the same refinement) and the nearest of `poses` (the estimate, plus for a planar scene the
// homography's decompositions, which the five-point solver cannot tell apart); a subsample
// where RANSAC finds no model counts 180, and the spread is at most 180.
// `confidence`: empty or the matches' confidences (PROSAC on the subsamples as on the full set).
double PoseSpreadDeg(const NormalizedMatches& m, const std::vector<double>& confidence,
                     const std::vector<RelativePose>& poses,
                     const RansacOptions& ransac, const RefineOptions& refine,
                     const EssentialSolverEntry& solver, int resamples, int threads = 1);

}  // namespace twoview
