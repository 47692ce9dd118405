#include "geometry/pose/pose_from_essential.h"

#include <Eigen/LU>
#include <Eigen/SVD>

#include "geometry/solvers/essential_matrix.h"
#include "geometry/structure/triangulation.h"

namespace twoview {

std::array<RelativePose, 4> DecomposeEssential(const Eigen::Matrix3d& E) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(E, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d U = svd.matrixU(), V = svd.matrixV();
  if (U.determinant() < 0) U.col(2) *= -1;
  if (V.determinant() < 0) V.col(2) *= -1;
  Eigen::Matrix3d W;
  W << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  const Eigen::Matrix3d R1 = U * W * V.transpose();
  const Eigen::Matrix3d R2 = U * W.transpose() * V.transpose();
  const Eigen::Vector3d t = U.col(2).normalized();
  std::array<RelativePose, 4> poses;
  poses[0].R = R1;
  poses[0].t = t;
  poses[1].R = R1;
  poses[1].t = -t;
  poses[2].R = R2;
  poses[2].t = t;
  poses[3].R = R2;
  poses[3].t = -t;
  return poses;
}

int CountInFront(const RelativePose& pose, const std::vector<Eigen::Vector2d>& x0n,
                 const std::vector<Eigen::Vector2d>& x1n, const std::vector<int>& idx) {
  const size_t n = idx.empty() ? x0n.size() : idx.size();
  int count = 0;
  for (size_t k = 0; k < n; ++k) {
    const int i = idx.empty() ? static_cast<int>(k) : idx[k];
    const TriangulatedPoint p = TriangulateMidpoint(pose.R, pose.t, x0n[i], x1n[i]);
    count += p.valid && p.depth0 > 0 && p.depth1 > 0;
  }
  return count;
}

RelativePose PoseFromEssential(const Eigen::Matrix3d& E, const std::vector<Eigen::Vector2d>& x0n,
                               const std::vector<Eigen::Vector2d>& x1n, const std::vector<int>& idx,
                               int* num_in_front) {
  const std::array<RelativePose, 4> poses = DecomposeEssential(E);
  int best = -1, best_count = -1;
  for (int k = 0; k < 4; ++k) {
    const int c = CountInFront(poses[k], x0n, x1n, idx);
    if (c > best_count) {
      best_count = c;
      best = k;
    }
  }
  if (num_in_front) *num_in_front = best_count;
  return poses[best];
}

RelativePose PoseFromFundamental(const Eigen::Matrix3d& F, const std::vector<Eigen::Vector2d>& x0n,
                                 const std::vector<Eigen::Vector2d>& x1n,
                                 const std::vector<char>& inliers) {
  std::vector<int> idx;
  for (size_t i = 0; i < inliers.size(); ++i)
    if (inliers[i]) idx.push_back(static_cast<int>(i));
  return PoseFromEssential(ProjectToEssential(F), x0n, x1n, idx);
}

}  // namespace twoview
