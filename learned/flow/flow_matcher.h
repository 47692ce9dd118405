// Dense correspondence interface: the flow of image 0 -> image 1 (pixel (x, y) of image 0
// moves to (x + u, y + v) in image 1), optionally with a per-pixel confidence.
#pragma once

#include <memory>
#include <string>

#include <opencv2/core.hpp>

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

// Creates a matcher from its command-line spec, e.g. "dis", "dis-fast", "deepflow",
// "file:flow.flo", "torchscript:model.pt" (full list and parameters: docs/matchers.md).
// Throws std::invalid_argument for an unknown spec.
std::unique_ptr<FlowMatcher> MakeFlowMatcher(const std::string& spec);
// True when `spec` names a dense flow matcher (as opposed to a sparse one like "sift").
bool IsFlowMatcherSpec(const std::string& spec);

}  // namespace twoview
