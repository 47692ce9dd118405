// Polishing a given pose on image matches: a pose from another source (motion capture,
// odometry, a file) is often consistent with the images only to a fraction of a degree,
// which is several pixels of epipolar error at short baselines. A dense method that searches
// along epipolar lines (the plane sweep) then searches along the wrong lines. PolishPose
// refines R (and optionally the direction of t) from the given pose on the matches within a
// gate of it, and reports how far it moved.
//
// Rotation only: a robust (Cauchy IRLS) Gauss-Newton on the Sampson errors that moves R only
// along the directions the images observe. A rotation whose image motion runs along the
// epipolar lines (about t x z for a sideways t) barely changes any Sampson error, so a plain
// refinement drifts along it with the flow's own errors, and that drift changes every
// parallax: measured on TUM pairs it doubled the Abs Rel of ground-truth-scaled depth. Such
// directions (Hessian eigenvalue under min_observability x the largest) keep the given value.
// Full: the estimator's Ceres refinement of R and the direction of t.
#pragma once

#include "geometry/core/camera.h"
#include "geometry/core/types.h"
#include "geometry/refine/refine_relative_pose.h"

namespace twoview {

template <class T>
class OptionTable;

struct PolishOptions {
  bool refine_translation = true;  // false: rotation only, t direction kept
  // Matches within this Sampson error (px) of the given pose enter the first round; the
  // second round re-gates at `final_gate_px` around the polished pose.
  double gate_px = 3.0;
  double final_gate_px = 1.5;
  RefineOptions refine;  // loss, scale, max_matches (refine_translation is set here)
  int min_matches = 30;
  double min_observability = 0.05;  // rotation only: eigenvalue ratio of the kept directions
  int max_iterations = 20;          // rotation only: Gauss-Newton steps per round
  // Every field but `refine` (whose keys are RefineOptions::Table()'s).
  static const OptionTable<PolishOptions>& Table();
};

struct PolishResult {
  bool ok = false;              // false: too few matches or Ceres failed (pose unchanged)
  RelativePose cam1_from_cam0;  // |t| as given
  int num_matches = 0;          // in the last round
  // Median Sampson error (px) of the matches within gate_px, before and after.
  double median_sampson_before_px = 0, median_sampson_after_px = 0;
  double rotation_change_deg = 0, translation_change_deg = 0;
  // Rotation only: eigenvalues of the rotation Hessian over the largest (descending), and how
  // many directions were refined (those at or above min_observability).
  Eigen::Vector3d observability = Eigen::Vector3d::Zero();
  int refined_directions = 0;
  std::string detail;
};

// Throws std::invalid_argument when t = 0 or the matches are invalid (sizes, NaN).
PolishResult PolishPose(const Camera& cam0, const Camera& cam1, const Correspondences& matches,
                        const RelativePose& cam1_from_cam0, const PolishOptions& options = {});

}  // namespace twoview
