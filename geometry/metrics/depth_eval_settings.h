// The user-facing settings of the depth metrics in table form (scale as text: "median",
// "none", "gt:ALPHA"): the flags of `twoview eval-depth` and the keyword arguments of
// twoview.eval_depth come from this one table.
#pragma once

#include <string>

#include "geometry/metrics/depth_metrics.h"
#include "geometry/util/options.h"

namespace twoview {

struct DepthEvalSettings {
  std::string scale = "median";
  double min_depth = 1e-3, max_depth = 80.0;
  DepthCrop crop = DepthCrop::kNone;
  double focal_baseline = 0;
  DepthHoles holes = DepthHoles::kMedian;
  static const OptionTable<DepthEvalSettings>& Table();
  DepthEvalOptions ToOptions() const;
};

}  // namespace twoview
