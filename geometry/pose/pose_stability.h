// How firmly the matches determine an estimated pose: the pose estimated again on random
// subsamples of 80 % of the matches (the delete-d jackknife). The deviations of the
// subsamples' estimates from the full estimate, scaled by sqrt(k / (n - k)) = 2, estimate
// the full estimate's own error. A pose that a few lucky inliers carry (a dozen matches on
// one wall, wrong matches that happen to lie on their epipolar lines) moves by tens of
// degrees from one subsample to the next; a pose the matches determine moves by a fraction
// of a degree. The refinement's covariance cannot tell these apart: it is computed at the
// estimate, from the same inliers, and is as tight for a confident wrong pose.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "geometry/core/normalized_matches.h"
#include "geometry/core/types.h"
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

// Estimates the pose on a subsample of the matches (their confidences, empty or one per
// match) with RANSAC seed `seed`; false when it finds none.
using SubsampleEstimator = std::function<bool(const NormalizedMatches&, const std::vector<double>&,
                                              uint64_t, RelativePose*)>;

// The spread in degrees: twice the median over `resamples` random 80 % subsamples of the
// matches of max(rotation angle, translation-direction angle) between the pose `estimate`
// finds on the subsample and the nearest of `poses` (the estimate, plus for a planar scene
// the homography's decompositions, which the five-point solver cannot tell apart); a
// subsample where it finds none counts 180, and the spread is at most 180. The subsamples
// and their seeds follow from `seed` alone, whatever the number of threads.
double PoseSpreadDeg(const NormalizedMatches& m, const std::vector<double>& confidence,
                     const std::vector<RelativePose>& poses, uint64_t seed, int resamples,
                     int threads, const SubsampleEstimator& estimate);

}  // namespace twoview
