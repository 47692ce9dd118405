#include "learned/matching/min_image_size.h"

#include "geometry/util/input_error.h"

namespace twoview {

int MinImageSide(const std::string& matcher_spec) {
  const std::string name = matcher_spec.substr(0, matcher_spec.find(':'));
  // Margins over the measured failures: RLOF ran out of a 3 GiB limit up to 38x38 and
  // worked from 40x40; PCAFlow corrupted the heap at 62x62 and ran clean from 64 px a side.
  if (name == "pcaflow") return 64;
  if (name == "rlof") return 48;
  // DIS segfaults on wide, flat images: fewer than 32 rows (16 for the medium preset) with
  // 100 or more columns (12 rows from 40 columns); it ran clean from 32 rows at any width.
  if (name == "dis" || name == "dis-fast" || name == "dis-ultrafast" || name == "dis-medium")
    return 32;
  return kMinImageSide;
}

void CheckImageSizeForMatcher(const cv::Size& size, const std::string& image_what,
                              const std::string& matcher_spec, const std::string& note) {
  const int min_side = MinImageSide(matcher_spec);
  if (size.width >= min_side && size.height >= min_side) return;
  throw InputError(image_what, "image is " + std::to_string(size.width) + "x" +
                                   std::to_string(size.height) + (note.empty() ? "" : " " + note) +
                                   ", matcher '" + matcher_spec + "' needs at least " +
                                   std::to_string(min_side) + " px a side");
}

}  // namespace twoview
