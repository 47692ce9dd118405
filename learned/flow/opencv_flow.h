// OpenCV's classical dense optical flows behind the FlowMatcher interface:
//   dis | dis-medium | dis-fast | dis-ultrafast   cv::DISOpticalFlow presets (grayscale)
//   deepflow                                     cv::optflow DeepFlow (grayscale)
//   rlof                                         cv::optflow dense RLOF (colour)
//   pcaflow                                      cv::optflow PCAFlow (grayscale)
//   farneback                                    cv::calcOpticalFlowFarneback (grayscale)
// Parameters and their defaults are documented in docs/matchers.md.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "learned/flow/flow_matcher.h"
#include "geometry/util/spec_params.h"

namespace twoview {

// Names accepted by MakeOpenCvFlowMatcher.
const std::vector<std::string>& OpenCvFlowNames();
// Returns nullptr when `spec.name` is not an OpenCV flow; throws std::invalid_argument on a
// bad parameter.
std::unique_ptr<FlowMatcher> MakeOpenCvFlowMatcher(const SpecParams& spec);

// 8-bit grayscale / BGR copies of an 8-bit BGR or grayscale image (shared by the matchers).
cv::Mat ToGray8(const cv::Mat& image);
cv::Mat ToBgr8(const cv::Mat& image);

}  // namespace twoview
