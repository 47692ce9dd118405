// What the essential and fundamental estimators of the robust loop share: Sampson errors in
// pixels of a 3x3 epipolar matrix M between normalized points (x1^T M x0 = 0, sampson_error.h),
// scored on a structure-of-arrays copy in the loop's random order, and the weights 1 / den of
// the reweighted eight-point refit (they turn the algebraic error into the Sampson error).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "geometry/core/normalized_matches.h"
#include "geometry/estimators/sampson_block.h"
#include "geometry/estimators/sampson_error.h"

namespace twoview {

class EpipolarScoring {
 public:
  explicit EpipolarScoring(const NormalizedMatches& m) : m_(m) {}

  // Structure of arrays in scoring order, cache-friendly for the hot loop.
  void PrepareScoring(const std::vector<int>& order);
  class Kernel {
   public:
    Kernel(const Eigen::Matrix3d& M, const EpipolarScoring& d)
        : d_(d), M_(M), w_(SampsonWeightsOf(d.m_)) {}
    // min(Sampson^2, cap_sq) of the k-th datum in scoring order, without a division for
    // data above the cap (and the cap where the error is not measurable: sampson_error.h).
    double operator()(size_t k, double cap_sq) const {
      return CappedSampsonErrorSq(
          SampsonTermsOf(M_, d_.u0_[k], d_.v0_[k], d_.u1_[k], d_.v1_[k], w_), cap_sq);
    }
    // The same values for k in [begin, end) into out[0, end - begin), bit for bit, in vector
    // registers (sampson_block.h: the robust loop scores blocks of data this way).
    void Block(size_t begin, size_t end, double cap_sq, double* out) const {
      Block(begin, end, cap_sq, out, nullptr);
    }
    // Block, and the uncapped errors (SampsonErrorSqPx's values: +infinity where den is not
    // positive) into errors[0, end - begin) unless it is null: the inlier flags come from them.
    void Block(size_t begin, size_t end, double cap_sq, double* out, double* errors) const {
      SampsonBlock(M_, w_, d_.u0_.data() + begin, d_.v0_.data() + begin, d_.u1_.data() + begin,
                   d_.v1_.data() + begin, end - begin, cap_sq, out, errors);
    }

   private:
    const EpipolarScoring& d_;
    Eigen::Matrix3d M_;
    SampsonWeights w_;
  };
  Kernel ScoringKernel(const Eigen::Matrix3d& M) const { return Kernel(M, *this); }

  // The refit's data and weights 1 / den: the inliers whose error is measurable.
  void RefitWeights(const Eigen::Matrix3d& M, const std::vector<int>& inliers,
                    std::vector<int>* idx, std::vector<double>* weights) const;
  // RefitWeights normalized to mean 1 (a well-scaled normal matrix); false below 8 data.
  bool NormalizedRefitWeights(const Eigen::Matrix3d& M, const std::vector<int>& inliers,
                              std::vector<int>* idx, std::vector<double>* weights) const;

 private:
  const NormalizedMatches& m_;
  std::vector<double> u0_, v0_, u1_, v1_;
};

}  // namespace twoview
