#include "extra_tables.h"

#include <stdexcept>

#include "geometry/core/camera_models.h"
#include "options.h"

namespace twoview::python {

const OptionTable<TriangulateArgs>& TriangulateArgs::Table() {
  using O = TriangulateArgs;
  static const OptionTable<O> table =
      OptionTable<O>()
          .AddChoice(
              "method", &O::method,
              {{"dlt", TriangulationMethod::kDlt}, {"midpoint", TriangulationMethod::kMidpoint}},
              "linear (DLT) or midpoint triangulation")
          .Add("min_angle_deg", &O::min_angle_deg,
               "points with a smaller triangulation angle are invalid", NonNegative())
          .Add("max_reprojection_px", &O::max_reprojection_px,
               "points with a larger reprojection error (either image) are invalid; 0 = no check",
               NonNegative());
  return table;
}

void RegisterExtraTables() {
  RegisterTable("synthetic_scene", "SyntheticSceneOptions", SyntheticSceneOptions::Table().Infos());
  RegisterTable("trajectory_eval", "TrajectoryEvalOptions", TrajectoryEvalOptions::Table().Infos());
  // triangulate_flow takes the flow as an array: the depth method's `flow` key is not a keyword.
  std::vector<OptionInfo> triangulated;
  for (const OptionInfo& info : TriangulatedFlowOptions::Table().Infos())
    if (info.key != "flow") triangulated.push_back(info);
  RegisterTable("triangulated_flow", "TriangulatedFlowOptions", triangulated);
  RegisterTable("min_depth", "MinDepthOptions", MinDepthOptions::Table().Infos());
  RegisterTable("polish", "PolishOptions", PolishOptions::Table().Infos());
  RegisterTable("depth_eval", "DepthEvalSettings", DepthEvalSettings::Table().Infos());
  RegisterTable("triangulate", "TriangulateArgs", TriangulateArgs::Table().Infos());
}

}  // namespace twoview::python
