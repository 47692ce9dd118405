#include "geometry/refine/sampson_cost.h"

namespace twoview {

void EssentialJet::Compute(const double* qv, const double* tv) {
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

bool EssentialJet::Matches(const double* qv, const double* tv) const {
  return q[0] == qv[0] && q[1] == qv[1] && q[2] == qv[2] && q[3] == qv[3] && t[0] == tv[0] &&
         t[1] == tv[1] && t[2] == tv[2];
}

bool SampsonCost::Evaluate(double const* const* parameters, double* residuals,
                           double** jacobians) const {
  // Ceres evaluates at the user's parameter values after PrepareForEvaluation; fall back to
  // a local computation should it ever pass other values.
  EssentialJet local;
  const EssentialJet* jet = &cache_->jet;
  if (!jet->Matches(parameters[0], parameters[1])) {
    local.Compute(parameters[0], parameters[1]);
    jet = &local;
  }
  const SampsonTerms<double> s = SampsonTermsOf(jet->E, u0_, v0_, u1_, v1_, w_);
  if (!SampsonMeasurable(s)) return false;
  const bool want_jacobian = jacobians != nullptr && (jacobians[0] || jacobians[1]);
  Eigen::Matrix<double, 1, 9> g;  // d(residual)/dE, row-major
  residuals[0] = SignedSampsonError(s, u0_, v0_, u1_, v1_, w_, want_jacobian ? &g : nullptr);
  if (!want_jacobian) return true;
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

}  // namespace twoview
