// Degeneracy analysis of an estimated relative pose over its inliers: pure rotation
// (translation unobservable), too little parallax, planar scene.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "geometry/core/normalized_matches.h"
#include "geometry/core/types.h"
#include "geometry/util/options.h"

namespace twoview {

struct DegeneracyOptions {
  int min_matches = 15;  // fewer -> degenerate ("too few matches")
  int min_inliers = 12;
  // Pure rotation: when the rotation-only model (x1 ~ K1 R K0^-1 x0) explains at least this
  // fraction of the E inliers, the translation is unobservable.
  double rotation_inlier_ratio = 0.9;
  // Median triangulation angle (deg) of the inliers below this is also reported as
  // translation unobservable. Off (0) by default: a small angle is no evidence that the data
  // do not determine the pose (the pose's own bound says that, docs/uncertainty.md); at 0.25
  // it rejected 34 of 1000 rendered pairs of which 25 were within 5 deg once returned.
  double min_median_triangulation_angle_deg = 0;
  // Planar: when a homography explains at least this fraction of the E inliers the result is
  // still returned but flagged ("planar scene") in PoseResult::detail.
  double planar_inlier_ratio = 0.9;
  // The rotation-only and homography models count a match when its transfer error in image 1
  // is below this factor times the RANSAC (Sampson) threshold: a transfer error is 2-D and
  // one-sided, so it is larger than the Sampson distance of the same match.
  double model_threshold_factor = 2.0;

  static const OptionTable<DegeneracyOptions>& Table();
};

struct DegeneracyReport {
  bool collinear = false;        // inliers on a line (or one point) in an image: E undefined
  bool pure_rotation = false;    // rotation-only model explains the inliers
  bool low_parallax = false;     // median triangulation angle too small
  bool planar = false;           // a homography explains the inliers (pose still valid)
  double rotation_fraction = 0;  // of inliers explained by the rotation-only model
  double homography_fraction = 0;
  double median_triangulation_angle_deg = 0;
  double min_spread_px = 0;  // smallest standard deviation of the inliers in either image
  Eigen::Matrix3d rotation_only_R = Eigen::Matrix3d::Identity();  // cam1_from_cam0
  Eigen::Matrix3d homography = Eigen::Matrix3d::Identity();       // normalized, x1 ~ H x0
  std::string detail;  // human-readable summary of what was found
  bool degenerate() const { return collinear || pure_rotation || low_parallax; }
};

// `inliers`: indices of the pose's inliers; `threshold_px`: the RANSAC threshold.
DegeneracyReport AnalyzeDegeneracy(const NormalizedMatches& m, const std::vector<int>& inliers,
                                   const RelativePose& pose, double threshold_px,
                                   const DegeneracyOptions& options);

}  // namespace twoview
