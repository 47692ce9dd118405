// Downsampling of an image pair with the intrinsics following.
#pragma once

#include <opencv2/core.hpp>

#include "geometry/core/camera.h"

namespace twoview {

// Downsamples both images (INTER_AREA) so the longer side of image 0 is at most max_size
// (0 = keep) and scales the intrinsics with them; sets the cameras' width and height to the
// result. Returns the scale (new width / old width). Images of equal size expected.
double DownsampleToMaxSize(int max_size, cv::Mat* image0, cv::Mat* image1, Camera* camera0,
                           Camera* camera1);

}  // namespace twoview
