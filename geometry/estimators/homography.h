// Two-view models without parallax, used to detect degenerate geometry: the rotation-only
// model x1 ~ R x0 (infinite homography K1 R K0^-1) and a general homography, both in
// normalized coordinates, with one-sided transfer errors measured in pixels of image 1.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "geometry/estimators/sampson_error.h"
#include "geometry/core/types.h"

namespace twoview {

// Least-squares rotation with f1 ~ R f0 over the indexed matches (OpenGV's rotationOnly, Arun's
// method on bearing vectors).
Eigen::Matrix3d FitRotationOnly(const NormalizedMatches& m, const std::vector<int>& idx);

// Normalized DLT homography x1 ~ H x0 over >= 4 indexed matches; false when degenerate.
bool FitHomography(const NormalizedMatches& m, const std::vector<int>& idx, Eigen::Matrix3d* H);

// Squared transfer error |x1 - H x0| in pixels^2 of image 1 (H in normalized coordinates).
double TransferErrorSqPx(const Eigen::Matrix3d& H, const NormalizedMatches& m, int i);

// The (up to) four poses cam1_from_cam0 of a homography between normalized points,
// H ~ R + t n^T / d for the plane n^T X0 = d (Ma, Soatto, Kosecka, Sastry, "An Invitation to
// 3-D Vision", sec. 5.3.3), unit t; all four are returned, cheirality is the caller's test.
// The sign of H is fixed with the matches `idx` of `m` (x1^T H x0 > 0 for points in front).
std::vector<RelativePose> DecomposeHomography(const Eigen::Matrix3d& H, const NormalizedMatches& m,
                                              const std::vector<int>& idx);

struct ModelSupport {
  Eigen::Matrix3d model = Eigen::Matrix3d::Identity();
  int num_inliers = 0;    // of the indexed matches
  double fraction = 0.0;  // num_inliers / idx.size()
};

// Fits the model on `idx`, then refits on its own inliers (transfer error < threshold_px) a
// few times, so a model that explains most matches is found even when some are off.
ModelSupport RotationOnlySupport(const NormalizedMatches& m, const std::vector<int>& idx,
                                 double threshold_px);
ModelSupport HomographySupport(const NormalizedMatches& m, const std::vector<int>& idx,
                               double threshold_px);

}  // namespace twoview
