#include "geometry/refine/refine_relative_pose.h"

#include <cmath>
#include <memory>

#include <ceres/ceres.h>
#include <ceres/manifold.h>
#include <ceres/sphere_manifold.h>
#include <Eigen/Geometry>

#include "geometry/refine/sampson_cost.h"

namespace twoview {

namespace {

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

void EvaluateRefineLoss(const RefineOptions& options, double s, double rho[3]) {
  const std::unique_ptr<ceres::LossFunction> loss = MakeLoss(options.loss, options.loss_scale_px);
  if (!loss) {
    rho[0] = s, rho[1] = 1, rho[2] = 0;
    return;
  }
  loss->Evaluate(s, rho);
}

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
  const SampsonWeights weights = SampsonWeightsOf(m);
  for (int i : idx) {
    problem.AddResidualBlock(new SampsonCost(m.x0[i], m.x1[i], weights, &callback), loss.get(), q,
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
