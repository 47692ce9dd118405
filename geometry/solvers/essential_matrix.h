// Essential-matrix helpers shared by the solvers: our convention is x1^T E x0 = 0 with
// E = [t]x R for cam1_from_cam0.
#pragma once

#include <Eigen/Core>

#include "geometry/core/camera.h"

namespace twoview {

// [v]x, the cross-product matrix.
Eigen::Matrix3d Skew(const Eigen::Vector3d& v);

// Closest essential matrix (Frobenius) to M: singular values replaced by (1, 1, 0) / sqrt(2).
Eigen::Matrix3d ProjectToEssential(const Eigen::Matrix3d& M);

// The fundamental matrix of E: F = K1^-T E K0^-1, so that x1^T F x0 = 0 for pixels of the
// cameras' pinhole parts (OpenCV's pixel centres; the undistorted images of distorting
// cameras), scaled to Frobenius norm 1 by a positive factor: F keeps the sign of E, whatever
// E's own scale. E = 0 gives F = 0. `twoview pose`'s JSON and Python's PoseResult.F are this.
Eigen::Matrix3d FundamentalFromEssential(const Camera& cam0, const Camera& cam1,
                                         const Eigen::Matrix3d& E);

}  // namespace twoview
