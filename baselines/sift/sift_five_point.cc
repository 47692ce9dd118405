#include "baselines/sift/sift_five_point.h"

#include "geometry/pose/estimate_relative_pose.h"
#include "geometry/util/timer.h"
#include "learned/sparse/sparse_matcher.h"

namespace twoview {

PoseResult RunSiftFivePoint(const BaselineInput& input, bool mutual) {
  if (input.image0.empty() || input.image1.empty())
    throw std::invalid_argument("baseline input: image0/image1 are empty");
  auto matcher = MakeSparseMatcher(mutual ? "sift-mutual" : "sift");
  std::map<std::string, double> counts;
  Stopwatch t0;
  const Correspondences matches = matcher->Match(input.image0, input.image1, &counts);
  const double match_ms = t0.ElapsedMs();
  PoseResult result = EstimateRelativePose(input.camera0, input.camera1, matches, input.estimator);
  result.timings_ms["match"] = match_ms;
  for (const auto& [k, v] : counts) result.counts[k] = v;
  if (!result.counts.count("raw_matches")) result.counts["raw_matches"] = matches.size();
  result.counts["matches"] = static_cast<double>(matches.size());
  result.counts["inliers"] = result.num_inliers;
  return result;
}

TWOVIEW_REGISTER(Baselines(), (BaselineEntry{"sift-5pt", "SIFT matching + our five-point LO-RANSAC",
                                             [](const BaselineInput& in) {
                                               return RunSiftFivePoint(in, false);
                                             }}))
TWOVIEW_REGISTER(Baselines(),
                 (BaselineEntry{
                     "sift-mutual-5pt", "mutual SIFT matching + our five-point LO-RANSAC",
                     [](const BaselineInput& in) { return RunSiftFivePoint(in, true); }}))

}  // namespace twoview
