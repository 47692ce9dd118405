// Input checks shared by the flow matchers.
#pragma once

#include <stdexcept>
#include <string>

#include <opencv2/core.hpp>

namespace twoview {

inline void CheckImagePair(const cv::Mat& a, const cv::Mat& b, const std::string& matcher) {
  if (a.empty() || b.empty() || a.size() != b.size()) {
    throw std::invalid_argument(matcher + ": images must be non-empty and of the same size");
  }
}

}  // namespace twoview
