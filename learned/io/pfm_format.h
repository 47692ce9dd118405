// Portable float maps (.pfm), shared by the flow and depth readers: "PF" (3 channels) or
// "Pf" (1 channel), width, height, scale (negative = little endian), one whitespace byte,
// then rows bottom to top. Header numbers are bounded and every size is checked before the
// data is touched (geometry/util/input_limits.h).
#pragma once

#include <string>

#include <opencv2/core.hpp>

namespace twoview {

// CV_32FC1 ("Pf") or CV_32FC3 ("PF"), top row first. Throws InputError(what, ...) when the
// header is malformed or the data is shorter or longer than the header says.
cv::Mat DecodePfm(const std::string& bytes, const std::string& what);

// CV_32FC1 or CV_32FC3 as little-endian .pfm bytes.
std::string EncodePfm(const cv::Mat& image);

}  // namespace twoview
