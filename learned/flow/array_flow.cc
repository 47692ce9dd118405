#include "learned/flow/array_flow.h"

#include <stdexcept>
#include <string>

namespace twoview {
namespace {

std::string SizeText(const cv::Size& s) {
  return std::to_string(s.width) + "x" + std::to_string(s.height);
}

class ArrayFlow : public FlowMatcher {
 public:
  ArrayFlow(FlowField forward, FlowField backward)
      : forward_(std::move(forward)), backward_(std::move(backward)) {
    if (forward_.flow.type() != CV_32FC2)
      throw std::invalid_argument("flow: expected H x W x 2 float32 values");
    if (!backward_.flow.empty() && backward_.flow.type() != CV_32FC2)
      throw std::invalid_argument("backward_flow: expected H x W x 2 float32 values");
    if (!backward_.flow.empty() && backward_.flow.size() != forward_.flow.size())
      throw std::invalid_argument("backward_flow: size " + SizeText(backward_.flow.size()) +
                                  " differs from the flow's (" + SizeText(forward_.flow.size()) +
                                  ")");
    if (!forward_.confidence.empty() && (forward_.confidence.type() != CV_32FC1 ||
                                         forward_.confidence.size() != forward_.flow.size()))
      throw std::invalid_argument(
          "flow_confidence: expected H x W float32 values of the flow's size (" +
          SizeText(forward_.flow.size()) + ")");
  }
  FlowField Compute(const cv::Mat& image0, const cv::Mat&) override {
    Check(forward_, "flow", image0.size());
    return forward_;
  }
  FlowField ComputeBackward(const cv::Mat& image0, const cv::Mat&) override {
    if (backward_.flow.empty())
      throw std::invalid_argument(
          "backward_flow: the forward-backward check of the mask needs the backward flow (image 1 "
          "-> image 0); give `backward_flow`, or a `backward_matcher` to compute it");
    Check(backward_, "backward_flow", image0.size());
    return backward_;
  }
  std::string Name() const override { return "arrays"; }
  std::string Parameters() const override {
    return "size=" + SizeText(forward_.flow.size()) +
           ",backward=" + (backward_.flow.empty() ? "no" : "yes") +
           ",confidence=" + (forward_.confidence.empty() ? "no" : "yes");
  }

 private:
  static void Check(const FlowField& f, const std::string& what, const cv::Size& image_size) {
    if (!image_size.empty() && f.flow.size() != image_size)
      throw std::invalid_argument(what + ": size " + SizeText(f.flow.size()) +
                                  " differs from the images' (" + SizeText(image_size) +
                                  "; after `max_size` the flow must have the working size)");
  }
  FlowField forward_, backward_;
};

}  // namespace

std::unique_ptr<FlowMatcher> MakeArrayFlowMatcher(FlowField forward, FlowField backward) {
  return std::make_unique<ArrayFlow>(std::move(forward), std::move(backward));
}

}  // namespace twoview
