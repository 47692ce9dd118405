// Options of the robust loop (geometry/robust/lo_ransac.h), declared once in Table().
#pragma once

#include <cstdint>

#include "geometry/util/options.h"

namespace twoview {

struct RansacOptions {
  double threshold_px = 1.0;   // inlier threshold on the estimator's residual (pixels)
  double confidence = 0.9999;  // for the adaptive number of iterations
  int min_iterations = 50;
  int max_iterations = 10000;
  uint64_t seed = 0;
  bool local_optimization = true;
  bool use_prosac = true;  // when the data carry a confidence
  int lo_iterations = 4;   // non-minimal refits per local optimisation

  static const OptionTable<RansacOptions>& Table();
};

// Number of iterations for `confidence` given an inlier ratio and sample size.
int RequiredIterations(double inlier_ratio, double confidence, int sample_size, int min_it,
                       int max_it);

}  // namespace twoview
