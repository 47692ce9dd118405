#include "learned/matching/compute_matches.h"

#include <future>

#include "learned/flow/flow_matcher.h"
#include "learned/masks/match_mask.h"
#include "learned/sparse/sparse_matcher.h"
#include "geometry/util/timer.h"

namespace twoview {
namespace {


}  // namespace

MatchingOutput ComputeMatches(const cv::Mat& image0, const cv::Mat& image1, const std::string& matcher_spec,
                              const std::string& mask_spec, uint64_t seed) {
  MatchingOutput out;
  if (IsSparseMatcherSpec(matcher_spec)) {
    auto matcher = MakeSparseMatcher(matcher_spec);
    Stopwatch t0;
    out.matches = matcher->Match(image0, image1, &out.counts);
    out.timings_ms["matcher"] = t0.ElapsedMs();
    out.matcher_name = matcher->Name();
    out.matcher_parameters = matcher->Parameters();
    out.mask = out.mask_parameters = "-";
  } else {
    auto matcher = MakeFlowMatcher(matcher_spec);
    const MaskSpec spec = MaskSpec::Parse(mask_spec);
    // The SIFT detection of a `sift` mask needs only image 0: run it beside the flow.
    auto prepared = std::async(std::launch::async, [&] { return PrepareMask(spec, image0); });
    Stopwatch t0;
    FlowField flow;
    try {
      flow = matcher->Compute(image0, image1);
    } catch (...) {
      prepared.wait();
      throw;
    }
    out.timings_ms["matcher"] = t0.ElapsedMs();
    t0.Restart();
    const PreparedMask prep = prepared.get();
    MaskContext context;
    context.image0 = &image0;
    context.image1 = &image1;
    context.matcher = matcher.get();
    context.seed = seed;
    context.prepared = &prep;
    const MaskResult kept = ApplyMask(spec, flow, context);
    out.matches = SampleFlow(flow, kept);
    out.timings_ms["mask"] = t0.ElapsedMs();
    out.counts["mask_candidates"] = kept.num_candidates;
    out.counts["mask_kept"] = kept.num_kept();
    for (const auto& [name, n] : kept.kept_after) out.counts["kept_after_" + name] = n;
    out.matcher_name = matcher->Name();
    out.matcher_parameters = matcher->Parameters();
    out.mask = spec.text;
    out.mask_parameters = kept.parameters;
  }
  out.counts["matches"] = static_cast<double>(out.matches.size());
  return out;
}

}  // namespace twoview
