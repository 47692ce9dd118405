// Every option of the relative-pose path (geometry/pose/estimate_relative_pose.h) in one
// struct and one flat table: RANSAC, the minimal solver, refinement, degeneracy checks, the
// pose's uncertainty, the stability check.
#pragma once

#include <string>

#include "geometry/pose/degeneracy.h"
#include "geometry/pose/pose_stability.h"
#include "geometry/refine/pose_covariance.h"
#include "geometry/refine/refine_relative_pose.h"
#include "geometry/robust/ransac_options.h"
#include "geometry/util/options.h"

namespace twoview {

struct RelativePoseOptions {
  RansacOptions ransac;
  // The model of the robust loop (geometry/pose/essential_fit.h, RansacModelPose): "E" (the
  // minimal solver below), "F" (seven-point samples; the pose of the nearest essential matrix)
  // or "H" (four-point samples; the homography's decomposition with most matches in front).
  // Refinement, checks and uncertainty are the same for all three.
  std::string model = "E";
  // A name of EssentialSolvers(), for model E. Our Nister + Sturm: 4-5x faster than OpenGV's
  // Stewenius per call and more accurate at small baselines (docs/solvers.md), with the same
  // poses on every set (docs/studies/solver_default.yaml); the pose pipeline runs it 11 times
  // per pair with the stability check.
  std::string solver = "nister-sturm";
  RefineOptions refine;
  DegeneracyOptions degeneracy;
  UncertaintyOptions uncertainty;
  StabilityOptions stability;

  // Every field above, with flat keys (threshold_px, solver, refine_loss, min_inliers, ...).
  static const OptionTable<RelativePoseOptions>& Table();
};

}  // namespace twoview
