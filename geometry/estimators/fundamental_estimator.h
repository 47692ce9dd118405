// The fundamental-matrix estimator of the robust loop (geometry/robust/lo_ransac.h): seven-point
// minimal samples (up to three F each), Sampson errors in pixels, local optimisation by the
// reweighted eight-point fit, scoring as the essential estimator's (epipolar_scoring.h). F is
// in normalized coordinates, x1n^T F x0n = 0, so that the errors, the threshold and the refit
// are those of the essential estimator; without the essential constraint it also fits cameras
// whose intrinsics are wrong.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "geometry/core/normalized_matches.h"
#include "geometry/estimators/epipolar_scoring.h"
#include "geometry/estimators/sampson_error.h"
#include "geometry/solvers/model_solver.h"

namespace twoview {

class FundamentalEstimator {
 public:
  using Model = Eigen::Matrix3d;

  // `solver`: the caller's minimal solver in place of the seven-point one (not owned).
  explicit FundamentalEstimator(const NormalizedMatches& m,
                                const ModelSolverEntry* solver = nullptr)
      : m_(m), scoring_(m), solver_(solver) {}

  size_t size() const { return m_.size(); }
  int SampleSize() const { return solver_ ? solver_->sample_size : kFundamentalMinimalSample; }
  int RefitSize() const { return 8; }
  void MinimalSolve(const std::vector<int>& sample, std::vector<Model>* models) const;
  double ErrorSq(const Model& F, size_t i) const { return SampsonErrorSqPx(F, m_, i); }
  bool Refit(const Model& F, const std::vector<int>& inliers, Model* refit) const;

  void PrepareScoring(const std::vector<int>& order) { scoring_.PrepareScoring(order); }
  using Kernel = EpipolarScoring::Kernel;
  Kernel ScoringKernel(const Model& F) const { return scoring_.ScoringKernel(F); }

 private:
  const NormalizedMatches& m_;
  EpipolarScoring scoring_;
  const ModelSolverEntry* solver_;
};

}  // namespace twoview
