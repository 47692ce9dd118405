// Polishing a given pose on image matches: a pose from another source (motion capture,
// odometry, a file) is often consistent with the images only to a fraction of a degree,
// which is several pixels of epipolar error at short baselines. A dense method that searches
// along epipolar lines (the plane sweep) then searches along the wrong lines. PolishPose
// refines R (and optionally the direction of t) from the given pose on the matches within a
// gate of it, the same Ceres refinement the estimator ends with, and reports how far it moved.
#pragma once

#include "geometry/camera.h"
#include "geometry/estimate_relative_pose.h"
#include "geometry/types.h"

namespace twoview {

struct PolishOptions {
  bool refine_translation = true;  // false: rotation only, t direction kept
  // Matches within this Sampson error (px) of the given pose enter the first round; the
  // second round re-gates at `final_gate_px` around the polished pose.
  double gate_px = 3.0;
  double final_gate_px = 1.5;
  RefineOptions refine;            // loss, scale, max_matches (refine_translation is set here)
  int min_matches = 30;
};

struct PolishResult {
  bool ok = false;                 // false: too few matches or Ceres failed (pose unchanged)
  RelativePose cam1_from_cam0;     // |t| as given
  int num_matches = 0;             // in the last round
  // Median Sampson error (px) of the matches within gate_px, before and after.
  double median_sampson_before_px = 0, median_sampson_after_px = 0;
  double rotation_change_deg = 0, translation_change_deg = 0;
  std::string detail;
};

// Throws std::invalid_argument when t = 0 or the matches are invalid (sizes, NaN).
PolishResult PolishPose(const Camera& cam0, const Camera& cam1, const Correspondences& matches,
                        const RelativePose& cam1_from_cam0, const PolishOptions& options = {});

}  // namespace twoview
