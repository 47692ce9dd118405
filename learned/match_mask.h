// Masks that select reliable matches from a dense flow (the paper's central study), and the
// sampling of the flow at the kept locations.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "geometry/types.h"
#include "learned/flow_matcher.h"

namespace twoview {

// Parses a mask spec such as "sift", "grid", "none", "sift+fb" with optional parameters
// (documented in docs/); throws std::invalid_argument naming the spec when invalid.
struct MaskSpec {
  std::string text;  // as given
  static MaskSpec Parse(const std::string& text);
};

struct MaskContext {
  const cv::Mat* image0 = nullptr;    // 8-bit, for SIFT detection
  const cv::Mat* image1 = nullptr;    // for a backward flow when the mask needs it
  FlowMatcher* matcher = nullptr;     // to compute the backward flow (fb)
  uint64_t seed = 0;
};

struct MaskResult {
  Vec2List locations;             // kept locations in image 0 (pixels, may be sub-pixel)
  std::vector<double> score;      // per location, higher = more reliable (for PROSAC), may be empty
  int num_candidates = 0;         // before masking
  std::string parameters;         // resolved parameters for result files
};

MaskResult ApplyMask(const MaskSpec& spec, const FlowField& flow, const MaskContext& context);

// Samples the flow bilinearly at `locations`; drops locations whose flow is unknown (NaN)
// or lands outside image 1. Keeps `score` aligned as confidence.
Correspondences SampleFlow(const FlowField& flow, const MaskResult& mask);

}  // namespace twoview
