#include "baselines/baseline.h"

#include "geometry/util/timer.h"

namespace twoview {

Registry<BaselineEntry>& Baselines() {
  static Registry<BaselineEntry> registry("baseline");
  return registry;
}

std::vector<std::string> BaselineNames() { return Baselines().Names(); }

PoseResult RunBaseline(const std::string& name, const BaselineInput& input) {
  const BaselineEntry& entry = Baselines().Get(name, "baseline");
  const Stopwatch watch;
  PoseResult result = entry.run(input);
  result.timings_ms["total"] = watch.ElapsedMs();
  return result;
}

}  // namespace twoview
