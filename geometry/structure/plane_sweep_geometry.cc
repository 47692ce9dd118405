#include "geometry/structure/plane_sweep_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/LU>

namespace twoview {

std::vector<double> PlaneSweepDepths(double d_min, int num_hypotheses) {
  if (!std::isfinite(d_min) || d_min <= 0)
    throw std::invalid_argument("min depth: must be positive and finite, got " +
                                std::to_string(d_min));
  if (num_hypotheses < 2)
    throw std::invalid_argument("number of hypotheses: must be at least 2, got " +
                                std::to_string(num_hypotheses));
  std::vector<double> depths(num_hypotheses);
  for (int l = 1; l <= num_hypotheses; ++l) depths[l - 1] = num_hypotheses * d_min / l;
  return depths;
}

RelativePose NormalizedPose(const RelativePose& cam1_from_cam0) {
  const double n = cam1_from_cam0.t.norm();
  if (!(n > 0) || !std::isfinite(n))
    throw std::invalid_argument("pose: translation must be non-zero for depth estimation");
  RelativePose p = cam1_from_cam0;
  p.t /= n;
  return p;
}

Eigen::Matrix3d PlaneSweepHomography(const Camera& cam0, const Camera& cam1,
                                     const RelativePose& cam1_from_cam0, double depth) {
  if (!std::isfinite(depth) || depth <= 0)
    throw std::invalid_argument("plane depth: must be positive, got " + std::to_string(depth));
  const RelativePose p = NormalizedPose(cam1_from_cam0);
  const Eigen::Vector3d n(0, 0, 1);
  return cam1.K() * (p.R + p.t * n.transpose() / depth) * cam0.K().inverse();
}

Eigen::Vector3d TriangulateMidpoint(const Eigen::Vector3d& bearing0,
                                    const Eigen::Vector3d& bearing1_in_cam1,
                                    const RelativePose& cam1_from_cam0, bool* ok) {
  const Eigen::Vector3d c1 = -cam1_from_cam0.R.transpose() * cam1_from_cam0.t;
  return TriangulateMidpoint(bearing0, cam1_from_cam0.R.transpose() * bearing1_in_cam1, c1, ok);
}

MinDepthResult MinDepthFromMatches(const Camera& cam0, const Camera& cam1,
                                   const RelativePose& cam1_from_cam0,
                                   const Correspondences& matches, const MinDepthOptions& options) {
  const RelativePose pose = NormalizedPose(cam1_from_cam0);
  const double cos_min = std::cos(options.min_angle_deg * M_PI / 180.0);
  std::vector<double> depths;
  depths.reserve(matches.size());
  for (size_t i = 0; i < matches.size(); ++i) {
    const Eigen::Vector3d f0 = cam0.PixelToBearing(matches.x0[i]);
    const Eigen::Vector3d f1 = cam1.PixelToBearing(matches.x1[i]);
    bool ok = false;
    const Eigen::Vector3d X = TriangulateMidpoint(f0, f1, pose, &ok);
    if (!ok || X.z() <= 0) continue;
    const Eigen::Vector3d X1 = pose.R * X + pose.t;
    if (X1.z() <= 0) continue;
    // Parallax angle between the two rays at the point.
    const Eigen::Vector3d c1 = -pose.R.transpose() * pose.t;
    if (X.normalized().dot((X - c1).normalized()) > cos_min) continue;
    if ((cam0.Project(X) - matches.x0[i]).norm() > options.max_reprojection_px) continue;
    if ((cam1.Project(X1) - matches.x1[i]).norm() > options.max_reprojection_px) continue;
    depths.push_back(X.z());
  }
  MinDepthResult r;
  r.num_points = static_cast<int>(depths.size());
  if (r.num_points < options.min_points) return r;
  std::sort(depths.begin(), depths.end());
  r.median_depth = depths[depths.size() / 2];
  const auto first =
      std::lower_bound(depths.begin(), depths.end(), r.median_depth / options.max_depth_ratio);
  r.num_near_outliers = static_cast<int>(first - depths.begin());
  depths.erase(depths.begin(), first);
  const size_t k = std::min(depths.size() - 1,
                            std::max(static_cast<size_t>(options.min_rank),
                                     static_cast<size_t>(options.percentile * depths.size())));
  r.d_min = options.margin * depths[k];
  return r;
}

}  // namespace twoview
