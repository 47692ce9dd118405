// Least-squares rotation between bearing vectors (the rotation-only model x1 ~ R x0, i.e. the
// infinite homography K1 R K0^-1), used to detect pure rotation.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "geometry/core/normalized_matches.h"

namespace twoview {

// Rotation with f1 ~ R f0 over the indexed matches (OpenGV's rotationOnly, Arun's method on
// bearing vectors); >= 3 matches, two go to FitRotationTwoPoint. OpenGV's Arun centres the
// bearings first, which leaves two matches a rank-1 problem: its answer was up to 177 deg off
// on noisy two-point samples.
Eigen::Matrix3d FitRotationOnly(const NormalizedMatches& m, const std::vector<int>& idx);

// The minimal solver: the rotation of the first two indexed matches (OpenGV's
// twopt_rotationOnly); NaN with fewer than two.
Eigen::Matrix3d FitRotationTwoPoint(const NormalizedMatches& m, const std::vector<int>& idx);

}  // namespace twoview
