// The matching stage of the pose pipeline in one call: a dense flow + mask, or a sparse
// matcher. The pipeline and the baselines that run on "our matches" both use it, so they
// estimate from exactly the same correspondences.
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include <opencv2/core.hpp>

#include "geometry/core/types.h"

namespace twoview {

struct MatchingOutput {
  Correspondences matches;
  std::map<std::string, double> timings_ms;  // "matcher", "mask"
  std::map<std::string, double> counts;      // mask_candidates, mask_kept, matches, keypoints...
  std::string matcher_name, matcher_parameters;
  std::string mask, mask_parameters;          // "-" for sparse matchers
};

// Throws std::invalid_argument for an unknown matcher or mask spec.
MatchingOutput ComputeMatches(const cv::Mat& image0, const cv::Mat& image1, const std::string& matcher_spec,
                              const std::string& mask_spec, uint64_t seed);

}  // namespace twoview
