#include "geometry/degeneracy.h"

#include <algorithm>
#include <cstdio>

#include "geometry/homography.h"
#include "geometry/triangulation.h"

namespace twoview {

namespace {
std::string Percent(double f) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.0f%%", 100.0 * f);
  return buf;
}
}  // namespace

DegeneracyReport AnalyzeDegeneracy(const NormalizedMatches& m, const std::vector<int>& all_inliers,
                                   const RelativePose& pose, double threshold_px,
                                   const DegeneracyOptions& options) {
  DegeneracyReport r;
  if (all_inliers.empty()) return r;
  // The fractions below are statistics: an evenly spread subset of dense matches gives the
  // same answer at a fraction of the cost.
  constexpr size_t kMaxMatches = 20000;
  std::vector<int> inliers;
  if (all_inliers.size() <= kMaxMatches) {
    inliers = all_inliers;
  } else {
    const double step = static_cast<double>(all_inliers.size()) / kMaxMatches;
    for (size_t k = 0; k < kMaxMatches; ++k) inliers.push_back(all_inliers[static_cast<size_t>(k * step)]);
  }
  const double model_thr = options.model_threshold_factor * threshold_px;
  const std::string of_inliers = " of " + std::to_string(all_inliers.size()) + " inliers";

  const ModelSupport rot = RotationOnlySupport(m, inliers, model_thr);
  r.rotation_fraction = rot.fraction;
  r.rotation_only_R = rot.model;
  if (rot.fraction >= options.rotation_inlier_ratio) {
    r.pure_rotation = true;
    r.detail = "pure rotation: rotation-only model explains " + Percent(rot.fraction) + of_inliers;
    return r;
  }

  std::vector<double> angles;
  angles.reserve(inliers.size());
  for (int i : inliers) angles.push_back(RayAngleDeg(pose.R, m.x0[i], m.x1[i]));
  std::nth_element(angles.begin(), angles.begin() + angles.size() / 2, angles.end());
  r.median_triangulation_angle_deg = angles[angles.size() / 2];
  if (r.median_triangulation_angle_deg < options.min_median_triangulation_angle_deg) {
    r.low_parallax = true;
    char buf[128];
    std::snprintf(buf, sizeof(buf),
                  "translation unobservable: median triangulation angle %.3f deg < %.3f deg",
                  r.median_triangulation_angle_deg, options.min_median_triangulation_angle_deg);
    r.detail = buf;
    return r;
  }

  const ModelSupport hom = HomographySupport(m, inliers, model_thr);
  r.homography_fraction = hom.fraction;
  if (hom.fraction >= options.planar_inlier_ratio) {
    r.planar = true;
    r.detail = "planar scene: homography explains " + Percent(hom.fraction) + of_inliers;
  }
  return r;
}

}  // namespace twoview
