// Homography x1 ~ H x0 between normalized points for the robust loop: 4-point DLT samples,
// transfer errors in pixels of image 1, the least-squares DLT on the inliers as refit.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "geometry/core/normalized_matches.h"
#include "geometry/estimators/transfer_error.h"
#include "geometry/robust/iterated_fit.h"
#include "geometry/solvers/homography_dlt.h"
#include "geometry/solvers/model_solver.h"

namespace twoview {

class HomographyEstimator {
 public:
  using Model = Eigen::Matrix3d;
  // `solver`: the caller's minimal solver in place of the four-point DLT (not owned).
  explicit HomographyEstimator(const NormalizedMatches& m, const ModelSolverEntry* solver = nullptr)
      : m_(m), solver_(solver) {}

  size_t size() const { return m_.size(); }
  int SampleSize() const { return solver_ ? solver_->sample_size : kHomographyMinimalSample; }
  void MinimalSolve(const std::vector<int>& sample, std::vector<Model>* models) const {
    if (solver_) return solver_->Solve(m_.x0, m_.x1, sample, models);
    Model H;
    if (FitHomography(m_, sample, &H)) models->push_back(H);
  }
  double ErrorSq(const Model& H, size_t i) const { return TransferErrorSqPx(H, m_, i); }
  bool Refit(const Model&, const std::vector<int>& inliers, Model* H) const {
    return FitHomography(m_, inliers, H);
  }

 private:
  const NormalizedMatches& m_;
  const ModelSolverEntry* solver_;
};

// The homography that explains most of the indexed matches (SampledFitSupport).
inline FitSupport<Eigen::Matrix3d> HomographySupport(const NormalizedMatches& m,
                                                     const std::vector<int>& idx,
                                                     double threshold_px) {
  return SampledFitSupport(HomographyEstimator(m), idx, threshold_px);
}

}  // namespace twoview
