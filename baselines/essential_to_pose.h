// Shared helpers of the baselines: (R, t) from an essential matrix with the cheirality check
// (OpenCV's recoverPose), and pixel -> normalized conversion for OpenCV's estimators.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "geometry/core/camera.h"
#include "geometry/core/types.h"

namespace twoview {

// Exactly equal fx, fy, cx, cy.
bool SameIntrinsics(const Camera& a, const Camera& b);

// Normalized image coordinates (K^-1 x) of pixels, as OpenCV points.
std::vector<cv::Point2d> NormalizedPoints(const Camera& camera, const Vec2List& pixels);

struct EssentialPose {
  RelativePose cam1_from_cam0;  // unit t
  int num_in_front = 0;         // used matches triangulating in front of both cameras
};

// Decomposes E (x1^T E x0 = 0, normalized coordinates) and picks the (R, t) that puts the most
// of the used matches in front of both cameras. `use` selects matches (empty = all).
EssentialPose PoseFromEssentialCheirality(const Eigen::Matrix3d& E, const Camera& camera0,
                                          const Camera& camera1, const Correspondences& matches,
                                          const std::vector<char>& use = {});

}  // namespace twoview
