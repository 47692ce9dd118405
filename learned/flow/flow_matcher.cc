#include "learned/flow/flow_matcher.h"

#include <stdexcept>

namespace twoview {
namespace {

const FlowMatcherEntry* EntryOf(const std::string& spec) {
  return FlowMatchers().Find(spec.substr(0, spec.find(':')));
}

}  // namespace

Registry<FlowMatcherEntry>& FlowMatchers() {
  static Registry<FlowMatcherEntry> registry("flow matcher");
  return registry;
}

std::unique_ptr<FlowMatcher> MakeFlowMatcher(const std::string& spec) {
  const FlowMatcherEntry* entry = EntryOf(spec);
  if (!entry) {
    throw std::invalid_argument(FlowMatchers().Unknown(spec));
  }
  if (!entry->takes_path) return entry->make(ParseSpecParams(spec, "matcher"));
  SpecParams p;
  p.name = entry->name;
  p.text = spec;
  const size_t colon = spec.find(':');
  p.argument = colon == std::string::npos ? "" : spec.substr(colon + 1);
  if (p.argument.empty()) throw std::invalid_argument("matcher '" + spec + "': empty path");
  return entry->make(p);
}

bool IsFlowMatcherSpec(const std::string& spec) { return EntryOf(spec) != nullptr; }

}  // namespace twoview
