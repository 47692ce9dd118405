#include "geometry/pose/degeneracy.h"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "geometry/estimators/homography_estimator.h"
#include "geometry/estimators/rotation_estimator.h"
#include "geometry/structure/triangulation.h"

namespace twoview {

const OptionTable<DegeneracyOptions>& DegeneracyOptions::Table() {
  using O = DegeneracyOptions;
  static const OptionTable<O> table =
      OptionTable<O>()
          .Add("min_matches", &O::min_matches,
               "fewer matches: degenerate (too few matches; at least 5 apply)", AtLeast(0))
          .Add("min_inliers", &O::min_inliers, "fewer inliers: degenerate (too few inliers)",
               AtLeast(1))
          .Add("rotation_inlier_ratio", &O::rotation_inlier_ratio,
               "pure rotation when the rotation-only model explains this fraction of the inliers",
               InRange(0, 1))
          .Add("min_triangulation_angle_deg", &O::min_median_triangulation_angle_deg,
               "translation unobservable below this median triangulation angle (0 = off)",
               NonNegative())
          .Add("planar_inlier_ratio", &O::planar_inlier_ratio,
               "planar scene (flagged) when a homography explains this fraction of the inliers",
               InRange(0, 1))
          .Add("model_threshold_factor", &O::model_threshold_factor,
               "rotation/homography transfer-error threshold as a factor of the RANSAC threshold",
               Positive());
  return table;
}

namespace {
std::string Percent(double f) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.0f%%", 100.0 * f);
  return buf;
}
// Smallest standard deviation (pixels) of the indexed points over all directions: the square
// root of the smaller eigenvalue of their 2x2 covariance.
double MinSpreadPx(const std::vector<Eigen::Vector2d>& xn, const std::vector<int>& idx, double fx,
                   double fy) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (int i : idx) mean += Eigen::Vector2d(fx * xn[i].x(), fy * xn[i].y());
  mean /= idx.size();
  Eigen::Matrix2d C = Eigen::Matrix2d::Zero();
  for (int i : idx) {
    const Eigen::Vector2d d = Eigen::Vector2d(fx * xn[i].x(), fy * xn[i].y()) - mean;
    C += d * d.transpose();
  }
  C /= idx.size();
  const double tr = C.trace(), det = C.determinant();
  const double lmin = 0.5 * tr - std::sqrt(std::max(0.0, 0.25 * tr * tr - det));
  return std::sqrt(std::max(0.0, lmin));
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
    for (size_t k = 0; k < kMaxMatches; ++k)
      inliers.push_back(all_inliers[static_cast<size_t>(k * step)]);
  }
  const double model_thr = options.model_threshold_factor * threshold_px;

  // Inliers on one image line (or at one point) lie on a plane through a camera centre: the
  // epipolar geometry is undetermined whatever RANSAC returned.
  r.min_spread_px = std::min(
      MinSpreadPx(m.x0, inliers, 1.0 / std::sqrt(m.inv_fx0_sq), 1.0 / std::sqrt(m.inv_fy0_sq)),
      MinSpreadPx(m.x1, inliers, 1.0 / std::sqrt(m.inv_fx1_sq), 1.0 / std::sqrt(m.inv_fy1_sq)));
  if (r.min_spread_px < 2.0 * threshold_px) {
    r.collinear = true;
    char buf[128];
    std::snprintf(buf, sizeof(buf), "collinear matches: inliers spread only %.2f px across a line",
                  r.min_spread_px);
    r.detail = buf;
    return r;
  }
  const std::string of_inliers = " of " + std::to_string(all_inliers.size()) + " inliers";

  const auto rot = RotationOnlySupport(m, inliers, model_thr);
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

  const auto hom = HomographySupport(m, inliers, model_thr);
  r.homography_fraction = hom.fraction;
  r.homography = hom.model;
  if (hom.fraction >= options.planar_inlier_ratio) {
    r.planar = true;
    r.detail = "planar scene: homography explains " + Percent(hom.fraction) + of_inliers;
  }
  return r;
}

}  // namespace twoview
