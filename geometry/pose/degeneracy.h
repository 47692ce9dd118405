// Degeneracy analysis of an estimated relative pose over its inliers: pure rotation
// (translation unobservable), too little parallax, planar scene.
#pragma once

#include <string>
#include <vector>

#include "geometry/pose/estimate_relative_pose.h"
#include "geometry/estimators/sampson_error.h"
#include "geometry/core/types.h"

namespace twoview {

struct DegeneracyReport {
  bool collinear = false;        // inliers on a line (or one point) in an image: E undefined
  bool pure_rotation = false;    // rotation-only model explains the inliers
  bool low_parallax = false;     // median triangulation angle too small
  bool planar = false;           // a homography explains the inliers (pose still valid)
  double rotation_fraction = 0;  // of inliers explained by the rotation-only model
  double homography_fraction = 0;
  double median_triangulation_angle_deg = 0;
  double min_spread_px = 0;      // smallest standard deviation of the inliers in either image
  Eigen::Matrix3d rotation_only_R = Eigen::Matrix3d::Identity();  // cam1_from_cam0
  Eigen::Matrix3d homography = Eigen::Matrix3d::Identity();       // normalized, x1 ~ H x0
  std::string detail;            // human-readable summary of what was found
  bool degenerate() const { return collinear || pure_rotation || low_parallax; }
};

// `inliers`: indices of the pose's inliers; `threshold_px`: the RANSAC threshold.
DegeneracyReport AnalyzeDegeneracy(const NormalizedMatches& m, const std::vector<int>& inliers,
                                   const RelativePose& pose, double threshold_px,
                                   const DegeneracyOptions& options);

}  // namespace twoview
