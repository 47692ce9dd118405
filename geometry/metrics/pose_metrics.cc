#include "geometry/metrics/pose_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

namespace twoview {

namespace {
constexpr double kRadToDeg = 180.0 / M_PI;
}

double RotationErrorDeg(const Eigen::Matrix3d& R_gt, const Eigen::Matrix3d& R_est) {
  const Eigen::Matrix3d D = R_gt.transpose() * R_est;
  // atan2 of (sin, cos) stays accurate near 0, unlike acos((trace - 1) / 2).
  const Eigen::Vector3d axis(D(2, 1) - D(1, 2), D(0, 2) - D(2, 0), D(1, 0) - D(0, 1));
  const double s = 0.5 * axis.norm();
  const double c = 0.5 * (D.trace() - 1.0);
  return std::atan2(s, c) * kRadToDeg;
}

double TranslationErrorDeg(const Eigen::Vector3d& t_gt, const Eigen::Vector3d& t_est) {
  const double n0 = t_gt.norm(), n1 = t_est.norm();
  if (!(n0 > 0) || !(n1 > 0) || !std::isfinite(n0) || !std::isfinite(n1)) return 180.0;
  return std::atan2(t_gt.cross(t_est).norm(), t_gt.dot(t_est)) * kRadToDeg;
}

double PoseErrorDeg(double rotation_error_deg, double translation_error_deg) {
  return std::max(rotation_error_deg,
                  std::min(translation_error_deg, 180.0 - translation_error_deg));
}

std::vector<double> PoseAuc(std::vector<double> errors, const std::vector<double>& thresholds) {
  std::vector<double> aucs;
  aucs.reserve(thresholds.size());
  const size_t n = errors.size();
  if (n == 0) {
    aucs.assign(thresholds.size(), 0.0);
    return aucs;
  }
  for (double& e : errors) {
    if (std::isnan(e)) e = std::numeric_limits<double>::infinity();
  }
  std::sort(errors.begin(), errors.end());
  // SuperGlue: errors = [0, sorted...], recall = [0, 1/n, ..., n/n].
  std::vector<double> e(n + 1), r(n + 1);
  e[0] = 0.0;
  r[0] = 0.0;
  for (size_t i = 0; i < n; ++i) {
    e[i + 1] = errors[i];
    r[i + 1] = static_cast<double>(i + 1) / static_cast<double>(n);
  }
  for (double t : thresholds) {
    // last_index = searchsorted(e, t) (side='left'): first index with e[i] >= t.
    const size_t last = std::lower_bound(e.begin(), e.end(), t) - e.begin();
    // Curve: (e[0..last-1], r[0..last-1]) then (t, r[last-1]).
    double area = 0.0;
    for (size_t i = 1; i < last; ++i) area += 0.5 * (r[i] + r[i - 1]) * (e[i] - e[i - 1]);
    if (last >= 1) area += r[last - 1] * (t - e[last - 1]);
    aucs.push_back(t > 0 ? area / t : 0.0);
  }
  return aucs;
}

}  // namespace twoview
