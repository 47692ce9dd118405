// Masks that select reliable matches from a dense flow (the paper's central study), and the
// sampling of the flow at the kept locations. The components are registered classes
// (learned/masks/mask_component.h); this file parses a spec and runs its chain.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "geometry/core/types.h"
#include "learned/flow/flow_matcher.h"
#include "learned/masks/mask_component.h"

namespace twoview {

// A mask spec such as "sift", "grid", "none", "sift+fb" with optional parameters
// (docs/matchers.md), e.g. "sift:max=2000+fb:tau=1.0+border:px=8": an optional source first
// ("none" is implied when absent), then filters applied left to right. Parse throws
// std::invalid_argument naming the spec when invalid.
struct MaskSpec {
  std::string text;                    // as given
  std::vector<SpecParams> components;  // parsed, in order (the implied source not included)
  std::vector<std::shared_ptr<const MaskComponent>> stages;  // source first (implied one too)
  static MaskSpec Parse(const std::string& text);
};

// What a mask needs from image 0 alone (a detector source), so a caller can compute it
// concurrently with the flow, e.g.
//   auto prep = std::async(std::launch::async, [&] { return PrepareMask(spec, image0); });
//   FlowField flow = matcher->Compute(image0, image1);
//   PreparedMask p = prep.get(); context.prepared = &p;
struct PreparedMask {
  bool has_locations = false;  // true when the spec's source needs only image 0
  Vec2List locations;          // the source's locations, as ApplyMask would detect them
};
PreparedMask PrepareMask(const MaskSpec& spec, const cv::Mat& image0);

struct MaskResult {
  Vec2List locations;         // kept locations in image 0 (pixels, may be sub-pixel)
  std::vector<double> score;  // per location, higher = more reliable (for PROSAC), may be empty
  int num_candidates = 0;     // before masking: every pixel of the flow (W x H)
  std::string parameters;     // resolved parameters for result files
  // Number of locations left after each component, e.g. {{"sift", 2000}, {"fb", 1432}}.
  std::vector<std::pair<std::string, int>> kept_after;
  int num_kept() const { return static_cast<int>(locations.size()); }
};

// `score` is the matcher's confidence at each kept location when the flow has one, else
// 1 / (1 + forward-backward error) when an fb component ran, else empty.
MaskResult ApplyMask(const MaskSpec& spec, const FlowField& flow, const MaskContext& context);

// Samples the flow bilinearly at `locations`; drops locations whose flow is unknown (NaN)
// or lands outside image 1. Keeps `score` aligned as confidence.
Correspondences SampleFlow(const FlowField& flow, const MaskResult& mask);

}  // namespace twoview
