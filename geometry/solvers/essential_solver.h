// The registry of minimal (and small non-minimal) solvers for the essential matrix, the choice
// behind `solver` in the relative-pose options. A solver is one file that registers an entry:
//
//   TWOVIEW_REGISTER(EssentialSolvers(), (EssentialSolverEntry{"my-5pt", "what it is", 5,
//   MySolve}))
//
// All solvers work on unit bearing vectors and return E with x1^T E x0 = 0 (E = [t]x R for
// cam1_from_cam0), unit Frobenius norm.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opengv/types.hpp>

#include "geometry/util/registry.h"

namespace twoview {

// Appends the candidate E's of the bearing vectors f0[idx[k]], f1[idx[k]] (k < sample size)
// to *Es and returns how many.
using EssentialSolveFn =
    std::function<int(const opengv::bearingVectors_t& f0, const opengv::bearingVectors_t& f1,
                      const std::vector<int>& idx, std::vector<Eigen::Matrix3d>* Es)>;

struct EssentialSolverEntry {
  std::string name;
  std::string help;
  int sample_size = 5;
  EssentialSolveFn solve;
};

Registry<EssentialSolverEntry>& EssentialSolvers();

}  // namespace twoview
