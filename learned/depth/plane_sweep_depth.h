// Scale-invariant plane sweep (the paper's depth step): image 1 is warped into image 0 through
// the homographies of fronto-parallel planes d_l = L * d_min / l
// (geometry/structure/plane_sweep_geometry.h), matching costs (learned/depth/sweep_cost.h),
// semi-global aggregation (sweep_aggregation.h), winner-take-all with a parabola in inverse depth
// and a left-right check against image 1's winners (sweep_select.h), completion of what the checks
// reject (sweep_fill.h) and a calibrated confidence (sweep_confidence.h).
#pragma once

#include <memory>
#include <string>

#include "geometry/util/options.h"
#include "learned/depth/depth_estimator.h"
#include "learned/depth/sweep_aggregation.h"
#include "learned/depth/sweep_cost.h"

namespace twoview {

enum class SweepFill { kNone, kNearest, kPaths };

struct PlaneSweepOptions {
  SweepCost cost = SweepCost::kCensus;  // cost=census|zncc|mix
  int census_tau = 0;                   // tau=: census similarity band, gray levels
  int window_radius = 3;                // window=R: ZNCC window (2R+1)^2
  double zncc_eps = 16;                 // eps=: ZNCC regularizer, gray levels^2
  SweepAggregation aggregation = SweepAggregation::kSgm8;  // agg=sgm8|sgm4|box|none
  int box_radius = 4;                                      // box=R (agg=box)
  // SGM penalties in cost units (costs span 0..255): p1= for changes of 1..p1_window=
  // hypotheses between neighbours along a path, p2= for larger jumps; p2_tau= adapts P2 to
  // image 0's edges (P2' = P1 + (P2 - P1) tau / (tau + |dI|), 0 = constant).
  int p1 = 24, p2 = 96;
  int p1_window = 1;
  double p2_tau = 0;
  // subpixel=0|1|2: the winner's sub-hypothesis offset, none, a parabola (1) or the
  // equiangular "V" fit (2: two lines of opposite slope, for L1-like costs such as census).
  int subpixel = 1;
  // lr=0|1|2: check every winner against image 1's winner at its match, read from the same
  // volume (1) or from a second sweep with image 1 as the reference (2); pixels that disagree by
  // more than lr_tol= pixels of motion are occluded (image 1 sees a nearer surface there) or
  // mismatched. Also rejected: winners on a bound of the swept range, ties (peak ratio <= 0.005),
  // points outside image 1, and speckles (regions of at most speckle= pixels that differ from their
  // surroundings; 0 = off).
  int left_right = 2;
  double lr_tolerance = 1.0;
  // lr_down=N: the second sweep (lr=2) at 1/N of the resolution (image 1's winners need only
  // expose disagreement); the two sweeps then run one after the other, each on every thread.
  int lr_down = 1;
  int speckle = 100;
  // fill=paths|nearest|none (1 = paths, 0 = none): rejected pixels take the background
  // (occluded, out of view) or the median (mismatches) of the first accepted pixels along
  // 8 directions, then a weighted median guided by image 0 (wmf=R window radius, 0 = off;
  // wmf_sigma= gray levels). nearest: the nearest accepted pixel. none: NaN.
  SweepFill fill = SweepFill::kPaths;
  int wmf_radius = 7;
  double wmf_sigma = 8;
  int median_size = 3;  // median=0|3|5: median filter of the winners
  // conf=calibrated|peak: the confidence written is the calibrated probability that the
  // pixel's match in image 1 is within 1 px of the true one (sweep_confidence.h), or the raw
  // peak ratio 1 - S_best / S_second of accepted pixels (0 elsewhere), for calibrating.
  bool calibrated_confidence = true;
  // prior=SPEC (default dis): a data term from that dense flow triangulated with the pose
  // (sweep_prior.h), in both views, from the matches whose forward-backward error is at most
  // prior_fb= px (0 = every match); "none" = off. Each hypothesis pays prior_weight= cost
  // units per hypothesis of distance from the flow's depth, beyond prior_dz= hypotheses, at
  // most prior_cap=; prior_evidence=E shrinks the term where the cost itself has evidence
  // (0 = never).
  std::string prior = "dis";
  int prior_weight = 8;
  int prior_cap = 32;
  double prior_dead_zone = 0;
  double prior_evidence = 0;
  double prior_fb = 1.0;
  double memory_budget_mb = 1024;  // budget_mb=: the volumes must fit
  int threads = 0;                 // threads=: 0 = OpenCV's thread count

  // The keys above: the `plane-sweep:key=value,...` spec, its resolved parameters (ToString),
  // --help and the docs. Range errors name the key.
  static const OptionTable<PlaneSweepOptions>& Table();
  // Throws std::invalid_argument naming the spec and the key.
  static PlaneSweepOptions FromSpec(const std::string& spec);
  std::string ToString() const;  // "key=value,..." of every key
};

struct SweepWorkspace;  // the volumes, kept between calls (plane_sweep_depth.cc)

// Estimate() reuses the volumes of the previous call (already paged in: about 10 % of the
// time at 640x480); a concurrent call on the same object allocates its own.
class PlaneSweepDepth : public DepthEstimator {
 public:
  explicit PlaneSweepDepth(PlaneSweepOptions options = {});
  DepthMap Estimate(const DepthInput& input) override;
  std::string Name() const override { return "plane-sweep"; }
  std::string Parameters() const override { return options_.ToString(); }
  double MemoryBytes(cv::Size size, int num_hypotheses) const override;
  double MemoryBudgetBytes() const override { return options_.memory_budget_mb * 1024.0 * 1024.0; }

 private:
  PlaneSweepOptions options_;
  std::shared_ptr<SweepWorkspace> workspace_;
};

// Bytes of the volumes the sweep holds at its peak for an image size: the 8-bit costs and two
// 16-bit aggregation passes (for the budget check and the benchmarks).
size_t PlaneSweepVolumeBytes(int width, int height, int num_hypotheses,
                             const PlaneSweepOptions& options);

}  // namespace twoview
