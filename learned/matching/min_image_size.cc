#include "learned/matching/min_image_size.h"

#include "geometry/util/input_error.h"
#include "learned/flow/flow_matcher.h"
#include "learned/sparse/sparse_matcher.h"

namespace twoview {

int MinImageSide(const std::string& matcher_spec) {
  const std::string name = matcher_spec.substr(0, matcher_spec.find(':'));
  if (const FlowMatcherEntry* e = FlowMatchers().Find(name)) return e->min_side;
  if (const SparseMatcherEntry* e = SparseMatchers().Find(name)) return e->min_side;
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
