// MinDepthOptions' keys: d_min from sparse matches, the nearest plane of the sweep.
#include "geometry/structure/plane_sweep_geometry.h"
#include "geometry/util/options.h"

namespace twoview {

const OptionTable<MinDepthOptions>& MinDepthOptions::Table() {
  using O = MinDepthOptions;
  static const OptionTable<O> table =
      OptionTable<O>()
          .Add("max_reprojection_px", &O::max_reprojection_px,
               "matches with a larger error are outliers", Positive())
          .Add("min_angle_deg", &O::min_angle_deg, "ill-conditioned points are not used",
               NonNegative())
          .Add("percentile", &O::percentile, "robust minimum: this percentile of the inlier depths",
               InRange(0, 1))
          .Add("margin", &O::margin, "d_min = margin * percentile depth", Positive())
          .Add("min_points", &O::min_points, "fewest triangulated points", AtLeast(1))
          .Add("max_depth_ratio", &O::max_depth_ratio, "depths below median / ratio are mismatches",
               Positive())
          .Add("min_rank", &O::min_rank,
               "the percentile depth is at least the (rank+1)-th smallest", AtLeast(0));
  return table;
}

}  // namespace twoview
