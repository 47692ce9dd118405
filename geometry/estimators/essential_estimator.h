// The essential-matrix estimator of the robust loop (geometry/robust/lo_ransac.h): minimal
// samples solved by a registered solver (geometry/solvers/essential_solver.h), residuals are
// Sampson errors in pixels, local optimisation by iteratively reweighted eight-point (the
// weights 1/den turn the algebraic error into the Sampson error, so the iteration approaches
// the Sampson optimum). Scoring runs on a structure-of-arrays copy in the loop's random order.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <opengv/types.hpp>

#include "geometry/core/normalized_matches.h"
#include "geometry/estimators/epipolar_scoring.h"
#include "geometry/estimators/sampson_error.h"
#include "geometry/solvers/essential_solver.h"

namespace twoview {

class EssentialEstimator {
 public:
  using Model = Eigen::Matrix3d;  // x1^T E x0 = 0

  // `f0`, `f1`: unit bearing vectors of the matches of `m`. The references must outlive the
  // estimator.
  EssentialEstimator(const NormalizedMatches& m, const opengv::bearingVectors_t& f0,
                     const opengv::bearingVectors_t& f1, const EssentialSolverEntry& solver)
      : m_(m), f0_(f0), f1_(f1), solver_(solver), scoring_(m) {}

  size_t size() const { return m_.size(); }
  int SampleSize() const { return solver_.sample_size; }
  int RefitSize() const { return 8; }
  void MinimalSolve(const std::vector<int>& sample, std::vector<Model>* models) const {
    solver_.solve(f0_, f1_, sample, models);
  }
  double ErrorSq(const Model& E, size_t i) const { return SampsonErrorSqPx(E, m_, i); }
  bool Refit(const Model& E, const std::vector<int>& inliers, Model* refit) const;
  // The refit's data and weights 1 / den (Sampson's denominator, sampson_error.h): the
  // inliers whose error is measurable, before the weights are normalized to mean 1.
  void RefitWeights(const Model& E, const std::vector<int>& inliers, std::vector<int>* idx,
                    std::vector<double>* weights) const {
    scoring_.RefitWeights(E, inliers, idx, weights);
  }

  // Scoring on a structure-of-arrays copy in the loop's order (epipolar_scoring.h).
  void PrepareScoring(const std::vector<int>& order) { scoring_.PrepareScoring(order); }
  using Kernel = EpipolarScoring::Kernel;
  Kernel ScoringKernel(const Model& E) const { return scoring_.ScoringKernel(E); }

 private:
  const NormalizedMatches& m_;
  const opengv::bearingVectors_t& f0_;
  const opengv::bearingVectors_t& f1_;
  const EssentialSolverEntry& solver_;
  EpipolarScoring scoring_;
};

}  // namespace twoview
