#include "baselines/baseline.h"

#include <chrono>
#include <functional>
#include <stdexcept>
#include <utility>

#include "baselines/colmap/colmap_mapper.h"
#include "baselines/colmap/colmap_on_our_matches.h"
#include "baselines/colmap/colmap_two_view.h"
#include "baselines/opencv/opencv_essential.h"
#include "baselines/sift/sift_five_point.h"

namespace twoview {
namespace {

using BaselineFn = std::function<PoseResult(const BaselineInput&)>;

const std::vector<std::pair<std::string, BaselineFn>>& Registry() {
  static const std::vector<std::pair<std::string, BaselineFn>> registry = {
      {"colmap-two-view", RunColmapTwoView},
      {"colmap-mapper", RunColmapMapper},
      {"colmap-on-our-matches", RunColmapOnOurMatches},
      {"sift-5pt", [](const BaselineInput& in) { return RunSiftFivePoint(in, false); }},
      {"sift-mutual-5pt", [](const BaselineInput& in) { return RunSiftFivePoint(in, true); }},
      {"opencv-ransac",
       [](const BaselineInput& in) { return RunOpenCvBaseline(in, OpenCvEssentialMethod::kRansac); }},
      {"opencv-lmeds",
       [](const BaselineInput& in) { return RunOpenCvBaseline(in, OpenCvEssentialMethod::kLmeds); }},
      {"opencv-magsac",
       [](const BaselineInput& in) { return RunOpenCvBaseline(in, OpenCvEssentialMethod::kMagsac); }},
      {"opencv-accurate",
       [](const BaselineInput& in) {
         return RunOpenCvBaseline(in, OpenCvEssentialMethod::kAccurate);
       }},
  };
  return registry;
}

}  // namespace

std::vector<std::string> BaselineNames() {
  std::vector<std::string> names;
  for (const auto& entry : Registry()) names.push_back(entry.first);
  return names;
}

PoseResult RunBaseline(const std::string& name, const BaselineInput& input) {
  for (const auto& [entry_name, fn] : Registry()) {
    if (entry_name != name) continue;
    const auto t0 = std::chrono::steady_clock::now();
    PoseResult result = fn(input);
    result.timings_ms["total"] =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return result;
  }
  std::string known;
  for (const auto& n : BaselineNames()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("--baseline: unknown baseline '" + name + "' (known: " + known + ")");
}

}  // namespace twoview
