// Pose error metrics (DeMoN / DeepSFM) and pose AUC (SuperGlue); see DESIGN.md.
#pragma once

#include <vector>

#include "geometry/core/types.h"

namespace twoview {

// Angle of R_gt^T R_est in degrees.
double RotationErrorDeg(const Eigen::Matrix3d& R_gt, const Eigen::Matrix3d& R_est);
// Angle between the translation directions in degrees (0..180); returns 180 when either is 0.
double TranslationErrorDeg(const Eigen::Vector3d& t_gt, const Eigen::Vector3d& t_est);
// SuperGlue's pair error: max(R error, min(t error, 180 - t error)).
double PoseErrorDeg(double rotation_error_deg, double translation_error_deg);
// SuperGlue's pose_auc: trapezoidal area under the recall curve up to each threshold, in
// [0, 1]. Failures should be passed as +inf (or 180) errors.
std::vector<double> PoseAuc(std::vector<double> errors, const std::vector<double>& thresholds);

}  // namespace twoview
