// Refinement of flow matches at their locations by pyramidal Lucas-Kanade (OpenCV), started
// at the flow: the flow field is smoothed over a patch and across scales, while LK aligns the
// window around each keypoint exactly; a round trip back to image 0 checks each result.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "geometry/core/types.h"

namespace twoview {

struct LkRefineOptions {
  int window = 21;  // LK window side (pixels)
  int levels = 2;   // pyramid levels above the image (the start is already close)
  // Drop a match whose backward LK returns farther than this (pixels); 0 = no check. Off by
  // default: after the fb check it changed no result (docs/studies/refine_matches.yaml) and
  // doubles the cost.
  double round_trip = 0;
  // Drop a match that LK moved farther than this from the flow (pixels): the two estimates
  // disagree by more than the 1 px the fb check and RANSAC allow, so neither is trusted;
  // 0 = no check (docs/studies/lk_agreement.yaml).
  double max_shift = 1;
};

// Parses "none" (returns false) or "lk[:window=W,levels=L,round_trip=T]"; throws
// std::invalid_argument naming `what` and the spec when invalid.
bool ParseLkRefineSpec(const std::string& spec, const std::string& what, LkRefineOptions* options);

// Moves matches.x1 to LK's estimate and drops the matches LK loses or whose round trip fails;
// confidence stays aligned. Images are 8-bit, BGR or gray, of one size.
void RefineMatchesLk(const cv::Mat& image0, const cv::Mat& image1, const LkRefineOptions& options,
                     Correspondences* matches);

}  // namespace twoview
