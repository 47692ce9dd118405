// COLMAP's geometric verification on OUR matches (the "colmap-on-our-matches" baseline):
// our dense matches (input.matcher + input.mask, or a sparse matcher) are written as
// keypoints into a fresh COLMAP database and imported with `colmap matches_importer
// --match_type raw`, which runs COLMAP's two-view verification (E / F / H RANSAC); (R, t) is
// then read back as in colmap-two-view. The controlled comparison of estimators: COLMAP's
// max_error is set to our threshold (options.ransac.threshold_px).
#pragma once

#include "baselines/baseline.h"
#include "geometry/core/types.h"

namespace twoview {

// Verifies given pixel matches with COLMAP; no images are needed, only the image sizes for
// COLMAP's camera table. Degenerate when fewer than options.degeneracy.min_matches.
PoseResult VerifyMatchesWithColmap(const Camera& camera0, const Camera& camera1, int width0,
                                   int height0, int width1, int height1,
                                   const Correspondences& matches,
                                   const RelativePoseOptions& options);

PoseResult RunColmapOnOurMatches(const BaselineInput& input);

}  // namespace twoview
