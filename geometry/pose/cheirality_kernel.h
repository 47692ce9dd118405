// The cheirality count of the pose decomposition in the widest double vectors of the CPU
// (Highway, dispatched at run time; the build targets the baseline ISA): the midpoint of
// TriangulateMidpoint for every match, with the same products and sums in the same order as the
// scalar form below, compiled without contraction into fused multiply-adds, so that each match
// is counted as the scalar form counts it (tests/geometry/test_geometry_solvers.cc).
#pragma once

#include <cstddef>

#include <Eigen/Core>

namespace twoview {

struct InFrontCounts {
  int plus = 0;   // in front of both cameras for (R, t)
  int minus = 0;  // in front of both for (R, -t): behind both for (R, t)
};

// Matches k < n, normalized points (u0[k], v0[k]) in image 0 and (u1[k], v1[k]) in image 1.
// Negating t negates the camera centre, both ray parameters and the point exactly (rounding is
// symmetric), so one pass counts both signs.
InFrontCounts CountInFrontBothSigns(const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                                    const double* u0, const double* v0, const double* u1,
                                    const double* v1, size_t n);

// The same, one match at a time (the reference of the vector form, and its tail).
InFrontCounts CountInFrontBothSignsScalar(const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                                          const double* u0, const double* v0, const double* u1,
                                          const double* v1, size_t n);

}  // namespace twoview
