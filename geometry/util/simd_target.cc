#include "geometry/util/simd_target.h"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>

#include <hwy/targets.h>

namespace twoview {
namespace {

int64_t g_disabled = 0;  // what UseSimdTarget disabled (Highway keeps no getter)

// Compiled in and supported by this CPU, best first (Highway's better targets have the lower
// bits).
std::vector<int64_t> AvailableTargets() {
  hwy::DisableTargets(0);
  const int64_t supported = hwy::SupportedTargets();
  hwy::DisableTargets(g_disabled);
  std::vector<int64_t> targets;
  for (int64_t bits = HWY_TARGETS & supported; bits != 0; bits &= bits - 1)
    targets.push_back(bits & ~(bits - 1));
  return targets;
}

}  // namespace

std::vector<std::string> SimdTargets() {
  std::vector<std::string> names;
  for (const int64_t t : AvailableTargets()) names.push_back(hwy::TargetName(t));
  return names;
}

std::string ActiveSimdTarget() {
  const int64_t active = hwy::SupportedTargets() & HWY_TARGETS;
  return hwy::TargetName(active ? active & ~(active - 1) : HWY_STATIC_TARGET);
}

void UseSimdTarget(const std::string& name) {
  std::string wanted = name;
  std::transform(wanted.begin(), wanted.end(), wanted.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  const std::vector<int64_t> targets = AvailableTargets();
  std::string choices;
  for (const int64_t t : targets) {
    if (wanted == hwy::TargetName(t)) {
      g_disabled = t - 1;  // every better target
      hwy::DisableTargets(g_disabled);
      return;
    }
    choices += std::string(hwy::TargetName(t)) + ", ";
  }
  if (wanted.empty() || wanted == "BEST") {
    g_disabled = 0;
    hwy::DisableTargets(0);
    return;
  }
  throw std::invalid_argument("SIMD target '" + name +
                              "' is not available (this CPU and build: " + choices + "or best)");
}

void UseSimdTargetFromEnvironment() {
  if (const char* name = std::getenv("TWOVIEW_SIMD_TARGET")) UseSimdTarget(name);
}

}  // namespace twoview
