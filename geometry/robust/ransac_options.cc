#include "geometry/robust/ransac_options.h"

#include <algorithm>
#include <cmath>

namespace twoview {

const OptionTable<RansacOptions>& RansacOptions::Table() {
  using O = RansacOptions;
  static const OptionTable<O> table =
      OptionTable<O>()
          .Add("threshold_px", &O::threshold_px,
               "RANSAC inlier threshold in pixels (Sampson error for E)", Positive())
          .Add("confidence", &O::confidence, "RANSAC confidence for the adaptive iteration count",
               OpenRange(0, 1))
          .Add("min_iterations", &O::min_iterations, "fewest RANSAC iterations", AtLeast(0))
          .Add("max_iterations", &O::max_iterations, "RANSAC iteration cap", PositiveInt())
          .Add("seed", &O::seed, "random seed (same seed, same result)")
          .Add("local_optimization", &O::local_optimization,
               "local optimisation of every new best model (LO-RANSAC)")
          .Add("prosac", &O::use_prosac, "PROSAC sampling when the matches carry a confidence")
          .Add("lo_iterations", &O::lo_iterations, "non-minimal refits per local optimisation",
               AtLeast(1))
          .Require({"min_iterations", "max_iterations"}, [](const O& o) {
            return o.min_iterations <= o.max_iterations
                       ? std::string()
                       : "must not exceed max_iterations (" + std::to_string(o.max_iterations) +
                             ")";
          });
  return table;
}

int RequiredIterations(double inlier_ratio, double confidence, int sample_size, int min_it,
                       int max_it) {
  if (inlier_ratio <= 0) return max_it;
  const double p_good = std::pow(inlier_ratio, sample_size);
  if (p_good >= 1.0) return min_it;
  const double k = std::log(1.0 - confidence) / std::log(1.0 - p_good);
  if (!std::isfinite(k) || k > max_it) return max_it;
  return std::max(min_it, static_cast<int>(std::ceil(k)));
}

}  // namespace twoview
