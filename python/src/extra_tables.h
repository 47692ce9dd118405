// Options tables for library structs that have none yet (synthetic scenes, depth metrics,
// trajectory metrics, triangulation, d_min, pose polishing), declared here the same way the
// library declares its own (geometry/util/options.h), so that every keyword argument of the
// module goes through one mechanism. Registered for docstrings by RegisterExtraTables().
#pragma once

#include <string>

#include "geometry/metrics/depth_metrics.h"
#include "geometry/refine/polish_pose.h"
#include "geometry/structure/plane_sweep_geometry.h"
#include "geometry/synthetic/synthetic_scene.h"
#include "geometry/trajectory/trajectory_metrics.h"
#include "geometry/util/options.h"
#include "learned/depth/triangulated_flow_depth.h"

namespace twoview::python {

const OptionTable<TrajectoryEvalOptions>& TrajectoryEvalTable();  // segment_lengths: extra keyword
const OptionTable<TriangulatedFlowOptions>& TriangulatedFlowTable();
const OptionTable<MinDepthOptions>& MinDepthTable();
const OptionTable<PolishOptions>& PolishTable();

// DepthEvalOptions in table form: scale as text ("median", "none", "gt:ALPHA").
struct DepthEvalArgs {
  std::string scale = "median";
  double min_depth = 1e-3, max_depth = 80.0;
  DepthCrop crop = DepthCrop::kNone;
  double focal_baseline = 0;
  DepthHoles holes = DepthHoles::kMedian;
  static const OptionTable<DepthEvalArgs>& Table();
  DepthEvalOptions ToOptions() const;
};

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
