// The matching stage of the pose pipeline in one call: a dense flow + mask, or a sparse
// matcher. The pipeline and the baselines that run on "our matches" both use it, so they
// estimate from exactly the same correspondences.
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include <opencv2/core.hpp>

#include "geometry/core/types.h"

namespace twoview {

class FlowMatcher;
class SparseMatcher;

struct MatchingOutput {
  Correspondences matches;
  Correspondences dense_matches;  // MatchingOptions::dense_mask's, else empty
  std::map<std::string, double>
      timings_ms;  // "matcher", "mask" (and "flow_backward", "locations" when concurrent)
  std::map<std::string, double> counts;  // mask_candidates, mask_kept, matches, fb_pass_fraction,
                                         // fallback, fallback_matches...
  std::string matcher_name, matcher_parameters;
  std::string mask, mask_parameters;  // "-" for sparse matchers
};

// How the forward flow, the backward flow of an `fb` filter and an image-0 location source
// (sift, dog) are laid out on the thread budget (bench_pipeline measures each):
//   kSerial:     one after the other on the calling thread (OpenCV's pool inside each);
//   kConcurrent: backward flow (then the locations) on a second thread beside the forward flow;
//   kDetectBeside: only the location detection beside the forward flow, the backward after it;
//   kAuto:       kConcurrent (kSerial with a budget of one thread). On an otherwise idle 2-core
//   machine it was the fastest at
//                640x480 (13-14 % less wall time than kSerial) and at 1600 px (2 %); on a
//                machine busy with other work it was within 2 % of kSerial
//                (docs/results.md, "Pose: the thread budget").
enum class MatchSchedule { kAuto, kSerial, kConcurrent, kDetectBeside };

struct MatchingOptions {
  int threads = 0;  // OpenCV's pool during the call (ScopedThreadBudget); 0 = as set (the cores)
  MatchSchedule schedule = MatchSchedule::kAuto;
  // Dense matchers: "none", or "lk[:...]" to refine the sampled matches by Lucas-Kanade
  // started at the flow (learned/matching/lk_refine.h).
  std::string refine = "none";
  // The flow matcher of the `fb` check's backward flow; empty = the forward matcher; "auto" =
  // dis-fast when the forward matcher is DIS medium (`dis`, `dis-medium`), else the forward one.
  // The plain defaults here (no LK, same backward matcher) keep the baselines that run on
  // "our matches" as they were; the pose pipeline's default backward matcher is "auto".
  std::string backward_matcher;
  // Dense matchers: a second mask (e.g. "grid+fb") sampled from the same flows into
  // MatchingOutput::dense_matches, for a dense pose refinement; empty = none.
  std::string dense_mask;
  // Dense matchers: a sparse matcher spec (e.g. "sift-mutual") whose matches replace the
  // flow's when the flow has lost the motion, i.e. fewer than `fallback_below` of the mask's
  // locations pass its `fb` check (motion beyond what the flow follows: the pass rate is
  // 0.15-0.77 on adjacent real frames and mostly under 0.1 where DIS loses track,
  // docs/results.md). The Lucas-Kanade step and `dense_mask` are then skipped. Needs `fb` in
  // the mask; empty = never.
  std::string sparse_fallback;
  double fallback_below = 0.25;
  // A dense flow or sparse matches given by the caller (arrays: learned/flow/array_flow.h,
  // learned/sparse/array_matches.h) in place of the matcher `matcher_spec` names, which is then
  // ignored. A given flow runs as a precomputed file's matcher does: never duplicated, its own
  // backward flow unless `backward_matcher` names one. Not owned; at most one of the two.
  FlowMatcher* flow = nullptr;
  SparseMatcher* sparse = nullptr;
};

// Throws std::invalid_argument for an unknown matcher, mask or refine spec.
// (`matcher_spec` is ignored when options.flow or options.sparse is set.)
MatchingOutput ComputeMatches(const cv::Mat& image0, const cv::Mat& image1,
                              const std::string& matcher_spec, const std::string& mask_spec,
                              uint64_t seed, const MatchingOptions& options = {});

}  // namespace twoview
