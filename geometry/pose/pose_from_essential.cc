#include "geometry/pose/pose_from_essential.h"

#include <cmath>
#include <vector>

#include <Eigen/LU>
#include <Eigen/SVD>

#include "geometry/core/normalized_matches.h"
#include "geometry/pose/cheirality_kernel.h"
#include "geometry/solvers/essential_matrix.h"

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

namespace {

// Matches in front of both cameras for (R, t) and for (R, -t) in one pass (cheirality_kernel.h),
// on a structure-of-arrays copy of the matches.
InFrontCounts CountBothSigns(const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                             const std::vector<Eigen::Vector2d>& x0n,
                             const std::vector<Eigen::Vector2d>& x1n, const std::vector<int>& idx) {
  const size_t n = idx.empty() ? x0n.size() : idx.size();
  std::vector<double> coords(4 * n);
  double *u0 = coords.data(), *v0 = u0 + n, *u1 = v0 + n, *v1 = u1 + n;
  GatherCoordinates(x0n, x1n, idx.empty() ? nullptr : idx.data(), n, u0, v0, u1, v1);
  return CountInFrontBothSigns(R, t, u0, v0, u1, v1, n);
}

}  // namespace

int CountInFront(const RelativePose& pose, const std::vector<Eigen::Vector2d>& x0n,
                 const std::vector<Eigen::Vector2d>& x1n, const std::vector<int>& idx) {
  return CountBothSigns(pose.R, pose.t, x0n, x1n, idx).plus;
}

RelativePose PoseFromEssential(const Eigen::Matrix3d& E, const std::vector<Eigen::Vector2d>& x0n,
                               const std::vector<Eigen::Vector2d>& x1n, const std::vector<int>& idx,
                               int* num_in_front) {
  const std::array<RelativePose, 4> poses = DecomposeEssential(E);
  // poses[2k + 1] is poses[2k] with -t.
  int counts[4];
  for (int k = 0; k < 4; k += 2) {
    const InFrontCounts c = CountBothSigns(poses[k].R, poses[k].t, x0n, x1n, idx);
    counts[k] = c.plus;
    counts[k + 1] = c.minus;
  }
  int best = -1, best_count = -1;
  for (int k = 0; k < 4; ++k) {
    if (counts[k] > best_count) {
      best_count = counts[k];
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
