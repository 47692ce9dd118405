// DeMoN's depth and motion errors, as its evaluation code defines them
// (lmb-freiburg/demon, python/depthmotionnet/evaluation/metrics.py: evaluate_depth,
// compute_errors, compute_motion_errors). The depth errors compare a prediction for a unit
// baseline with the ground truth divided by |t_gt|: L1-inv and the other errors are computed
// in that unit-baseline frame, not in metres. No caps, no crop, no clamping.
#pragma once

#include <Eigen/Core>

namespace twoview {

struct DemonDepthErrors {
  double l1_inv = 0;  // mean |1/z - 1/z_gt|          ('l1_inverse')
  double sc_inv = 0;  // sqrt(mean(d^2) - mean(d)^2), d = log z - log z_gt ('scale_invariant')
  double l1_rel = 0;  // mean |z - z_gt| / z_gt        ('abs_relative')
  int num_valid = 0;  // pixels where both depths are finite and > 0
};

// pred: depth for a unit baseline; gt: depth in the units of translation_norm (metres), both
// row-major width x height; translation_norm: |t_gt| of the pair. As DeMoN, the ground truth
// is divided by the norm unless it is close to 1 (numpy.isclose). With no valid pixel the
// errors are NaN. Throws std::invalid_argument on an empty image or a norm that is not
// positive and finite.
DemonDepthErrors ComputeDemonDepthErrors(const float* pred, const float* gt, int width, int height,
                                         double translation_norm);

struct DemonMotionErrors {
  double rotation_deg = 0;          // angle of R_gt^T R_est ('rot_err')
  double translation_deg = 0;       // angle between the unit translations ('tran_angle_err')
  double translation_distance = 0;  // |t_gt/|t_gt| - t_est/|t_est|| ('tran_err')
};

// compute_motion_errors with normalize_translations: an estimated translation shorter than
// 1e-6 is not normalized (DeMoN's rule), so a zero estimate gives 90 deg and distance 1.
DemonMotionErrors ComputeDemonMotionErrors(const Eigen::Matrix3d& R_gt, const Eigen::Vector3d& t_gt,
                                           const Eigen::Matrix3d& R_est,
                                           const Eigen::Vector3d& t_est);

}  // namespace twoview
