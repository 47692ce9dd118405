#include "geometry/refine/refine_relative_pose.h"

#include <cmath>
#include <memory>

#include <ceres/ceres.h>
#include <ceres/evaluation_callback.h>
#include <ceres/manifold.h>
#include <ceres/sphere_manifold.h>
#include <Eigen/Geometry>

namespace twoview {

namespace {

using Mat94 = Eigen::Matrix<double, 9, 4, Eigen::RowMajor>;
using Mat93 = Eigen::Matrix<double, 9, 3, Eigen::RowMajor>;
using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

// E = [t]x R(q) and its derivatives with respect to the ambient quaternion (x, y, z, w) and t.
// Computing them once per evaluation point (instead of once per residual, as autodiff would)
// makes the refinement several times faster.
struct EssentialJet {
  RowMat3 E;
  Mat94 dE_dq;
  Mat93 dE_dt;
  double q[4], t[3];

  void Compute(const double* qv, const double* tv) {
    for (int k = 0; k < 4; ++k) q[k] = qv[k];
    for (int k = 0; k < 3; ++k) t[k] = tv[k];
    const double x = q[0], y = q[1], z = q[2], w = q[3];
    RowMat3 R;
    R << 1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w), 2 * (x * y + z * w),
        1 - 2 * (x * x + z * z), 2 * (y * z - x * w), 2 * (x * z - y * w), 2 * (y * z + x * w),
        1 - 2 * (x * x + y * y);
    RowMat3 dR[4];
    dR[0] << 0, y, z, y, -2 * x, -w, z, w, -2 * x;
    dR[1] << -2 * y, x, w, x, 0, z, -w, z, -2 * y;
    dR[2] << -2 * z, -w, x, w, -2 * z, y, x, y, 0;
    dR[3] << 0, -z, y, z, 0, -x, -y, x, 0;
    RowMat3 S;
    S << 0, -t[2], t[1], t[2], 0, -t[0], -t[1], t[0], 0;
    E = S * R;
    for (int k = 0; k < 4; ++k) {
      const RowMat3 d = 2.0 * (S * dR[k]);
      for (int e = 0; e < 9; ++e) dE_dq(e, k) = d.data()[e];
    }
    for (int k = 0; k < 3; ++k) {
      RowMat3 Sk = RowMat3::Zero();
      const int i = (k + 1) % 3, j = (k + 2) % 3;  // [e_k]x has +1 at (j, i), -1 at (i, j)
      Sk(j, i) = 1;
      Sk(i, j) = -1;
      const RowMat3 d = Sk * R;
      for (int e = 0; e < 9; ++e) dE_dt(e, k) = d.data()[e];
    }
  }

  bool Matches(const double* qv, const double* tv) const {
    return q[0] == qv[0] && q[1] == qv[1] && q[2] == qv[2] && q[3] == qv[3] && t[0] == tv[0] &&
           t[1] == tv[1] && t[2] == tv[2];
  }
};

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

// Signed Sampson error in pixels of one match, analytic Jacobian through E.
class SampsonCost : public ceres::SizedCostFunction<1, 4, 3> {
 public:
  SampsonCost(const Eigen::Vector2d& x0, const Eigen::Vector2d& x1, const NormalizedMatches& m,
              const EssentialCallback* cache)
      : x0_{x0.x(), x0.y(), 1.0},
        x1_{x1.x(), x1.y(), 1.0},
        w0x_(m.inv_fx0_sq),
        w0y_(m.inv_fy0_sq),
        w1x_(m.inv_fx1_sq),
        w1y_(m.inv_fy1_sq),
        cache_(cache) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    // Ceres evaluates at the user's parameter values after PrepareForEvaluation; fall back to
    // a local computation should it ever pass other values.
    EssentialJet local;
    const EssentialJet* jet = &cache_->jet;
    if (!jet->Matches(parameters[0], parameters[1])) {
      local.Compute(parameters[0], parameters[1]);
      jet = &local;
    }
    const RowMat3& E = jet->E;
    const double* u = x0_;
    const double* v = x1_;
    const double a0 = E(0, 0) * u[0] + E(0, 1) * u[1] + E(0, 2);
    const double a1 = E(1, 0) * u[0] + E(1, 1) * u[1] + E(1, 2);
    const double a2 = E(2, 0) * u[0] + E(2, 1) * u[1] + E(2, 2);
    const double b0 = E(0, 0) * v[0] + E(1, 0) * v[1] + E(2, 0);
    const double b1 = E(0, 1) * v[0] + E(1, 1) * v[1] + E(2, 1);
    const double r = v[0] * a0 + v[1] * a1 + a2;
    const double den = a0 * a0 * w1x_ + a1 * a1 * w1y_ + b0 * b0 * w0x_ + b1 * b1 * w0y_ + 1e-30;
    const double inv_sqrt = 1.0 / std::sqrt(den);
    residuals[0] = r * inv_sqrt;
    if (jacobians == nullptr || (jacobians[0] == nullptr && jacobians[1] == nullptr)) return true;
    // d(residual)/dE_ij, row-major.
    const double c = -r * inv_sqrt / den;  // -0.5 r den^-1.5 times the factor 2 of d(den)
    const double ra[3] = {a0 * w1x_, a1 * w1y_, 0.0};
    const double cb[3] = {b0 * w0x_, b1 * w0y_, 0.0};
    Eigen::Matrix<double, 1, 9> g;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        g(3 * i + j) = v[i] * u[j] * inv_sqrt + c * (u[j] * ra[i] + v[i] * cb[j]);
      }
    }
    if (jacobians[0]) {
      Eigen::Map<Eigen::Matrix<double, 1, 4>> J(jacobians[0]);
      J = g * jet->dE_dq;
    }
    if (jacobians[1]) {
      Eigen::Map<Eigen::Matrix<double, 1, 3>> J(jacobians[1]);
      J = g * jet->dE_dt;
    }
    return true;
  }

 private:
  double x0_[3], x1_[3];
  double w0x_, w0y_, w1x_, w1y_;
  const EssentialCallback* cache_;
};

std::unique_ptr<ceres::LossFunction> MakeLoss(RobustLoss loss, double scale_px) {
  switch (loss) {
    case RobustLoss::kHuber:
      return std::make_unique<ceres::HuberLoss>(scale_px);
    case RobustLoss::kCauchy:
      return std::make_unique<ceres::CauchyLoss>(scale_px);
    case RobustLoss::kNone:
      break;
  }
  return nullptr;
}

}  // namespace

const OptionTable<RefineOptions>& RefineOptions::Table() {
  using O = RefineOptions;
  static const OptionTable<O> table =
      OptionTable<O>()
          .Add("refine", &O::enabled, "Ceres refinement of the pose on a looser set of matches")
          .AddChoice("refine_loss", &O::loss,
                     {{"none", RobustLoss::kNone},
                      {"huber", RobustLoss::kHuber},
                      {"cauchy", RobustLoss::kCauchy}},
                     "robust loss of the refinement")
          .Alias("loss")
          .Add("loss_scale_px", &O::loss_scale_px, "scale of the robust loss in pixels", Positive())
          .Add("refine_threshold_factor", &O::threshold_factor,
               "refine on the matches within this factor times the RANSAC threshold", Positive())
          .Add("refine_max_iterations", &O::max_iterations, "Ceres iteration cap", PositiveInt())
          .Add("refine_max_matches", &O::max_matches,
               "at most this many matches (evenly spread) enter the refinement; 0 = all",
               AtLeast(0))
          .Add("refine_translation", &O::refine_translation,
               "refine the translation direction too (false: rotation only)");
  return table;
}

bool RefineRelativePose(const NormalizedMatches& m, const std::vector<int>& idx,
                        const RefineOptions& options, RelativePose* pose, RefineSummary* summary) {
  if (idx.size() < 6 || !(pose->t.norm() > 0)) return false;
  const Eigen::Quaterniond q0(pose->R);
  double q[4] = {q0.x(), q0.y(), q0.z(), q0.w()};
  Eigen::Vector3d t = pose->t.normalized();

  std::unique_ptr<ceres::LossFunction> loss = MakeLoss(options.loss, options.loss_scale_px);
  EssentialCallback callback(q, t.data());
  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.evaluation_callback = &callback;
  problem_options.disable_all_safety_checks = true;  // blocks are built here, known valid
  ceres::Problem problem(problem_options);
  for (int i : idx) {
    problem.AddResidualBlock(new SampsonCost(m.x0[i], m.x1[i], m, &callback), loss.get(), q,
                             t.data());
  }
  problem.SetManifold(q, new ceres::EigenQuaternionManifold());
  problem.SetManifold(t.data(), new ceres::SphereManifold<3>());
  if (!options.refine_translation) problem.SetParameterBlockConstant(t.data());

  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.num_threads = 1;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  solver_options.function_tolerance = 1e-6;
  solver_options.gradient_tolerance = 1e-12;
  solver_options.parameter_tolerance = 1e-8;
  ceres::Solver::Summary ceres_summary;
  ceres::Solve(solver_options, &problem, &ceres_summary);

  if (summary) {
    summary->initial_cost = ceres_summary.initial_cost;
    summary->final_cost = ceres_summary.final_cost;
    summary->iterations = static_cast<int>(ceres_summary.iterations.size());
    summary->usable = ceres_summary.IsSolutionUsable();
  }
  const Eigen::Quaterniond qr(q[3], q[0], q[1], q[2]);
  if (!ceres_summary.IsSolutionUsable() || !t.allFinite() || !qr.coeffs().allFinite()) {
    return false;
  }
  pose->R = qr.normalized().toRotationMatrix();
  pose->t = t.normalized();
  return true;
}

}  // namespace twoview
