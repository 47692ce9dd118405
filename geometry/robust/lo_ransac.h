// LO-RANSAC for the essential matrix over OpenGV's five-point solvers (we own the loop because
// OpenGV's RANSAC cannot be seeded). MSAC scoring on the Sampson error in pixels, adaptive
// number of iterations, local optimization by iteratively reweighted eight-point on the
// inliers, seeded sampling, PROSAC ordering when matches carry a confidence.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opengv/types.hpp>

#include "geometry/solvers/essential_solvers.h"
#include "geometry/estimators/sampson_error.h"

namespace twoview {

struct LoRansacOptions {
  double threshold_px = 1.0;
  double confidence = 0.9999;
  int min_iterations = 50;
  int max_iterations = 10000;
  uint64_t seed = 0;
  bool local_optimization = true;
  bool use_prosac = true;  // only used when a confidence is given
  MinimalSolver solver = MinimalSolver::kStewenius;
  int lo_iterations = 4;   // reweighted eight-point refits per local optimization
};

struct LoRansacResult {
  bool success = false;
  Eigen::Matrix3d E = Eigen::Matrix3d::Zero();  // x1^T E x0 = 0, unit Frobenius norm
  std::vector<char> inliers;                    // Sampson error < threshold
  int num_inliers = 0;
  int iterations = 0;
  int num_local_optimizations = 0;
  double cost = 0;  // MSAC cost in px^2
};

// `f0`, `f1`: unit bearing vectors of the same matches as `m`. `confidence`: empty or one
// value per match (higher first in PROSAC).
LoRansacResult EstimateEssentialLoRansac(const NormalizedMatches& m,
                                         const opengv::bearingVectors_t& f0,
                                         const opengv::bearingVectors_t& f1,
                                         const std::vector<double>& confidence,
                                         const LoRansacOptions& options);

// Number of iterations for `confidence` given an inlier ratio and sample size.
int RequiredIterations(double inlier_ratio, double confidence, int sample_size, int min_it,
                       int max_it);

}  // namespace twoview
