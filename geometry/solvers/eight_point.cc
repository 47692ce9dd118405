#include "geometry/solvers/eight_point.h"

#include <Eigen/Eigenvalues>
#include <opengv/relative_pose/CentralRelativeAdapter.hpp>
#include <opengv/relative_pose/methods.hpp>
#include <vector>

#include "geometry/core/normalized_matches.h"
#include "geometry/solvers/epipolar_normal_matrix.h"
#include "geometry/solvers/essential_matrix.h"
#include "geometry/solvers/essential_solver.h"

namespace twoview {

Eigen::Matrix3d EightPointOpenGV(const opengv::bearingVectors_t& f0,
                                 const opengv::bearingVectors_t& f1, const std::vector<int>& idx) {
  opengv::relative_pose::CentralRelativeAdapter adapter(f0, f1);
  const Eigen::Matrix3d E = opengv::relative_pose::eightpt(adapter, idx);
  return ProjectToEssential(E.transpose());
}

bool EightPointWeighted(const std::vector<Eigen::Vector2d>& x0n,
                        const std::vector<Eigen::Vector2d>& x1n, const std::vector<int>& idx,
                        const std::vector<double>& weights, Eigen::Matrix3d* E) {
  if (idx.size() < 8) return false;
  // Rows a_i of the system a_i . vec(E) = 0 with x1^T E x0 = 0 and vec row-major.
  const size_t n = idx.size();
  std::vector<double> coords(4 * n);
  double *u0 = coords.data(), *v0 = u0 + n, *u1 = v0 + n, *v1 = u1 + n;
  GatherCoordinates(x0n, x1n, idx.data(), n, u0, v0, u1, v1);
  EpipolarNormalMatrix normal;
  normal.AddAll(u0, v0, u1, v1, weights.empty() ? nullptr : weights.data(), n);
  const Eigen::Matrix<double, 9, 9> AtA = normal.Matrix();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>> eig(AtA);
  if (eig.info() != Eigen::Success) return false;
  const Eigen::Matrix<double, 9, 1> e = eig.eigenvectors().col(0);
  if (!e.allFinite()) return false;
  Eigen::Matrix3d M;
  M << e(0), e(1), e(2), e(3), e(4), e(5), e(6), e(7), e(8);
  *E = ProjectToEssential(M);
  return E->allFinite();
}

namespace {

int EightPointMinimal(const opengv::bearingVectors_t& f0, const opengv::bearingVectors_t& f1,
                      const std::vector<int>& idx, std::vector<Eigen::Matrix3d>* Es) {
  std::vector<Eigen::Vector2d> x0(idx.size()), x1(idx.size());
  std::vector<int> local(idx.size());
  for (size_t k = 0; k < idx.size(); ++k) {
    x0[k] = f0[idx[k]].hnormalized();
    x1[k] = f1[idx[k]].hnormalized();
    local[k] = static_cast<int>(k);
  }
  Eigen::Matrix3d E;
  if (!EightPointWeighted(x0, x1, local, {}, &E)) return 0;
  Es->push_back(E / E.norm());
  return 1;
}

}  // namespace

TWOVIEW_REGISTER(EssentialSolvers(),
                 (EssentialSolverEntry{"eight-point", "linear eight-point on normalized points", 8,
                                       EightPointMinimal}))

}  // namespace twoview
