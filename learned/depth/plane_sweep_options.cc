// PlaneSweepOptions: the `plane-sweep:key=value,...` spec keys (documented in the header).
#include <sstream>
#include <stdexcept>

#include "geometry/util/spec_params.h"
#include "learned/depth/plane_sweep_depth.h"

namespace twoview {
namespace {

template <typename Enum>
Enum Choose(const SpecParams& p, const std::string& key, Enum fallback,
            const std::vector<std::pair<std::string, Enum>>& names) {
  if (!p.Has(key)) return fallback;
  const std::string v = p.values.at(key);
  std::string list;
  for (const auto& [name, value] : names) {
    if (v == name) return value;
    list += (list.empty() ? "" : ", ") + name;
  }
  throw std::invalid_argument("'" + p.text + "': " + key + " must be one of " + list);
}

}  // namespace

PlaneSweepOptions PlaneSweepOptions::FromSpec(const std::string& spec) {
  const SpecParams p = ParseSpecParams(spec, "method");
  if (p.name != "plane-sweep")
    throw std::invalid_argument("method '" + spec + "': not a plane sweep");
  p.CheckKeys({"cost",      "window", "eps",      "agg",       "box",    "p1",        "p2",
               "p1_window", "p2_tau", "subpixel", "lr",        "lr_tol", "speckle",   "fill",
               "wmf",       "tau",    "conf",     "wmf_sigma", "median", "budget_mb", "threads"});
  PlaneSweepOptions o;
  o.cost = Choose(
      p, "cost", o.cost,
      {{"census", SweepCost::kCensus}, {"zncc", SweepCost::kZncc}, {"mix", SweepCost::kMix}});
  o.aggregation = Choose(p, "agg", o.aggregation,
                         {{"sgm8", SweepAggregation::kSgm8},
                          {"sgm4", SweepAggregation::kSgm4},
                          {"box", SweepAggregation::kBox},
                          {"none", SweepAggregation::kNone}});
  o.fill = Choose(p, "fill", o.fill,
                  {{"paths", SweepFill::kPaths},
                   {"1", SweepFill::kPaths},
                   {"nearest", SweepFill::kNearest},
                   {"none", SweepFill::kNone},
                   {"0", SweepFill::kNone}});
  o.calibrated_confidence =
      Choose(p, "conf", o.calibrated_confidence, {{"calibrated", true}, {"peak", false}});
  o.census_tau = p.GetInt("tau", o.census_tau);
  o.window_radius = p.GetInt("window", o.window_radius);
  o.zncc_eps = p.GetDouble("eps", o.zncc_eps);
  o.box_radius = p.GetInt("box", o.box_radius);
  o.p1 = p.GetInt("p1", o.p1);
  o.p2 = p.GetInt("p2", o.p2);
  o.p1_window = p.GetInt("p1_window", o.p1_window);
  o.p2_tau = p.GetDouble("p2_tau", o.p2_tau);
  o.subpixel = p.GetInt("subpixel", o.subpixel);
  const int lr = p.GetInt("lr", o.left_right_check ? (o.lr_second_sweep ? 2 : 1) : 0);
  if (lr < 0 || lr > 2) throw std::invalid_argument("'" + spec + "': lr must be 0, 1 or 2");
  o.left_right_check = lr != 0;
  o.lr_second_sweep = lr == 2;
  o.lr_tolerance = p.GetDouble("lr_tol", o.lr_tolerance);
  o.speckle = p.GetInt("speckle", o.speckle);
  o.wmf_radius = p.GetInt("wmf", o.wmf_radius);
  o.wmf_sigma = p.GetDouble("wmf_sigma", o.wmf_sigma);
  o.median_size = p.GetInt("median", o.median_size);
  o.memory_budget_mb = p.GetDouble("budget_mb", o.memory_budget_mb);
  o.threads = p.GetInt("threads", o.threads);
  if (o.census_tau < 0 || o.census_tau > 64 || o.window_radius < 1 || o.window_radius > 15 ||
      o.box_radius < 0 || o.p1 < 0 || o.p2 < o.p1 || o.p2 > 2000 || o.p1_window < 1 ||
      o.p1_window > 8 || o.p2_tau < 0 || !(o.lr_tolerance > 0) || o.speckle < 0 ||
      o.wmf_radius < 0 || o.wmf_radius > 30 || !(o.wmf_sigma > 0) || !(o.memory_budget_mb > 0) ||
      o.threads < 0 || !(o.zncc_eps > 0) ||
      (o.median_size != 0 && o.median_size != 1 && o.median_size != 3 && o.median_size != 5) ||
      o.subpixel < 0 || o.subpixel > 2)
    throw std::invalid_argument(
        "'" + spec +
        "': parameter out of range (tau 0..64, window 1..15, box >= 0, "
        "0 <= p1 <= p2 <= 2000, p1_window 1..8, p2_tau >= 0, lr_tol > 0, speckle >= 0, "
        "wmf 0..30, wmf_sigma > 0, budget_mb > 0, threads >= 0, eps > 0, median 0|3|5, subpixel "
        "0|1|2)");
  return o;
}

std::string PlaneSweepOptions::ToString() const {
  static const char* kCost[] = {"zncc", "census", "mix"};
  static const char* kAgg[] = {"sgm8", "sgm4", "box", "none"};
  static const char* kFill[] = {"none", "nearest", "paths"};
  std::ostringstream s;
  s << "cost=" << kCost[static_cast<int>(cost)] << ",tau=" << census_tau
    << ",window=" << window_radius << ",eps=" << zncc_eps
    << ",agg=" << kAgg[static_cast<int>(aggregation)] << ",box=" << box_radius << ",p1=" << p1
    << ",p2=" << p2 << ",p1_window=" << p1_window << ",p2_tau=" << p2_tau
    << ",subpixel=" << subpixel << ",lr=" << (left_right_check ? (lr_second_sweep ? 2 : 1) : 0)
    << ",lr_tol=" << lr_tolerance << ",speckle=" << speckle
    << ",fill=" << kFill[static_cast<int>(fill)] << ",wmf=" << wmf_radius
    << ",wmf_sigma=" << wmf_sigma << ",median=" << median_size
    << ",conf=" << (calibrated_confidence ? "calibrated" : "peak")
    << ",budget_mb=" << memory_budget_mb;
  return s.str();
}

}  // namespace twoview
