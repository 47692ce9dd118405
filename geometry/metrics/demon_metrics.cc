#include "geometry/metrics/demon_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Geometry>

namespace twoview {

DemonDepthErrors ComputeDemonDepthErrors(const float* pred, const float* gt, int width, int height,
                                         double translation_norm) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("DeMoN depth errors: empty image");
  if (!(translation_norm > 0) || !std::isfinite(translation_norm))
    throw std::invalid_argument("DeMoN depth errors: |t_gt| must be positive and finite");
  // numpy.isclose(1.0, norm): |1 - norm| <= 1e-8 + 1e-5 * |norm|.
  const bool scale_gt = !(std::abs(1.0 - translation_norm) <= 1e-8 + 1e-5 * translation_norm);
  const double gt_scale = scale_gt ? 1.0 / translation_norm : 1.0;
  DemonDepthErrors e;
  double l1_inv = 0, l1_rel = 0, sum_log = 0, sum_log2 = 0;
  const size_t n = static_cast<size_t>(width) * height;
  for (size_t i = 0; i < n; ++i) {
    const double p = pred[i], g0 = gt[i];
    // DeMoN stores and masks inverse depths: valid when finite and > 0 in both maps.
    if (!std::isfinite(p) || !std::isfinite(g0) || !(p > 0) || !(g0 > 0)) continue;
    const double g = g0 * gt_scale;
    ++e.num_valid;
    l1_inv += std::abs(1.0 / p - 1.0 / g);
    l1_rel += std::abs(p - g) / g;
    const double d = std::log(p) - std::log(g);
    sum_log += d;
    sum_log2 += d * d;
  }
  if (e.num_valid == 0) {
    e.l1_inv = e.sc_inv = e.l1_rel = std::numeric_limits<double>::quiet_NaN();
    return e;
  }
  const double m = e.num_valid;
  e.l1_inv = l1_inv / m;
  e.l1_rel = l1_rel / m;
  // sqrt(sum(d^2)/n - sum(d)^2/n^2): the variance of the log ratio, clamped at 0 against
  // rounding when every ratio is equal.
  e.sc_inv = std::sqrt(std::max(0.0, sum_log2 / m - (sum_log / m) * (sum_log / m)));
  return e;
}

DemonMotionErrors ComputeDemonMotionErrors(const Eigen::Matrix3d& R_gt, const Eigen::Vector3d& t_gt,
                                           const Eigen::Matrix3d& R_est,
                                           const Eigen::Vector3d& t_est) {
  DemonMotionErrors e;
  // Quaternion angular distance, as minieigen's angularDistance: angle of R_gt^T R_est.
  const Eigen::Quaterniond q_gt(R_gt), q_est(R_est);
  e.rotation_deg = q_gt.angularDistance(q_est) * 180.0 / M_PI;
  const Eigen::Vector3d g = t_gt.normalized();
  const Eigen::Vector3d p = t_est.norm() > 1e-6 ? t_est.normalized() : t_est;
  e.translation_distance = (g - p).norm();
  e.translation_deg = std::acos(std::clamp(g.dot(p), -1.0, 1.0)) * 180.0 / M_PI;
  return e;
}

}  // namespace twoview
