#include "baselines/estimator_input.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace twoview {

std::optional<PoseResult> CheckEstimatorInput(const Camera& camera0, const Camera& camera1,
                                              const Correspondences& matches,
                                              const RelativePoseOptions& options) {
  camera0.Validate("camera0 intrinsics");
  camera1.Validate("camera1 intrinsics");
  if (matches.x0.size() != matches.x1.size())
    throw std::invalid_argument("matches: x0 and x1 have different sizes");
  if (!(options.ransac.threshold_px > 0))
    throw std::invalid_argument("estimator threshold_px must be positive");
  const int n = static_cast<int>(matches.size());
  if (n >= std::max(5, options.degeneracy.min_matches)) return std::nullopt;
  PoseResult result;
  result.num_matches = n;
  result.status = PoseStatus::kDegenerate;
  result.detail = "too few matches: " + std::to_string(n);
  return result;
}

}  // namespace twoview
