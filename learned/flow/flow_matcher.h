// Dense correspondence interface: the flow of image 0 -> image 1 (pixel (x, y) of image 0
// moves to (x + u, y + v) in image 1), optionally with a per-pixel confidence.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "geometry/util/input_limits.h"
#include "geometry/util/registry.h"
#include "geometry/util/spec_params.h"

namespace twoview {

struct FlowField {
  cv::Mat flow;        // CV_32FC2, H x W; NaN marks unknown flow
  cv::Mat confidence;  // empty or CV_32FC1, H x W, higher = more reliable
};

class FlowMatcher {
 public:
  virtual ~FlowMatcher() = default;
  // Images are 8-bit BGR or grayscale of the same size (checked by the caller).
  virtual FlowField Compute(const cv::Mat& image0, const cv::Mat& image1) = 0;
  virtual std::string Name() const = 0;
  // Parameters as a flat "key=value,..." string for result files.
  virtual std::string Parameters() const { return ""; }
  // Flow of image 1 -> image 0 for the forward-backward check. By default Compute(image1,
  // image0); matchers that cannot recompute (precomputed files) override it.
  virtual FlowField ComputeBackward(const cv::Mat& image0, const cv::Mat& image1) {
    return Compute(image1, image0);
  }
};

// A registered flow matcher. Specs read "name[:key=value,...]", or "name:PATH" for entries
// that take a path (precomputed files, TorchScript models): the path is spec.argument and may
// hold ',' and '='. A matcher is one file that registers itself:
//   TWOVIEW_REGISTER(FlowMatchers(), (FlowMatcherEntry{"my-flow", "what it is", false, Make}))
struct FlowMatcherEntry {
  std::string name;
  std::string help;
  bool takes_path = false;
  std::function<std::unique_ptr<FlowMatcher>(const SpecParams&)> make;
  // The smallest width and height it takes (checked before it runs: below it some OpenCV
  // matchers crash or allocate without bound).
  int min_side = kMinImageSide;
  // The matcher of the forward-backward check's backward flow when that is "auto" and this
  // matcher is named without parameters; "" = this matcher itself.
  std::string auto_backward;
};
Registry<FlowMatcherEntry>& FlowMatchers();

// Creates a matcher from its spec, e.g. "dis", "dis-fast", "deepflow", "file:flow.flo",
// "torchscript:model.pt" (full list: FlowMatchers(), docs/matchers.md). Throws
// std::invalid_argument for an unknown spec or a bad parameter.
std::unique_ptr<FlowMatcher> MakeFlowMatcher(const std::string& spec);
// True when `spec` names a dense flow matcher (as opposed to a sparse one like "sift").
bool IsFlowMatcherSpec(const std::string& spec);

// Options of a matcher from its spec, errors prefixed "matcher '<spec>'".
template <class T>
T MatcherOptions(const SpecParams& spec) {
  return SpecOptions(T::Table(), spec, "matcher");
}

}  // namespace twoview
