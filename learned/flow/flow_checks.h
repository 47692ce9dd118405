// Input checks shared by the flow matchers.
#pragma once

#include <stdexcept>
#include <string>

#include <opencv2/core.hpp>

#include "learned/matching/min_image_size.h"

namespace twoview {

inline void CheckImagePair(const cv::Mat& a, const cv::Mat& b, const std::string& matcher) {
  if (a.empty() || b.empty() || a.size() != b.size()) {
    throw std::invalid_argument(matcher + ": images must be non-empty and of the same size");
  }
  // Every caller of the library, not only the CLI: OpenCV's flows crash or allocate without
  // bound below their minimum (learned/matching/min_image_size.h).
  CheckImageSizeForMatcher(a.size(), matcher + ": image 0", matcher);
}

}  // namespace twoview
