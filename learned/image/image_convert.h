// Pixel-format conversions shared by the matchers, masks and depth estimators.
#pragma once

#include <opencv2/core.hpp>

namespace twoview {

// 8-bit grayscale / BGR copies of an 8-bit BGR(A) or grayscale image (the input itself when it
// already has that format). Throws std::invalid_argument for other depths.
cv::Mat ToGray8(const cv::Mat& image);
cv::Mat ToBgr8(const cv::Mat& image);

// CV_32FC1 gray in [0, 255] from an 8-bit BGR(A) or grayscale image.
cv::Mat ToGrayFloat(const cv::Mat& image);

}  // namespace twoview
