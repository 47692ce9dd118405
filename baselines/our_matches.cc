#include "baselines/our_matches.h"

#include <chrono>
#include <stdexcept>

#include "learned/flow_matcher.h"
#include "learned/match_mask.h"
#include "learned/sparse_matcher.h"

namespace twoview {
namespace {
double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

Correspondences ComputeOurMatches(const BaselineInput& input,
                                  std::map<std::string, double>* timings_ms,
                                  std::map<std::string, double>* counts) {
  if (input.image0.empty() || input.image1.empty())
    throw std::invalid_argument("baseline input: image0/image1 are empty");
  std::map<std::string, double> local_timings, local_counts;
  if (!timings_ms) timings_ms = &local_timings;
  if (!counts) counts = &local_counts;

  if (IsSparseMatcherSpec(input.matcher)) {
    auto matcher = MakeSparseMatcher(input.matcher);
    const auto t0 = std::chrono::steady_clock::now();
    Correspondences m = matcher->Match(input.image0, input.image1, counts);
    (*timings_ms)["match"] = MsSince(t0);
    (*counts)["matches"] = static_cast<double>(m.size());
    return m;
  }
  const MaskSpec mask_spec = MaskSpec::Parse(input.mask);
  auto matcher = MakeFlowMatcher(input.matcher);
  auto t0 = std::chrono::steady_clock::now();
  const FlowField flow = matcher->Compute(input.image0, input.image1);
  (*timings_ms)["match"] = MsSince(t0);
  t0 = std::chrono::steady_clock::now();
  MaskContext context;
  context.image0 = &input.image0;
  context.image1 = &input.image1;
  context.matcher = matcher.get();
  context.seed = input.estimator.ransac.seed;
  const MaskResult mask = ApplyMask(mask_spec, flow, context);
  Correspondences m = SampleFlow(flow, mask);
  (*timings_ms)["mask"] = MsSince(t0);
  (*counts)["mask_candidates"] = mask.num_candidates;
  (*counts)["mask_kept"] = static_cast<double>(mask.locations.size());
  (*counts)["matches"] = static_cast<double>(m.size());
  return m;
}

}  // namespace twoview
