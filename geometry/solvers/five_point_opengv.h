// OpenGV's five-point solvers (Stewenius' Groebner basis, Nister's method) behind our E
// convention; registered as the solvers "stewenius" and "nister".
#pragma once

#include <vector>

#include <Eigen/Core>
#include <opengv/types.hpp>

namespace twoview {

int FivePointNister(const opengv::bearingVectors_t& f0, const opengv::bearingVectors_t& f1,
                    const std::vector<int>& idx, std::vector<Eigen::Matrix3d>* Es);
int FivePointStewenius(const opengv::bearingVectors_t& f0, const opengv::bearingVectors_t& f1,
                       const std::vector<int>& idx, std::vector<Eigen::Matrix3d>* Es);

}  // namespace twoview
