#include "geometry/solvers/essential_matrix.h"

#include <cmath>

#include <Eigen/LU>
#include <Eigen/SVD>

namespace twoview {

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

Eigen::Matrix3d ProjectToEssential(const Eigen::Matrix3d& M) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d s(M_SQRT1_2, M_SQRT1_2, 0.0);
  return svd.matrixU() * s.asDiagonal() * svd.matrixV().transpose();
}

Eigen::Matrix3d FundamentalFromEssential(const Camera& cam0, const Camera& cam1,
                                         const Eigen::Matrix3d& E) {
  return (cam1.K().inverse().transpose() * E * cam0.K().inverse()).normalized();
}

}  // namespace twoview
