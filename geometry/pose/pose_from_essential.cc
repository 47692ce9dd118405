#include "geometry/pose/pose_from_essential.h"

#include <cmath>

#include <Eigen/LU>
#include <Eigen/SVD>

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

// Matches in front of both cameras for (R, t) and for (R, -t) in one pass. The midpoint of
// TriangulateMidpoint (the same arithmetic, R^T and the centre hoisted out of the loop):
// negating t negates c1, both ray parameters and the point exactly (rounding is symmetric), so
// the matches in front for -t are those behind both cameras for t.
struct InFront {
  int plus = 0, minus = 0;
};

InFront CountBothSigns(const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                       const std::vector<Eigen::Vector2d>& x0n,
                       const std::vector<Eigen::Vector2d>& x1n, const std::vector<int>& idx) {
  const Eigen::Matrix3d Rt = R.transpose();
  const Eigen::Vector3d c1 = -Rt * t;
  const size_t n = idx.empty() ? x0n.size() : idx.size();
  InFront count;
  for (size_t k = 0; k < n; ++k) {
    const int i = idx.empty() ? static_cast<int>(k) : idx[k];
    const Eigen::Vector3d d0(x0n[i].x(), x0n[i].y(), 1.0);
    const Eigen::Vector3d d1 = Rt * Eigen::Vector3d(x1n[i].x(), x1n[i].y(), 1.0);
    const double a = d0.dot(d0), b = d0.dot(d1), c = d1.dot(d1);
    const double d = d0.dot(c1), e = d1.dot(c1);
    const double det = a * c - b * b;
    if (!(std::abs(det) > 1e-14 * a * c)) continue;
    const double s = (d * c - b * e) / det;
    const double u = (b * d - a * e) / det;
    const Eigen::Vector3d X0 = 0.5 * (s * d0 + (c1 + u * d1));
    if (!X0.allFinite()) continue;
    const double depth0 = X0.z(), depth1 = (R * X0 + t).z();
    count.plus += depth0 > 0 && depth1 > 0;
    count.minus += depth0 < 0 && depth1 < 0;
  }
  return count;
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
    const InFront c = CountBothSigns(poses[k].R, poses[k].t, x0n, x1n, idx);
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
