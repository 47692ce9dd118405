// Scale-invariant plane sweep (the paper's depth step): image 1 is warped into image 0 through
// the homographies of fronto-parallel planes d_l = L * d_min / l (geometry/structure/plane_sweep_geometry.h),
// ZNCC (or census) matching costs from box filters, semi-global aggregation, winner-take-all
// with a parabola fit in inverse depth, a peak-ratio confidence (0 where the winning point
// leaves image 1: its depth is the aggregation's fill-in), a median filter and an optional
// left-right check (inconsistent pixels become NaN). The cost volume is 16-bit, sized against a memory budget.
#pragma once

#include <string>

#include "learned/depth/depth_estimator.h"

namespace twoview {

enum class SweepCost { kZncc, kCensus };
enum class SweepAggregation { kSgm8, kSgm4, kBox, kNone };

struct PlaneSweepOptions {
  SweepCost cost = SweepCost::kZncc;
  int window_radius = 3;                      // matching window (2r+1)^2; census uses 7x7 bits
  SweepAggregation aggregation = SweepAggregation::kSgm8;
  int box_radius = 4;                         // kBox: extra (2r+1)^2 mean of the costs
  // SGM penalties in cost units: costs span 0..1000 (ZNCC: 500 * (1 - rho); census: the
  // mean Hamming distance / 48 * 1000); P1 for a one-hypothesis step, P2 for larger jumps.
  int p1 = 40, p2 = 320;
  bool subpixel = true;                       // parabola in inverse depth
  // Sweep image 1 too and reject pixels whose depths disagree (occlusions, out-of-view
  // borders, mismatches). Rejected pixels (also ties and winners on the bounds of the range)
  // get confidence 0 and depth NaN, or, with fill_rejected, the depth of the nearest
  // accepted pixel.
  bool left_right_check = true;
  bool fill_rejected = false;  // measured: nearest-pixel filling raises Abs Rel (docs/depth.md)
  double lr_tolerance = 2.0;                  // allowed difference in hypothesis steps
  double memory_budget_mb = 1024;             // cost + aggregation volumes must fit
  int threads = 0;                            // 0 = OpenCV's thread count
  // ZNCC regularizer (gray levels^2, about the noise variance of 8-bit images): textureless
  // windows give no evidence instead of a random correlation.
  double zncc_eps = 16;
  int median_size = 5;                        // median filter of the depth (0 = off, 3, 5)

  // Keys: cost=zncc|census, window=R, agg=sgm8|sgm4|box|none, box=R, p1=, p2=,
  // subpixel=0|1, lr=0|1, fill=0|1, lr_tol=, budget_mb=, threads=, eps=, median=. Throws
  // std::invalid_argument.
  static PlaneSweepOptions FromSpec(const std::string& spec);
  std::string ToString() const;
};

class PlaneSweepDepth : public DepthEstimator {
 public:
  explicit PlaneSweepDepth(PlaneSweepOptions options = {}) : options_(options) {}
  DepthMap Estimate(const DepthInput& input) override;
  std::string Name() const override { return "plane-sweep"; }
  std::string Parameters() const override { return options_.ToString(); }

 private:
  PlaneSweepOptions options_;
};

// Bytes of the 16-bit volumes the sweep allocates for an image size (for the budget check
// and the benchmarks).
size_t PlaneSweepVolumeBytes(int width, int height, int num_hypotheses,
                             const PlaneSweepOptions& options);

}  // namespace twoview
