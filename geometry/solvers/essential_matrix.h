// Essential-matrix helpers shared by the solvers: our convention is x1^T E x0 = 0 with
// E = [t]x R for cam1_from_cam0.
#pragma once

#include <Eigen/Core>

namespace twoview {

// [v]x, the cross-product matrix.
Eigen::Matrix3d Skew(const Eigen::Vector3d& v);

// Closest essential matrix (Frobenius) to M: singular values replaced by (1, 1, 0) / sqrt(2).
Eigen::Matrix3d ProjectToEssential(const Eigen::Matrix3d& M);

}  // namespace twoview
