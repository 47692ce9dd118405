#include "geometry/solvers/five_point_opengv.h"

#include <algorithm>
#include <cmath>

#include <opengv/relative_pose/CentralRelativeAdapter.hpp>
#include <opengv/relative_pose/methods.hpp>

#include "geometry/solvers/essential_solver.h"

namespace twoview {
namespace {

// OpenGV's convention is f0^T E f1 = 0, the transpose of ours.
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

TWOVIEW_REGISTER(EssentialSolvers(),
                 (EssentialSolverEntry{"stewenius",
                                       "five-point, Stewenius' Groebner basis (OpenGV)", 5,
                                       FivePointStewenius}))
TWOVIEW_REGISTER(EssentialSolvers(),
                 (EssentialSolverEntry{"nister", "five-point, Nister's method (OpenGV)", 5,
                                       FivePointNister}))

}  // namespace twoview
