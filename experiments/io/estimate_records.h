// Records of the estimation results that have no command of their own: the degeneracy report,
// a polished pose and d_min from sparse matches. Their keys are those the pose and depth
// results use for the same numbers (the degeneracy keys of a pose's "counts", the depth
// result's "pose_refinement" and "hypotheses"), so Python's results and the CLI's JSON name
// them alike (docs/schema/records.json).
#pragma once

#include <nlohmann/json.hpp>

#include "geometry/pose/degeneracy.h"
#include "geometry/pose/fit_two_view_model.h"
#include "geometry/refine/polish_pose.h"
#include "geometry/structure/plane_sweep_geometry.h"

namespace twoview {

// {"degenerate", "collinear", "pure_rotation", "low_parallax", "planar",
//  "rotation_only_fraction", "homography_fraction", "median_triangulation_angle_deg",
//  "min_spread_px" (the names EstimateRelativePose gives these in its counts),
//  "rotation_only_R", "homography_normalized" (3 x 3), "detail"}.
nlohmann::json DegeneracyReportToJson(const DegeneracyReport& report);

// {"ok", "matches", "median_sampson_before_px", "median_sampson_after_px",
//  "rotation_change_deg", "translation_change_deg", "observability" (3), "refined_directions"}:
// the depth result's "pose_refinement" adds "mode" and "cam1_from_cam0_given".
nlohmann::json PolishResultToJson(const PolishResult& result);

// {"d_min", "triangulated_points", "near_outliers", "median_sparse_depth"}: the depth
// result's "hypotheses" holds them when d_min came from the matches.
nlohmann::json MinDepthToJson(const MinDepthResult& result);

// {"model" ("F" | "H"), "status" ("ok" | "failed"), "num_matches", "num_inliers",
//  "ransac_iterations", "local_optimizations", "cost", "median_error_px", "time_ms"} and, when
// ok, the model in pixels and in normalized coordinates ("F" and "F_normalized", or "H" and
// "H_normalized") and, for F, "cam1_from_cam0": what `twoview solve --model F|H` writes and
// twoview.find_fundamental / find_homography return.
nlohmann::json ModelFitToJson(const ModelFitResult& result);

}  // namespace twoview
