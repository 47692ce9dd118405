// Pure rotation x1 ~ R x0 (the infinite homography of normalized points) for the robust loop:
// 2-point samples, transfer errors in pixels of image 1, the least-squares rotation as refit.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "geometry/core/normalized_matches.h"
#include "geometry/estimators/transfer_error.h"
#include "geometry/robust/iterated_fit.h"
#include "geometry/solvers/rotation_only.h"

namespace twoview {

class RotationEstimator {
 public:
  using Model = Eigen::Matrix3d;  // cam1_from_cam0 rotation
  explicit RotationEstimator(const NormalizedMatches& m) : m_(m) {}

  size_t size() const { return m_.size(); }
  int SampleSize() const { return 2; }
  void MinimalSolve(const std::vector<int>& sample, std::vector<Model>* models) const {
    const Model R = FitRotationTwoPoint(m_, sample);
    if (R.allFinite()) models->push_back(R);
  }
  double ErrorSq(const Model& R, size_t i) const { return TransferErrorSqPx(R, m_, i); }
  bool Refit(const Model&, const std::vector<int>& inliers, Model* R) const {
    if (inliers.size() < 2) return false;
    *R = FitRotationOnly(m_, inliers);
    return R->allFinite();
  }

 private:
  const NormalizedMatches& m_;
};

// The rotation that explains most of the indexed matches (SampledFitSupport).
inline FitSupport<Eigen::Matrix3d> RotationOnlySupport(const NormalizedMatches& m,
                                                       const std::vector<int>& idx,
                                                       double threshold_px) {
  return SampledFitSupport(RotationEstimator(m), idx, threshold_px);
}

}  // namespace twoview
