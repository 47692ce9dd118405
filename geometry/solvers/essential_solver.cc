#include "geometry/solvers/essential_solver.h"

namespace twoview {

Registry<EssentialSolverEntry>& EssentialSolvers() {
  static Registry<EssentialSolverEntry> registry("essential-matrix solver");
  return registry;
}

}  // namespace twoview
