// Essential-matrix solvers behind a flat free-function interface (PoseLib style). All E's
// follow our convention x1^T E x0 = 0 with E = [t]x R for cam1_from_cam0; OpenGV's own
// convention is the transpose (f0^T E f1 = 0), which these wrappers hide.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <opengv/types.hpp>

namespace twoview {

// kNisterSturm is our own Nister solver (five_point_nister.h); the other two are OpenGV's.
enum class MinimalSolver { kStewenius, kNister, kNisterSturm };

// Five-point solvers (OpenGV) on the bearing vectors f0[idx[k]], f1[idx[k]], k < 5.
// Appends the real candidate E's (unit Frobenius norm) to *Es and returns how many.
int FivePointNister(const opengv::bearingVectors_t& f0, const opengv::bearingVectors_t& f1,
                    const std::vector<int>& idx, std::vector<Eigen::Matrix3d>* Es);
int FivePointStewenius(const opengv::bearingVectors_t& f0, const opengv::bearingVectors_t& f1,
                       const std::vector<int>& idx, std::vector<Eigen::Matrix3d>* Es);
int FivePoint(MinimalSolver solver, const opengv::bearingVectors_t& f0,
              const opengv::bearingVectors_t& f1, const std::vector<int>& idx,
              std::vector<Eigen::Matrix3d>* Es);

// OpenGV's eight-point over the indexed bearing vectors (kept for reference; it takes an SVD of
// the full n x 9 system, 34 ms for 2000 points here, too slow inside RANSAC).
Eigen::Matrix3d EightPointOpenGV(const opengv::bearingVectors_t& f0,
                                 const opengv::bearingVectors_t& f1, const std::vector<int>& idx);

// Weighted eight-point on normalized image points (z = 1): the smallest eigenvector of the
// 9x9 normal matrix sum w_i a_i a_i^T, projected onto the essential manifold (singular values
// 1, 1, 0). `weights` empty means all ones. Needs >= 8 points; returns false otherwise or when
// the system is degenerate. Linear in n (about 40 us for 2000 points), so usable for local
// optimization.
bool EightPointWeighted(const std::vector<Eigen::Vector2d>& x0n,
                        const std::vector<Eigen::Vector2d>& x1n, const std::vector<int>& idx,
                        const std::vector<double>& weights, Eigen::Matrix3d* E);

// Closest essential matrix (Frobenius) to M: singular values replaced by (1, 1, 0) / sqrt(2).
Eigen::Matrix3d ProjectToEssential(const Eigen::Matrix3d& M);

// [v]x, the cross-product matrix.
Eigen::Matrix3d Skew(const Eigen::Vector3d& v);

}  // namespace twoview
