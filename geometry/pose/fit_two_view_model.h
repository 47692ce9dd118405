// One robust loop, three models: the essential matrix (EstimateRelativePose, the whole pose
// estimator), the fundamental matrix (seven-point samples, eight-point refit) and the
// homography (four-point samples, DLT refit), all in LO-RANSAC (geometry/robust/lo_ransac.h)
// with the same options, sampler and scorer. F and H are fitted between normalized points
// (Sampson and transfer errors in pixels) and returned in pixels too.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "geometry/core/camera.h"
#include "geometry/core/types.h"
#include "geometry/robust/ransac_options.h"
#include "geometry/solvers/model_solver.h"

namespace twoview {

enum class TwoViewModel { kEssential, kFundamental, kHomography };
// "E" | "F" | "H"; throws std::invalid_argument naming the value.
TwoViewModel TwoViewModelFromString(const std::string& name);
// Empty when `name` is a model, else the message (the option table's check).
std::string TwoViewModelProblem(const std::string& name);
const char* ToString(TwoViewModel model);
// The sample the robust loop draws for F or H: `solver`'s when given, else the minimal one of
// the model's own solver (7 for F, 4 for H). Throws std::invalid_argument naming the solver when
// it has no solve function or a sample smaller than that minimal one, and for kEssential (whose
// sample is its EssentialSolverEntry's).
int ModelSampleSize(TwoViewModel model, const ModelSolverEntry* solver);

struct ModelFitResult {
  bool ok = false;
  TwoViewModel model = TwoViewModel::kFundamental;
  // F: x1n^T F x0n = 0; H: x1n ~ H x0n (normalized coordinates).
  Eigen::Matrix3d normalized = Eigen::Matrix3d::Zero();
  // Between pixels of the cameras' pinhole parts: F = K1^-T Fn K0^-1 at unit Frobenius norm
  // (FundamentalFromEssential's scaling); H = K1 Hn K0^-1 with H(2, 2) = 1.
  Eigen::Matrix3d pixels = Eigen::Matrix3d::Zero();
  std::vector<char> inliers;  // per match: error below the threshold
  int num_inliers = 0, iterations = 0, num_local_optimizations = 0;
  double cost = 0;             // MSAC cost (px^2)
  double median_error_px = 0;  // Sampson (F) or transfer (H) error of the inliers
  // F only: the pose of the essential matrix closest to Fn, by cheirality on the inliers
  // (the classical "F, then E from the intrinsics" route).
  std::optional<RelativePose> cam1_from_cam0;
  double time_ms = 0;
};

// F or H from pixel matches (not ok with no more matches than a sample); throws
// std::invalid_argument for kEssential (the pose estimator, EstimateRelativePose, fits E), for
// invalid options and for a `solver` without a solve function or with a sample smaller than
// the model's minimal one (7 for F, 4 for H). `solver`: the caller's minimal solver in place
// of the seven- or four-point one; its exceptions reach the caller.
ModelFitResult FitTwoViewModel(TwoViewModel model, const Camera& cam0, const Camera& cam1,
                               const Correspondences& matches, const RansacOptions& options,
                               const ModelSolverEntry* solver = nullptr);

}  // namespace twoview
