#include "geometry/pose/homography_decomposition.h"

#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/SVD>

namespace twoview {

std::vector<RelativePose> DecomposeHomography(const Eigen::Matrix3d& H_in,
                                              const NormalizedMatches& m,
                                              const std::vector<int>& idx) {
  std::vector<RelativePose> poses;
  Eigen::JacobiSVD<Eigen::Matrix3d> svd_h(H_in);
  const double s2 = svd_h.singularValues()(1);
  if (!(s2 > 0)) return poses;
  Eigen::Matrix3d H = H_in / s2;  // middle singular value 1: H = R + t n^T (|n| = 1)
  double sign = 0;
  for (int i : idx) {
    sign += Eigen::Vector3d(m.x1[i].x(), m.x1[i].y(), 1)
                .dot(H * Eigen::Vector3d(m.x0[i].x(), m.x0[i].y(), 1));
  }
  if (sign < 0) H = -H;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(H.transpose() * H);
  // Eigen sorts ascending: sigma3^2 <= 1 <= sigma1^2.
  const double l3 = eig.eigenvalues()(0), l1 = eig.eigenvalues()(2);
  Eigen::Matrix3d V;
  V.col(0) = eig.eigenvectors().col(2);
  V.col(1) = eig.eigenvectors().col(1);
  V.col(2) = eig.eigenvectors().col(0);
  if (V.determinant() < 0) V = -V;
  const Eigen::Vector3d v1 = V.col(0), v2 = V.col(1), v3 = V.col(2);
  if (l1 - l3 < 1e-12) {
    // H is a rotation: no translation is observable, every direction fits.
    return poses;
  }
  const double a = std::sqrt(std::max(0.0, 1.0 - l3)), b = std::sqrt(std::max(0.0, l1 - 1.0));
  const double c = std::sqrt(l1 - l3);
  const Eigen::Vector3d u1 = (a * v1 + b * v3) / c, u2 = (a * v1 - b * v3) / c;
  for (const Eigen::Vector3d& u : {u1, u2}) {
    Eigen::Matrix3d U, W;
    U << v2, u, v2.cross(u);
    const Eigen::Vector3d hv = H * v2, hu = H * u;
    W << hv, hu, hv.cross(hu);
    const Eigen::Matrix3d R = W * U.transpose();
    const Eigen::Vector3d n = v2.cross(u);
    const Eigen::Vector3d t = (H - R) * n;
    if (!R.allFinite() || !(t.norm() > 1e-12)) continue;
    RelativePose p;
    p.R = R;
    p.t = t.normalized();
    poses.push_back(p);
    p.t = -p.t;  // the same rotation with the plane's normal flipped
    poses.push_back(p);
  }
  return poses;
}

}  // namespace twoview
