#include "geometry/solvers/essential_solvers.h"

#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <opengv/relative_pose/CentralRelativeAdapter.hpp>
#include <opengv/relative_pose/methods.hpp>

#include "geometry/solvers/five_point_nister.h"

namespace twoview {

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

namespace {

bool PushNormalized(const Eigen::Matrix3d& E_opengv, std::vector<Eigen::Matrix3d>* Es) {
  const double n = E_opengv.norm();
  if (!(n > 0) || !std::isfinite(n)) return false;
  Es->push_back(E_opengv.transpose() / n);
  return true;
}

}  // namespace

int FivePointNister(const opengv::bearingVectors_t& f0, const opengv::bearingVectors_t& f1,
                    const std::vector<int>& idx, std::vector<Eigen::Matrix3d>* Es) {
  opengv::relative_pose::CentralRelativeAdapter adapter(f0, f1);
  const opengv::essentials_t sols = opengv::relative_pose::fivept_nister(adapter, idx);
  int count = 0;
  for (const auto& E : sols) count += PushNormalized(E, Es);
  return count;
}

int FivePointStewenius(const opengv::bearingVectors_t& f0, const opengv::bearingVectors_t& f1,
                       const std::vector<int>& idx, std::vector<Eigen::Matrix3d>* Es) {
  opengv::relative_pose::CentralRelativeAdapter adapter(f0, f1);
  const opengv::complexEssentials_t sols = opengv::relative_pose::fivept_stewenius(adapter, idx);
  int count = 0;
  for (const auto& C : sols) {
    // Complex-conjugate pairs are not geometric solutions.
    const double re = C.real().norm();
    if (C.imag().norm() > 1e-8 * std::max(1.0, re)) continue;
    count += PushNormalized(C.real(), Es);
  }
  return count;
}

int FivePoint(MinimalSolver solver, const opengv::bearingVectors_t& f0,
              const opengv::bearingVectors_t& f1, const std::vector<int>& idx,
              std::vector<Eigen::Matrix3d>* Es) {
  switch (solver) {
    case MinimalSolver::kNister: return FivePointNister(f0, f1, idx, Es);
    case MinimalSolver::kNisterSturm: {
      const Eigen::Vector3d b0[5] = {f0[idx[0]], f0[idx[1]], f0[idx[2]], f0[idx[3]], f0[idx[4]]};
      const Eigen::Vector3d b1[5] = {f1[idx[0]], f1[idx[1]], f1[idx[2]], f1[idx[3]], f1[idx[4]]};
      return FivePointEssential(b0, b1, Es);
    }
    case MinimalSolver::kStewenius: break;
  }
  return FivePointStewenius(f0, f1, idx, Es);
}

Eigen::Matrix3d EightPointOpenGV(const opengv::bearingVectors_t& f0,
                                 const opengv::bearingVectors_t& f1, const std::vector<int>& idx) {
  opengv::relative_pose::CentralRelativeAdapter adapter(f0, f1);
  const Eigen::Matrix3d E = opengv::relative_pose::eightpt(adapter, idx);
  return ProjectToEssential(E.transpose());
}

Eigen::Matrix3d ProjectToEssential(const Eigen::Matrix3d& M) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d s(M_SQRT1_2, M_SQRT1_2, 0.0);
  return svd.matrixU() * s.asDiagonal() * svd.matrixV().transpose();
}

bool EightPointWeighted(const std::vector<Eigen::Vector2d>& x0n,
                        const std::vector<Eigen::Vector2d>& x1n, const std::vector<int>& idx,
                        const std::vector<double>& weights, Eigen::Matrix3d* E) {
  if (idx.size() < 8) return false;
  // Row a_i of the system a_i . vec(E) = 0 with x1^T E x0 = 0 and vec row-major.
  Eigen::Matrix<double, 9, 9> AtA = Eigen::Matrix<double, 9, 9>::Zero();
  Eigen::Matrix<double, 9, 1> a;
  for (size_t k = 0; k < idx.size(); ++k) {
    const int i = idx[k];
    const double w = weights.empty() ? 1.0 : weights[k];
    const double u0 = x0n[i].x(), v0 = x0n[i].y(), u1 = x1n[i].x(), v1 = x1n[i].y();
    a << u1 * u0, u1 * v0, u1, v1 * u0, v1 * v0, v1, u0, v0, 1.0;
    AtA.selfadjointView<Eigen::Lower>().rankUpdate(a, w);
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>> eig(AtA);
  if (eig.info() != Eigen::Success) return false;
  const Eigen::Matrix<double, 9, 1> e = eig.eigenvectors().col(0);
  if (!e.allFinite()) return false;
  Eigen::Matrix3d M;
  M << e(0), e(1), e(2), e(3), e(4), e(5), e(6), e(7), e(8);
  *E = ProjectToEssential(M);
  return E->allFinite();
}

}  // namespace twoview
