#include "learned/matching/compute_matches.h"

#include <exception>
#include <future>
#include <memory>

#include "geometry/util/timer.h"
#include "learned/flow/flow_matcher.h"
#include "learned/masks/mask_component.h"
#include "learned/masks/match_mask.h"
#include "learned/matching/lk_refine.h"
#include "learned/matching/thread_budget.h"
#include "learned/sparse/sparse_matcher.h"

namespace twoview {
namespace {

bool ChecksBackward(const std::string& component) {
  const MaskEntry* e = MaskComponents().Find(component);
  return e && e->checks_backward;
}

bool HasBackwardCheck(const MaskSpec& spec) {
  for (const SpecParams& c : spec.components)
    if (ChecksBackward(c.name)) return true;
  return false;
}

// A second instance of the matcher for the backward flow: DIS and friends keep buffers in
// the instance, so one instance cannot run two flows at once. Matchers that take a path
// (files, TorchScript models) are not duplicated: a model loaded twice costs its memory twice.
bool CanDuplicate(const std::string& matcher_spec) {
  const FlowMatcherEntry* e = FlowMatchers().Find(matcher_spec.substr(0, matcher_spec.find(':')));
  return e && !e->takes_path;
}

// "auto": the matcher entry's auto_backward (DIS medium: DIS fast), else the matcher itself.
std::string ResolveBackward(const std::string& backward, const std::string& matcher_spec) {
  if (backward != "auto") return backward;
  const FlowMatcherEntry* e = FlowMatchers().Find(matcher_spec);  // named without parameters
  return e ? e->auto_backward : "";
}

MatchSchedule Resolve(const MatchingOptions& t, bool has_fb, bool can_duplicate) {
  MatchSchedule s = t.schedule;
  // The backward flow beside the forward one: fastest on an idle machine, within 2 % of
  // serial on a busy one (docs/results.md, "Pose: the thread budget").
  // With a budget of one thread (e.g. inside `study --jobs N`) nothing runs beside.
  if (s == MatchSchedule::kAuto)
    s = CurrentThreadBudget() > 1 ? MatchSchedule::kConcurrent : MatchSchedule::kSerial;
  if (s == MatchSchedule::kConcurrent && !(has_fb && can_duplicate))
    s = MatchSchedule::kDetectBeside;
  return s;
}

struct DenseStage {
  FlowField forward, backward;
  bool has_backward = false;
  PreparedMask prepared;
};

struct DenseJob {
  FlowMatcher* matcher;
  std::string backward_spec;  // empty: `matcher` computes the backward flow too
  const MaskSpec* spec;
  bool has_fb;
};

// Runs the flows and the location detection as `schedule` says. The side task's exceptions
// reach the caller after the forward flow finished (no thread is left running).
DenseStage RunDense(const DenseJob& job, const cv::Mat& image0, const cv::Mat& image1,
                    MatchSchedule schedule, std::map<std::string, double>* timings) {
  DenseStage d;
  std::unique_ptr<FlowMatcher> second;
  if (job.has_fb && !job.backward_spec.empty()) second = MakeFlowMatcher(job.backward_spec);
  const bool backward_beside = job.has_fb && schedule == MatchSchedule::kConcurrent;
  FlowMatcher* backward = second ? second.get() : job.matcher;
  double backward_ms = 0, locations_ms = 0;
  auto side_work = [&](bool with_backward, bool with_locations) {
    Stopwatch w;
    if (with_backward) {
      d.backward = backward->ComputeBackward(image0, image1);
      backward_ms = w.ElapsedMs();
      w.Restart();
    }
    if (with_locations) {
      d.prepared = PrepareMask(*job.spec, image0);
      locations_ms = w.ElapsedMs();
    }
  };
  Stopwatch t0;
  if (schedule == MatchSchedule::kSerial) {
    side_work(false, true);
    t0.Restart();
    d.forward = job.matcher->Compute(image0, image1);
    (*timings)["matcher"] = t0.ElapsedMs();
  } else {
    auto side = std::async(std::launch::async, side_work, backward_beside, true);
    try {
      d.forward = job.matcher->Compute(image0, image1);
    } catch (...) {
      side.wait();
      throw;
    }
    (*timings)["matcher"] = t0.ElapsedMs();
    side.get();
  }
  if (job.has_fb && !backward_beside) side_work(true, false);
  d.has_backward = job.has_fb;
  if (job.has_fb) (*timings)["flow_backward"] = backward_ms;
  if (d.prepared.has_locations) (*timings)["locations"] = locations_ms;
  return d;
}

// Of the locations reaching the (first) backward-checking component, the fraction it keeps;
// -1 without one.
double FbPassFraction(const MaskResult& kept) {
  for (size_t i = 1; i < kept.kept_after.size(); ++i)
    if (ChecksBackward(kept.kept_after[i].first))
      return kept.kept_after[i - 1].second > 0
                 ? double(kept.kept_after[i].second) / kept.kept_after[i - 1].second
                 : 0.0;
  return -1;
}

// Where the flow lost the motion, the few matches that pass its fb check are no more
// trustworthy than the rest: they agree by chance, often as one coherent wrong field (two TUM
// pairs 3 s apart gave 30 degree errors when they were kept beside the sparse matches,
// docs/results.md), so the sparse matcher's matches replace them.
void UseSparseMatches(const cv::Mat& image0, const cv::Mat& image1, const std::string& spec,
                      MatchingOutput* out) {
  Stopwatch t0;
  std::map<std::string, double> counts;
  out->counts["flow_matches"] = static_cast<double>(out->matches.size());
  out->matches = MakeSparseMatcher(spec)->Match(image0, image1, &counts);
  out->timings_ms["fallback_matcher"] = t0.ElapsedMs();
  for (const auto& [k, v] : counts) out->counts["fallback_" + k] = v;
  out->counts["fallback_matches"] = static_cast<double>(out->matches.size());
}

}  // namespace

MatchingOutput ComputeMatches(const cv::Mat& image0, const cv::Mat& image1,
                              const std::string& matcher_spec, const std::string& mask_spec,
                              uint64_t seed, const MatchingOptions& options) {
  const ScopedThreadBudget budget(options.threads);  // OpenCV's pool: the flows, LK, SIFT
  MatchingOutput out;
  if (options.flow && options.sparse)
    throw std::invalid_argument("matches: give a flow or sparse matches, not both");
  // A given matcher has no registry entry: its spec is empty below (no duplicate, no
  // "auto" backward matcher), as a file's spec finds none.
  const bool given = options.flow || options.sparse;
  const std::string spec_of_entry = given ? std::string() : matcher_spec;
  if (options.sparse || (!given && IsSparseMatcherSpec(matcher_spec))) {
    std::unique_ptr<SparseMatcher> made;
    SparseMatcher* matcher = options.sparse;
    if (!matcher) {
      made = MakeSparseMatcher(matcher_spec);
      matcher = made.get();
    }
    Stopwatch t0;
    out.matches = matcher->Match(image0, image1, &out.counts);
    out.timings_ms["matcher"] = t0.ElapsedMs();
    out.matcher_name = matcher->Name();
    out.matcher_parameters = matcher->Parameters();
    out.mask = out.mask_parameters = "-";
  } else {
    std::unique_ptr<FlowMatcher> made;
    FlowMatcher* matcher = options.flow;
    if (!matcher) {
      made = MakeFlowMatcher(matcher_spec);
      matcher = made.get();
    }
    const MaskSpec spec = MaskSpec::Parse(mask_spec);
    const bool has_fb = HasBackwardCheck(spec);
    std::string backward_spec = ResolveBackward(options.backward_matcher, spec_of_entry);
    // A concurrent backward flow needs an instance of its own.
    const MatchSchedule schedule = Resolve(
        options, has_fb, CanDuplicate(backward_spec.empty() ? spec_of_entry : backward_spec));
    if (schedule == MatchSchedule::kConcurrent && backward_spec.empty())
      backward_spec = matcher_spec;
    if (!backward_spec.empty() && !IsFlowMatcherSpec(backward_spec))
      throw std::invalid_argument("backward_matcher: " + FlowMatchers().Unknown(backward_spec));
    const DenseStage d = RunDense({matcher, backward_spec, &spec, has_fb}, image0, image1, schedule,
                                  &out.timings_ms);
    Stopwatch t0;
    MaskContext context;
    context.image0 = &image0;
    context.image1 = &image1;
    context.matcher = matcher;
    context.seed = seed;
    context.prepared = &d.prepared;
    if (d.has_backward) context.backward = &d.backward;
    const MaskResult kept = ApplyMask(spec, d.forward, context);
    out.matches = SampleFlow(d.forward, kept);
    out.timings_ms["mask"] = t0.ElapsedMs();
    out.counts["mask_candidates"] = kept.num_candidates;
    out.counts["mask_kept"] = kept.num_kept();
    for (const auto& [name, n] : kept.kept_after) out.counts["kept_after_" + name] = n;
    const double fb_fraction = FbPassFraction(kept);
    if (fb_fraction >= 0) out.counts["fb_pass_fraction"] = fb_fraction;
    const bool can_fall_back = !options.sparse_fallback.empty() && fb_fraction >= 0;
    const bool lost = can_fall_back && fb_fraction < options.fallback_below;
    if (can_fall_back) out.counts["fallback"] = lost ? 1 : 0;
    if (lost) {
      UseSparseMatches(image0, image1, options.sparse_fallback, &out);
    } else {
      LkRefineOptions lk;
      if (ParseLkRefineSpec(options.refine, "refine_matches", &lk)) {
        t0.Restart();
        RefineMatchesLk(image0, image1, lk, &out.matches);
        out.timings_ms["refine_matches"] = t0.ElapsedMs();
        out.counts["refined_matches"] = static_cast<double>(out.matches.size());
      }
      if (!options.dense_mask.empty()) {
        t0.Restart();
        out.dense_matches = SampleFlow(
            d.forward, ApplyMask(MaskSpec::Parse(options.dense_mask), d.forward, context));
        out.timings_ms["dense_mask"] = t0.ElapsedMs();
        out.counts["dense_matches"] = static_cast<double>(out.dense_matches.size());
      }
    }
    out.matcher_name = matcher->Name();
    out.matcher_parameters = matcher->Parameters();
    out.mask = spec.text;
    out.mask_parameters = kept.parameters;
  }
  out.counts["matches"] = static_cast<double>(out.matches.size());
  return out;
}

}  // namespace twoview
