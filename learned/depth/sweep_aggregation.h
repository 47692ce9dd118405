// Cost aggregation of the plane sweep: semi-global matching (Hirschmueller 2008) along 8 or 4
// paths with 16-bit saturated arithmetic (learned/depth/sweep_kernels.h), the forward and
// backward passes on two threads; or a box mean, or none. The result is one 16-bit volume of
// aggregated costs in the cost volume's layout.
#pragma once

#include <cstdint>
#include <memory>

#include <opencv2/core.hpp>

#include "learned/depth/sweep_cost.h"

namespace twoview {

enum class SweepAggregation { kSgm8, kSgm4, kBox, kNone };

struct SgmOptions {
  SweepAggregation aggregation = SweepAggregation::kSgm8;
  int box_radius = 4;  // kBox
  // Penalties in cost units (0..255): P1 for a change of 1..window hypotheses between
  // neighbours along a path (window chosen so that it spans about one pixel of motion in
  // image 1: slanted surfaces cost P1, as with SGM on integer disparities), P2 for larger jumps.
  int p1 = 24, p2 = 96;
  int window = 1;
  // P2 adapted to image 0: P2' = P1 + (P2 - P1) tau / (tau + |I(p) - I(p - r)|), so depth
  // jumps are cheaper across intensity edges (where they happen). 0 = constant P2.
  double p2_tau = 0;
};

struct AggregatedVolume {
  int width = 0, height = 0, num = 0, stride = 0;
  uint16_t* data = nullptr;  // owned by the caller's storage
  const uint16_t* Pixel(int x, int y) const {
    return data + (static_cast<size_t>(y) * width + x) * stride;
  }
};

// gray0: image 0, 8-bit (for the adaptive P2). The result is written into `storage`.
// `threads` > 1 runs the two passes concurrently (a second 16-bit volume in `backward`);
// otherwise the backward pass accumulates in place.
AggregatedVolume AggregateCosts(const CostVolume& costs, const cv::Mat& gray0,
                                const SgmOptions& options, int threads, ReusableBuffer* storage,
                                ReusableBuffer* backward);

}  // namespace twoview
