// The pose path of the paper after matching: five-point LO-RANSAC -> pose from E with
// cheirality -> Ceres refinement, with degeneracy checks. Thresholds are in pixels.
#pragma once

#include <cstdint>

#include "geometry/core/camera.h"
#include "geometry/solvers/essential_solvers.h"
#include "geometry/core/types.h"

namespace twoview {

enum class RobustLoss { kNone, kHuber, kCauchy };

struct RansacOptions {
  double threshold_px = 1.0;     // Sampson error threshold (pixels) for MSAC scoring
  double confidence = 0.9999;    // for the adaptive number of iterations
  int min_iterations = 50;
  int max_iterations = 10000;
  uint64_t seed = 0;
  bool local_optimization = true;
  bool use_prosac = true;        // when matches carry a confidence
  MinimalSolver solver = MinimalSolver::kStewenius;  // OpenGV five-point solver
};

struct RefineOptions {
  bool enabled = true;
  RobustLoss loss = RobustLoss::kCauchy;
  double loss_scale_px = 1.0;
  // Refinement uses the matches within threshold_factor * RANSAC threshold (a looser set
  // than RANSAC's inliers; refining on the tight set biases the result).
  double threshold_factor = 3.0;
  int max_iterations = 50;
  // At most this many matches (evenly spread over the looser set) enter the refinement; dense
  // matchers give 10^5 matches whose extra precision is far below their systematic errors.
  // 0 = no limit.
  int max_matches = 20000;
  // false: the translation direction stays fixed and only the rotation is refined.
  bool refine_translation = true;
};

struct DegeneracyOptions {
  int min_matches = 15;          // fewer -> degenerate ("too few matches")
  int min_inliers = 12;
  // Pure rotation: when the rotation-only model (x1 ~ K1 R K0^-1 x0) explains at least this
  // fraction of the E inliers, the translation is unobservable.
  double rotation_inlier_ratio = 0.9;
  // Median triangulation angle (deg) of the inliers below this is also reported as
  // translation unobservable.
  double min_median_triangulation_angle_deg = 0.25;
  // Planar: when a homography explains at least this fraction of the E inliers the result is
  // still returned but flagged ("planar scene") in PoseResult::detail.
  double planar_inlier_ratio = 0.9;
  // The rotation-only and homography models count a match when its transfer error in image 1
  // is below this factor times the RANSAC (Sampson) threshold: a transfer error is 2-D and
  // one-sided, so it is larger than the Sampson distance of the same match.
  double model_threshold_factor = 2.0;
};

struct RelativePoseOptions {
  RansacOptions ransac;
  RefineOptions refine;
  DegeneracyOptions degeneracy;
};

// Estimates cam1_from_cam0 from pixel correspondences. Never throws on degenerate geometry
// (that is a status); throws std::invalid_argument on invalid input (sizes differ, NaN, bad
// intrinsics). Fills timings_ms with "ransac", "refine", "degeneracy".
PoseResult EstimateRelativePose(const Camera& cam0, const Camera& cam1,
                                const Correspondences& matches,
                                const RelativePoseOptions& options = {});

}  // namespace twoview
