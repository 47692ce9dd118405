// The smallest images each matcher can take, checked before it runs: OpenCV's matchers fail
// on small images in ways a caller cannot catch cleanly (measured with OpenCV 4.6 on random
// and smooth images): DIS throws below 12 px a side and crashes on images of fewer than 32
// rows that are 100 or more columns wide, dense RLOF allocates without bound below 40 px
// (gigabytes for an 8x8 image), PCAFlow corrupts the heap at sizes up to 62x62, ORB throws
// on 1 px. Every other matcher gets a 12 px floor, below which no pose can be estimated.
#pragma once

#include <string>

#include <opencv2/core.hpp>

namespace twoview {

constexpr int kMinImageSide = 12;

// Smallest width and height `matcher_spec` (a flow or sparse matcher spec) accepts: 64 for
// pcaflow, 48 for rlof, 32 for the DIS presets, kMinImageSide for the others.
int MinImageSide(const std::string& matcher_spec);

// Throws InputError(image_what, ...) naming the matcher when `size` is below its minimum.
// `image_what` names the image ("--image0 a.png"); `note` is appended to the size ("after
// --max-size 8") when the image was resized.
void CheckImageSizeForMatcher(const cv::Size& size, const std::string& image_what,
                              const std::string& matcher_spec, const std::string& note = "");

}  // namespace twoview
