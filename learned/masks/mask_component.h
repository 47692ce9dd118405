// A mask is a chain of components written "source+filter+filter..." (docs/matchers.md): a
// source picks candidate locations in image 0 (sift, grid, none, ...), each filter keeps some
// of them (fb, confidence, random, border, ...). Every component is one class in its own file
// that registers itself:
//
//   class GridMask : public MaskComponent { ... };
//   TWOVIEW_REGISTER(MaskComponents(), (MaskEntry{"grid", "every stride-th pixel", true,
//                                                  [](const SpecParams& s) { return ...; }}))
//
// after which "grid:stride=4+fb" works in the CLI, studies, docs and Python alike.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "geometry/core/types.h"
#include "geometry/util/registry.h"
#include "geometry/util/spec_params.h"
#include "learned/flow/flow_matcher.h"

namespace twoview {

struct PreparedMask;

// What a mask may use besides the forward flow.
struct MaskContext {
  const cv::Mat* image0 = nullptr;  // 8-bit, for detectors
  const cv::Mat* image1 = nullptr;  // for a backward flow when the mask needs it
  FlowMatcher* matcher = nullptr;   // to compute the backward flow (fb)
  uint64_t seed = 0;
  const FlowField* backward = nullptr;     // precomputed flow 1 -> 0; else fb uses `matcher`
  const PreparedMask* prepared = nullptr;  // from PrepareMask(spec, *image0), optional
};

// Locations in source order with, once a forward-backward filter ran, their error.
struct MaskCandidates {
  Vec2List p;
  std::vector<float> fb_error;  // empty until fb ran, then aligned with p

  size_t size() const { return p.size(); }
  // Keeps the entries whose flag is set, in order.
  void Keep(const std::vector<char>& keep);
};

class MaskComponent {
 public:
  virtual ~MaskComponent() = default;
  // The component with every parameter, e.g. "sift:max=2000,response=0" (result files).
  virtual std::string Resolved() const = 0;

  // Sources: candidate locations for a flow of the given size.
  virtual Vec2List Locations(const FlowField& flow, const MaskContext& context) const;
  // Sources whose locations depend on image 0 alone (detectors) say so, so a pipeline can
  // compute them beside the flow (PrepareMask).
  virtual bool NeedsOnlyImage0() const { return false; }
  virtual Vec2List LocationsFromImage(const cv::Mat& image0) const;

  // Filters: keep some candidates.
  virtual void Filter(const FlowField& flow, const MaskContext& context, MaskCandidates* c) const;
};

struct MaskEntry {
  std::string name;
  std::string help;
  bool is_source = false;
  std::function<std::unique_ptr<MaskComponent>(const SpecParams&)> make;
  // Checks the flow against the backward flow: the matching stage computes that flow for it,
  // and the share of locations it keeps tells whether the flow lost the motion (the sparse
  // fallback, learned/matching/compute_matches.h).
  bool checks_backward = false;
};

Registry<MaskEntry>& MaskComponents();

// Options of a mask component from its spec, errors prefixed "mask component '<spec>'".
template <class T>
T MaskOptions(const SpecParams& spec) {
  return SpecOptions(T::Table(), spec, "mask component");
}

}  // namespace twoview
