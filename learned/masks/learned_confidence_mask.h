// The `learned` mask component (docs/matchers.md): keeps the candidate locations whose learned
// probability of a flow error under 1 px (learned/masks/learned_confidence.h) is above `tau`,
// or the `top` k most probable; `model=PATH` picks the TorchScript model (default: the shipped
// data/models/confidence_dis.pt). A filter like `fb`: `learned:top=2000`, `sift+learned`,
// `grid+learned:tau=0.7`. Needs the backward flow (MaskContext::backward, else computed
// with MaskContext::matcher) and both images.
#pragma once

#include <string>
#include <vector>

#include "learned/masks/match_mask.h"

namespace twoview {

struct LearnedMaskOptions {
  double tau = 0.5;   // keep probabilities above tau ...
  int top = 0;        // ... or, when > 0, the `top` most probable
  std::string model;  // TorchScript model; "" = the shipped data/models/confidence_dis.pt
  static const OptionTable<LearnedMaskOptions>& Table();
};

// The options of a `learned` spec; throws std::invalid_argument naming the component when a
// key or value is wrong, libtorch is missing or the model is not a readable file.
LearnedMaskOptions LearnedMaskOptionsOf(const SpecParams& component);
// e.g. "learned:top=2000,model=/path/confidence_dis.pt".
std::string ResolvedLearnedMask(const LearnedMaskOptions& options);

// Keep flags for `points` (locations in image 0, aligned with the result) and, when
// `probability` is given, each point's probability (bilinear in the probability map).
std::vector<char> LearnedMaskKeep(const LearnedMaskOptions& options, const FlowField& flow,
                                  const MaskContext& context, const Vec2List& points,
                                  std::vector<float>* probability = nullptr);

}  // namespace twoview
