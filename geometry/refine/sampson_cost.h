// The refinement's residual (geometry/refine/refine_relative_pose.h): the signed Sampson error
// of one match (geometry/estimators/sampson_error.h) as a Ceres cost over the ambient
// quaternion (x, y, z, w) and the translation, with its analytic Jacobian through E = [t]x R.
// E and its derivatives are computed once per evaluation point by EssentialCallback rather
// than once per residual, as autodiff would: several times faster.
#pragma once

#include <ceres/ceres.h>
#include <ceres/evaluation_callback.h>
#include <Eigen/Core>

#include "geometry/estimators/sampson_error.h"

namespace twoview {

// E = [t]x R(q) and its derivatives with respect to q and t, at one point.
struct EssentialJet {
  using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
  RowMat3 E;
  Eigen::Matrix<double, 9, 4, Eigen::RowMajor> dE_dq;
  Eigen::Matrix<double, 9, 3, Eigen::RowMajor> dE_dt;
  double q[4], t[3];

  void Compute(const double* qv, const double* tv);
  bool Matches(const double* qv, const double* tv) const;
};

// Keeps the EssentialJet of the parameter blocks q, t current before each evaluation.
class EssentialCallback : public ceres::EvaluationCallback {
 public:
  EssentialCallback(const double* q, const double* t) : q_(q), t_(t) { jet.Compute(q, t); }
  void PrepareForEvaluation(bool, bool new_point) override {
    if (new_point || !jet.Matches(q_, t_)) jet.Compute(q_, t_);
  }
  EssentialJet jet;

 private:
  const double* q_;
  const double* t_;
};

// Signed Sampson error in pixels of the match x0 <-> x1 (normalized coordinates). Where the
// error is not measurable (sampson_error.h) Evaluate returns false: Ceres then rejects the
// step that led there (or fails at the start, and the pose stays unrefined).
class SampsonCost : public ceres::SizedCostFunction<1, 4, 3> {
 public:
  SampsonCost(const Eigen::Vector2d& x0, const Eigen::Vector2d& x1, const SampsonWeights& w,
              const EssentialCallback* cache)
      : u0_(x0.x()), v0_(x0.y()), u1_(x1.x()), v1_(x1.y()), w_(w), cache_(cache) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  double u0_, v0_, u1_, v1_;
  SampsonWeights w_;
  const EssentialCallback* cache_;
};

}  // namespace twoview
