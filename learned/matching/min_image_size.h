// The smallest images a matcher can take, checked before it runs: OpenCV's matchers fail on
// small images in ways a caller cannot catch cleanly. Each matcher states its minimum in its
// registry entry (FlowMatcherEntry / SparseMatcherEntry::min_side).
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "geometry/util/input_limits.h"

namespace twoview {

// Smallest width and height `matcher_spec` (a flow or sparse matcher spec) accepts: its entry's
// min_side (kMinImageSide for an unknown name, which fails later with its own message).
int MinImageSide(const std::string& matcher_spec);

// Throws InputError(image_what, ...) naming the matcher when `size` is below its minimum.
// `image_what` names the image ("image0 a.png"); `note` is appended to the size ("after
// `max_size` 8") when the image was resized.
void CheckImageSizeForMatcher(const cv::Size& size, const std::string& image_what,
                              const std::string& matcher_spec, const std::string& note = "");

}  // namespace twoview
