// Homography x1 ~ H x0 between normalized points for the robust loop: 4-point DLT samples,
// transfer errors in pixels of image 1, the least-squares DLT on the inliers as refit.
#pragma once

#include <algorithm>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "geometry/core/normalized_matches.h"
#include "geometry/estimators/transfer_error.h"
#include "geometry/robust/iterated_fit.h"
#include "geometry/robust/samplers.h"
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

// The homography that explains most of the indexed matches: IteratedFitSupport started from
// all of them and from the support of a few 4-point samples. A least-squares start alone is
// pulled off the plane by the few wrong matches among an E's inliers (synthetic planar
// scenes: 3 of 40 found under 3 % support); with 90 % of the matches on a plane, 16 samples
// (drawn with a fixed seed) all miss it with probability 0.35^16 < 1e-7.
inline FitSupport<Eigen::Matrix3d> HomographySupport(const NormalizedMatches& m, const std::vector<int>& idx,
                                                     double threshold_px) {
  const HomographyEstimator est(m);
  FitSupport<Eigen::Matrix3d> best = IteratedFitSupport(est, idx, threshold_px);
  const int n = static_cast<int>(idx.size());
  if (n < 8) return best;
  std::mt19937_64 rng(0x5eed);
  std::vector<int> sample(4), support;
  std::vector<Eigen::Matrix3d> models;
  const double thr_sq = threshold_px * threshold_px;
  for (int trial = 0; trial < 16; ++trial) {
    int pos[4];
    DrawDistinct(rng, n, 4, pos);
    for (int k = 0; k < 4; ++k) sample[k] = idx[pos[k]];
    models.clear();
    est.MinimalSolve(sample, &models);
    for (const Eigen::Matrix3d& H : models) {
      support.clear();
      for (int i : idx) {
        if (est.ErrorSq(H, i) < thr_sq) support.push_back(i);
      }
      if (static_cast<int>(support.size()) <= std::max(best.num_inliers, 3)) continue;
      const auto fit = IteratedFitSupport(est, idx, threshold_px, 5, &support);
      if (fit.num_inliers > best.num_inliers) best = fit;
    }
  }
  return best;
}

}  // namespace twoview
