// PlaneSweepOptions: the `plane-sweep:key=value,...` spec keys (documented in the header).
#include <stdexcept>

#include "geometry/util/spec_params.h"
#include "learned/depth/plane_sweep_depth.h"
#include "learned/flow/flow_matcher.h"

namespace twoview {

const OptionTable<PlaneSweepOptions>& PlaneSweepOptions::Table() {
  using O = PlaneSweepOptions;
  static const OptionTable<O> table =
      OptionTable<O>()
          .AddChoice("cost", &O::cost,
                     {{"census", SweepCost::kCensus},
                      {"zncc", SweepCost::kZncc},
                      {"mix", SweepCost::kMix}},
                     "matching cost")
          .Add("tau", &O::census_tau, "census similarity band (gray levels)", IntRange(0, 64))
          .Add("window", &O::window_radius, "ZNCC window radius R, (2R+1)^2", IntRange(1, 15))
          .Add("eps", &O::zncc_eps, "ZNCC regularizer (gray levels^2)", Positive())
          .AddChoice("agg", &O::aggregation,
                     {{"sgm8", SweepAggregation::kSgm8},
                      {"sgm4", SweepAggregation::kSgm4},
                      {"box", SweepAggregation::kBox},
                      {"none", SweepAggregation::kNone}},
                     "cost aggregation")
          .Add("box", &O::box_radius, "box filter radius (agg=box)", AtLeast(0))
          .Add("p1", &O::p1, "SGM penalty for small changes (cost units, 0..255)", AtLeast(0))
          .Add("p2", &O::p2, "SGM penalty for jumps (cost units)", IntRange(0, 2000))
          .Add("p1_window", &O::p1_window, "hypotheses a change of P1 spans", IntRange(1, 8))
          .Add("p2_tau", &O::p2_tau, "P2 adapted to image 0's edges (0 = constant)", NonNegative())
          .Add("subpixel", &O::subpixel, "sub-hypothesis fit: 0 none, 1 parabola, 2 equiangular",
               IntRange(0, 2))
          .Add("lr", &O::left_right,
               "left-right check: 0 off, 1 from the same volume, 2 from a second sweep",
               IntRange(0, 2))
          .Add("lr_tol", &O::lr_tolerance, "left-right disagreement allowed (pixels of motion)",
               Positive())
          .Add("lr_down", &O::lr_down, "second sweep (lr=2) at 1/N of the resolution",
               IntRange(1, 4))
          .Add("speckle", &O::speckle, "largest rejected speckle (pixels; 0 = off)", AtLeast(0))
          .AddChoice("fill", &O::fill,
                     {{"paths", SweepFill::kPaths},
                      {"1", SweepFill::kPaths},
                      {"nearest", SweepFill::kNearest},
                      {"none", SweepFill::kNone},
                      {"0", SweepFill::kNone}},
                     "rejected pixels: along 8 paths, the nearest accepted one, or NaN")
          .Add("wmf", &O::wmf_radius, "weighted median radius after the fill (0 = off)",
               IntRange(0, 30))
          .Add("wmf_sigma", &O::wmf_sigma, "weighted median's colour sigma (gray levels)",
               Positive())
          .Add("median", &O::median_size, "median filter of the winners: 0 (off), 3 or 5",
               [](const int& v) {
                 return v == 0 || v == 1 || v == 3 || v == 5 ? std::string() : "must be 0, 3 or 5";
               })
          .AddChoice("conf", &O::calibrated_confidence, {{"calibrated", true}, {"peak", false}},
                     "confidence written: calibrated probability, or the raw peak ratio")
          .Add("prior", &O::prior,
               "dense flow whose triangulated depth is a data term (a flow matcher; none = off)",
               [](const std::string& v) {
                 return v == "none" || IsFlowMatcherSpec(v)
                            ? std::string()
                            : "must be none or a dense flow matcher";
               })
          .Add("prior_weight", &O::prior_weight, "prior: cost units per hypothesis of distance",
               IntRange(0, 255))
          .Add("prior_cap", &O::prior_cap, "prior: the term's largest value (cost units)",
               IntRange(0, 254))
          .Add("prior_evidence", &O::prior_evidence,
               "prior: evidence (mean - best cost) at which the term vanishes (0 = never)",
               NonNegative())
          .Add("prior_dz", &O::prior_dead_zone,
               "prior: hypotheses around the flow's depth that cost nothing", NonNegative())
          .Add("prior_fb", &O::prior_fb,
               "prior: largest forward-backward error of its matches (px; 0 = any)", NonNegative())
          .Add("budget_mb", &O::memory_budget_mb, "memory the volumes may take (MiB)", Positive())
          .Add("threads", &O::threads, "threads (0 = OpenCV's count)", AtLeast(0))
          .Require({"p1", "p2"},
                   [](const O& o) { return o.p1 <= o.p2 ? std::string() : "must be at most p2"; });
  return table;
}

PlaneSweepOptions PlaneSweepOptions::FromSpec(const std::string& spec) {
  const SpecParams p = ParseSpecParams(spec, "method");
  if (p.name != "plane-sweep")
    throw std::invalid_argument("method '" + spec + "': not a plane sweep");
  return SpecOptions(Table(), p, "method");
}

std::string PlaneSweepOptions::ToString() const {
  const std::string text = SpecText("plane-sweep", Table(), *this);
  return text.substr(text.find(':') + 1);
}

}  // namespace twoview
