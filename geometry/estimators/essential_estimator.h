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
      : m_(m), f0_(f0), f1_(f1), solver_(solver) {}

  size_t size() const { return m_.size(); }
  int SampleSize() const { return solver_.sample_size; }
  int RefitSize() const { return 8; }
  void MinimalSolve(const std::vector<int>& sample, std::vector<Model>* models) const {
    solver_.solve(f0_, f1_, sample, models);
  }
  double ErrorSq(const Model& E, size_t i) const { return SampsonErrorSqPx(E, m_, i); }
  bool Refit(const Model& E, const std::vector<int>& inliers, Model* refit) const;

  // Structure of arrays in scoring order, cache-friendly for the hot loop.
  void PrepareScoring(const std::vector<int>& order);
  class Kernel {
   public:
    Kernel(const Model& E, const EssentialEstimator& est) : d_(est) {
      e00 = E(0, 0), e01 = E(0, 1), e02 = E(0, 2);
      e10 = E(1, 0), e11 = E(1, 1), e12 = E(1, 2);
      e20 = E(2, 0), e21 = E(2, 1), e22 = E(2, 2);
    }
    // min(Sampson^2, cap_sq) of the k-th datum in scoring order, without a division for
    // data above the cap.
    double operator()(size_t k, double cap_sq) const {
      const double u0 = d_.u0_[k], v0 = d_.v0_[k], u1 = d_.u1_[k], v1 = d_.v1_[k];
      const double a0 = e00 * u0 + e01 * v0 + e02;
      const double a1 = e10 * u0 + e11 * v0 + e12;
      const double a2 = e20 * u0 + e21 * v0 + e22;
      const double b0 = e00 * u1 + e10 * v1 + e20;
      const double b1 = e01 * u1 + e11 * v1 + e21;
      const double r = u1 * a0 + v1 * a1 + a2;
      const double den = a0 * a0 * d_.m_.inv_fx1_sq + a1 * a1 * d_.m_.inv_fy1_sq +
                         b0 * b0 * d_.m_.inv_fx0_sq + b1 * b1 * d_.m_.inv_fy0_sq;
      const double r2 = r * r;  // r^2 / den < cap  <=>  r^2 < cap den (den >= 0)
      return r2 < cap_sq * den ? r2 / den : cap_sq;
    }

   private:
    const EssentialEstimator& d_;
    double e00, e01, e02, e10, e11, e12, e20, e21, e22;
  };
  Kernel ScoringKernel(const Model& E) const { return Kernel(E, *this); }

 private:
  const NormalizedMatches& m_;
  const opengv::bearingVectors_t& f0_;
  const opengv::bearingVectors_t& f1_;
  const EssentialSolverEntry& solver_;
  std::vector<double> u0_, v0_, u1_, v1_;
};

}  // namespace twoview
