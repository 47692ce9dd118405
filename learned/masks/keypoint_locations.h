// Keypoint *locations* for the SIFT mask (detection only, no descriptors).
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "geometry/core/types.h"

namespace twoview {

// cv::SIFT detection on the grayscale image; keypoints at the same location (SIFT emits one
// per dominant orientation) count once; those with response < min_response are dropped; the
// `max_keypoints` strongest by response are kept (0 = all), strongest first.
// `responses` (optional) receives the response of each returned location.
Vec2List DetectSiftLocations(const cv::Mat& image, int max_keypoints, double min_response,
                             std::vector<float>* responses = nullptr);

}  // namespace twoview
