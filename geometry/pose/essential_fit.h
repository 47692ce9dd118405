// The core of a relative-pose estimate on normalized matches: RANSAC over a minimal
// essential-matrix solver, the pose from E by cheirality, and Ceres refinement on a looser set
// of matches. EstimateRelativePose runs it on all matches, the stability check on subsamples.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "geometry/core/normalized_matches.h"
#include "geometry/core/types.h"
#include "geometry/pose/fit_two_view_model.h"
#include "geometry/refine/refine_relative_pose.h"
#include "geometry/robust/ransac_options.h"
#include "geometry/solvers/essential_solver.h"

namespace twoview {

struct EssentialFit {
  Eigen::Matrix3d E = Eigen::Matrix3d::Zero();  // unit Frobenius norm
  RelativePose pose;
  std::vector<int> inliers;  // below the RANSAC threshold
  int ransac_iterations = 0;
  int local_optimizations = 0;
  RefineSummary refine;  // of the last RefineEssential
  int refine_matches = 0;
};

// RANSAC on the minimal solver, then the pose from E with cheirality. `confidence`: empty or
// one value per match (PROSAC). False: no E found.
bool RansacEssential(const NormalizedMatches& m, const std::vector<double>& confidence,
                     const RansacOptions& ransac, const EssentialSolverEntry& solver,
                     EssentialFit* fit);

// The same for the model of the loop: E as above (the solver); F by seven-point samples and
// the eight-point refit, the pose of the essential matrix nearest to F; H by four-point
// samples and the DLT refit, the decomposition with most of H's inliers in front of both
// cameras. `fit` holds E = [t]x R of that pose and its inliers (Sampson, as for E), so the
// refinement and every check after it run the same for the three. `model_solver` (F or H,
// optional): the caller's minimal solver in place of the seven- or four-point one.
bool RansacModelPose(TwoViewModel model, const NormalizedMatches& m,
                     const std::vector<double>& confidence, const RansacOptions& ransac,
                     const EssentialSolverEntry& solver, EssentialFit* fit,
                     const ModelSolverEntry* model_solver = nullptr);

// Ceres refinement on the matches within refine.threshold_factor * threshold_px of E (a
// looser set than RANSAC's inliers), kept when it keeps at least half the support.
void RefineEssential(const NormalizedMatches& m, double threshold_px, const RefineOptions& refine,
                     EssentialFit* fit);

// The matches the refinement (and the pose covariance) uses: Sampson error at `pose` below
// gate_px and triangulated in front of both cameras, evenly thinned to max_matches (0 = all).
// A wrong match can lie on its epipolar line yet triangulate behind a camera; such matches
// sit far from the inliers' depths and pull the pose like many inliers do (a handful among
// hundreds moves the translation by several times its spread on synthetic scenes).
std::vector<int> RefinementSet(const NormalizedMatches& m, const RelativePose& pose, double gate_px,
                               int max_matches);

}  // namespace twoview
