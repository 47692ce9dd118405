// Homography x1 ~ H x0 between normalized points for the robust loop: 4-point DLT samples,
// transfer errors in pixels of image 1, the least-squares DLT on the inliers as refit.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "geometry/core/normalized_matches.h"
#include "geometry/estimators/transfer_error.h"
#include "geometry/robust/iterated_fit.h"
#include "geometry/solvers/homography_dlt.h"

namespace twoview {

class HomographyEstimator {
 public:
  using Model = Eigen::Matrix3d;
  explicit HomographyEstimator(const NormalizedMatches& m) : m_(m) {}

  size_t size() const { return m_.size(); }
  int SampleSize() const { return 4; }
  void MinimalSolve(const std::vector<int>& sample, std::vector<Model>* models) const {
    Model H;
    if (FitHomography(m_, sample, &H)) models->push_back(H);
  }
  double ErrorSq(const Model& H, size_t i) const { return TransferErrorSqPx(H, m_, i); }
  bool Refit(const Model&, const std::vector<int>& inliers, Model* H) const {
    return FitHomography(m_, inliers, H);
  }

 private:
  const NormalizedMatches& m_;
};

// The homography that explains most of the indexed matches (SampledFitSupport).
inline FitSupport<Eigen::Matrix3d> HomographySupport(const NormalizedMatches& m,
                                                     const std::vector<int>& idx,
                                                     double threshold_px) {
  return SampledFitSupport(HomographyEstimator(m), idx, threshold_px);
}

}  // namespace twoview
