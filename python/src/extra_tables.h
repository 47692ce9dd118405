// The library tables of the module's free functions (synthetic scenes, depth and trajectory
// metrics, triangulated flow, d_min, pose polishing) registered for docstrings and stubs by
// RegisterExtraTables(), and the one table of a Python-only function (triangulate()).
#pragma once

#include <string>

#include "geometry/metrics/depth_eval_settings.h"
#include "geometry/refine/polish_pose.h"
#include "geometry/structure/plane_sweep_geometry.h"
#include "geometry/synthetic/synthetic_scene.h"
#include "geometry/trajectory/trajectory_metrics.h"
#include "geometry/util/options.h"
#include "learned/depth/triangulated_flow_depth.h"

namespace twoview::python {

// triangulate(): method and the acceptance checks.
enum class TriangulationMethod { kDlt, kMidpoint };
struct TriangulateArgs {
  TriangulationMethod method = TriangulationMethod::kDlt;
  double min_angle_deg = 0;        // reject rays closer than this
  double max_reprojection_px = 0;  // reject larger errors (either image); 0 = no check
  static const OptionTable<TriangulateArgs>& Table();
};

void RegisterExtraTables();

}  // namespace twoview::python
