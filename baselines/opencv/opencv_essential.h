// OpenCV's essential-matrix estimators (cv::findEssentialMat) + cv::recoverPose, run on the
// same matches as our pipeline: the "opencv-*" baselines.
#pragma once

#include <string>

#include "baselines/baseline.h"
#include "geometry/core/types.h"

namespace twoview {

enum class OpenCvEssentialMethod { kRansac, kLmeds, kMagsac, kAccurate };
const char* ToString(OpenCvEssentialMethod m);  // "ransac" | "lmeds" | "magsac" | "accurate"

// Estimates cam1_from_cam0 from pixel matches. Threshold (pixels), iteration cap and seed come
// from `options.ransac` (the seed reaches OpenCV only through UsacParams, i.e. for MAGSAC and
// ACCURATE; RANSAC and LMEDS use OpenCV's fixed internal seed); confidence is 0.999. Too few
// matches or inliers (options.degeneracy) is a degenerate status.
PoseResult EstimateRelativePoseOpenCv(const Camera& camera0, const Camera& camera1,
                                      const Correspondences& matches, OpenCvEssentialMethod method,
                                      const RelativePoseOptions& options);

// Our matches (input.matcher / input.mask) + EstimateRelativePoseOpenCv.
PoseResult RunOpenCvBaseline(const BaselineInput& input, OpenCvEssentialMethod method);

}  // namespace twoview
