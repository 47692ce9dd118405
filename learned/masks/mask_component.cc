#include "learned/masks/mask_component.h"

#include <stdexcept>

namespace twoview {

Registry<MaskEntry>& MaskComponents() {
  static Registry<MaskEntry> registry("mask");
  return registry;
}

void MaskCandidates::Keep(const std::vector<char>& keep) {
  size_t j = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    if (!keep[i]) continue;
    p[j] = p[i];
    if (!fb_error.empty()) fb_error[j] = fb_error[i];
    ++j;
  }
  p.resize(j);
  if (!fb_error.empty()) fb_error.resize(j);
}

Vec2List MaskComponent::Locations(const FlowField&, const MaskContext&) const {
  throw std::logic_error("mask '" + Resolved() + "' is not a source");
}

Vec2List MaskComponent::LocationsFromImage(const cv::Mat&) const {
  throw std::logic_error("mask '" + Resolved() + "' does not detect locations");
}

void MaskComponent::Filter(const FlowField&, const MaskContext&, MaskCandidates*) const {
  throw std::logic_error("mask '" + Resolved() + "' is not a filter");
}

}  // namespace twoview
