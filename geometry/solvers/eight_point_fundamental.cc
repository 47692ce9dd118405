#include "geometry/solvers/eight_point_fundamental.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "geometry/solvers/epipolar_normal_matrix.h"
#include "geometry/solvers/hartley_normalization.h"

namespace twoview {

bool EightPointFundamental(const Vec2List& x0, const Vec2List& x1,
                           const std::vector<double>& weights, Eigen::Matrix3d* F) {
  const size_t n = x0.size();
  if (x1.size() != n || (!weights.empty() && weights.size() != n)) {
    throw std::invalid_argument("EightPointFundamental: x0 (" + std::to_string(n) + "), x1 (" +
                                std::to_string(x1.size()) + ") and weights (" +
                                std::to_string(weights.size()) + ") must have one entry per point");
  }
  int num_positive = 0;
  for (size_t i = 0; i < n; ++i) {
    const double w = weights.empty() ? 1.0 : weights[i];
    if (!(w >= 0) || !std::isfinite(w)) {
      throw std::invalid_argument("EightPointFundamental: weights[" + std::to_string(i) +
                                  "] must be a non-negative number");
    }
    num_positive += w > 0;
  }
  if (num_positive < 8) return false;

  const double* w = weights.empty() ? nullptr : weights.data();
  const int count = static_cast<int>(n);
  const Eigen::Matrix3d T0 = HartleyNormalization(x0.data(), count, w);
  const Eigen::Matrix3d T1 = HartleyNormalization(x1.data(), count, w);
  // Rows a_i of a_i . vec(F) = 0 with x1^T F x0 = 0 and vec row-major, in Hartley's
  // coordinates, weighted by w_i.
  std::vector<double> coords(4 * n);
  double *u0 = coords.data(), *v0 = u0 + n, *u1 = v0 + n, *v1 = u1 + n;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d p = T0 * x0[i].homogeneous(), q = T1 * x1[i].homogeneous();
    u0[i] = p(0);
    v0[i] = p(1);
    u1[i] = q(0);
    v1[i] = q(1);
  }
  EpipolarNormalMatrix normal;
  normal.AddAll(u0, v0, u1, v1, w, n);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>> eig(normal.Matrix());
  if (eig.info() != Eigen::Success) return false;
  const Eigen::Matrix<double, 9, 1> f = eig.eigenvectors().col(0);
  Eigen::Matrix3d Fn;
  Fn << f(0), f(1), f(2), f(3), f(4), f(5), f(6), f(7), f(8);
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(Fn, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d s(svd.singularValues()(0), svd.singularValues()(1), 0.0);
  const Eigen::Matrix3d Fd =
      T1.transpose() * svd.matrixU() * s.asDiagonal() * svd.matrixV().transpose() * T0;
  const double norm = Fd.norm();
  if (!(norm > 0) || !Fd.allFinite()) return false;
  *F = Fd / norm;
  return true;
}

}  // namespace twoview
