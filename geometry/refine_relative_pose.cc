#include "geometry/refine_relative_pose.h"

#include <cmath>
#include <memory>

#include <Eigen/Geometry>
#include <ceres/ceres.h>
#include <ceres/manifold.h>
#include <ceres/sphere_manifold.h>

namespace twoview {

namespace {

// Signed Sampson error in pixels of one match for E = [t]x R(q).
struct SampsonResidual {
  SampsonResidual(const Eigen::Vector2d& x0, const Eigen::Vector2d& x1,
                  const NormalizedMatches& m)
      : u0(x0.x()), v0(x0.y()), u1(x1.x()), v1(x1.y()),
        w0x(m.inv_fx0_sq), w0y(m.inv_fy0_sq), w1x(m.inv_fx1_sq), w1y(m.inv_fy1_sq) {}

  template <typename T>
  bool operator()(const T* q_xyzw, const T* t, T* residual) const {
    const Eigen::Quaternion<T> q(q_xyzw[3], q_xyzw[0], q_xyzw[1], q_xyzw[2]);
    const Eigen::Matrix<T, 3, 3> R = q.normalized().toRotationMatrix();
    Eigen::Matrix<T, 3, 3> S;
    S << T(0), -t[2], t[1], t[2], T(0), -t[0], -t[1], t[0], T(0);
    const Eigen::Matrix<T, 3, 3> E = S * R;
    const Eigen::Matrix<T, 3, 1> x0h(T(u0), T(v0), T(1));
    const Eigen::Matrix<T, 3, 1> x1h(T(u1), T(v1), T(1));
    const Eigen::Matrix<T, 3, 1> a = E * x0h;
    const Eigen::Matrix<T, 3, 1> b = E.transpose() * x1h;
    const T r = x1h.dot(a);
    const T den = a(0) * a(0) * w1x + a(1) * a(1) * w1y + b(0) * b(0) * w0x + b(1) * b(1) * w0y;
    residual[0] = r / sqrt(den + T(1e-30));
    return true;
  }

  double u0, v0, u1, v1, w0x, w0y, w1x, w1y;
};

std::unique_ptr<ceres::LossFunction> MakeLoss(RobustLoss loss, double scale_px) {
  switch (loss) {
    case RobustLoss::kHuber: return std::make_unique<ceres::HuberLoss>(scale_px);
    case RobustLoss::kCauchy: return std::make_unique<ceres::CauchyLoss>(scale_px);
    case RobustLoss::kNone: break;
  }
  return nullptr;
}

}  // namespace

bool RefineRelativePose(const NormalizedMatches& m, const std::vector<int>& idx,
                        const RefineOptions& options, RelativePose* pose,
                        RefineSummary* summary) {
  if (idx.size() < 6 || !(pose->t.norm() > 0)) return false;
  const Eigen::Quaterniond q0(pose->R);
  double q[4] = {q0.x(), q0.y(), q0.z(), q0.w()};
  Eigen::Vector3d t = pose->t.normalized();

  std::unique_ptr<ceres::LossFunction> loss = MakeLoss(options.loss, options.loss_scale_px);
  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.manifold_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  for (int i : idx) {
    auto* cost = new ceres::AutoDiffCostFunction<SampsonResidual, 1, 4, 3>(
        new SampsonResidual(m.x0[i], m.x1[i], m));
    problem.AddResidualBlock(cost, loss.get(), q, t.data());
  }
  problem.SetManifold(q, new ceres::EigenQuaternionManifold());
  problem.SetManifold(t.data(), new ceres::SphereManifold<3>());

  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.num_threads = 1;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  solver_options.function_tolerance = 1e-10;
  solver_options.gradient_tolerance = 1e-12;
  solver_options.parameter_tolerance = 1e-10;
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
