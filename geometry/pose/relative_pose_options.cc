#include "geometry/pose/relative_pose_options.h"

#include "geometry/pose/fit_two_view_model.h"
#include "geometry/solvers/essential_solver.h"

namespace twoview {

const OptionTable<RelativePoseOptions>& RelativePoseOptions::Table() {
  using O = RelativePoseOptions;
  static const OptionTable<O> table =
      OptionTable<O>()
          .Include(&O::ransac, RansacOptions::Table())
          .Add("model", &O::model,
               "model of the robust loop: E (the minimal solver's essential matrix), F "
               "(7-point fundamental matrix, pose of the nearest E) or H (4-point homography, "
               "pose by its decomposition); refinement and checks follow on the pose",
               TwoViewModelProblem)
          .Add("solver", &O::solver,
               "minimal solver inside RANSAC (model E): " + EssentialSolvers().Known("|"),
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
