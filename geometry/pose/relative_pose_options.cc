#include "geometry/pose/relative_pose_options.h"

#include "geometry/solvers/essential_solver.h"

namespace twoview {

const OptionTable<RelativePoseOptions>& RelativePoseOptions::Table() {
  using O = RelativePoseOptions;
  static const OptionTable<O> table =
      OptionTable<O>()
          .Include(&O::ransac, RansacOptions::Table())
          .Add("solver", &O::solver,
               "minimal solver inside RANSAC: " + EssentialSolvers().Known("|"),
               [](const std::string& name) {
                 return EssentialSolvers().Find(name) ? std::string()
                                                      : EssentialSolvers().Unknown(name);
               })
          .Include(&O::refine, RefineOptions::Table())
          .Include(&O::degeneracy, DegeneracyOptions::Table())
          .Include(&O::uncertainty, UncertaintyOptions::Table())
          .Include(&O::stability, StabilityOptions::Table());
  return table;
}

}  // namespace twoview
