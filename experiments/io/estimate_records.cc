#include "experiments/io/estimate_records.h"

#include "experiments/io/pose_json.h"

namespace twoview {
namespace {

nlohmann::json MatrixToJson(const Eigen::Matrix3d& M) {
  nlohmann::json j = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) j.push_back({M(r, 0), M(r, 1), M(r, 2)});
  return j;
}

}  // namespace

nlohmann::json DegeneracyReportToJson(const DegeneracyReport& r) {
  return {{"degenerate", r.degenerate()},
          {"collinear", r.collinear},
          {"pure_rotation", r.pure_rotation},
          {"low_parallax", r.low_parallax},
          {"planar", r.planar},
          {"rotation_only_fraction", r.rotation_fraction},
          {"homography_fraction", r.homography_fraction},
          {"median_triangulation_angle_deg", r.median_triangulation_angle_deg},
          {"min_spread_px", r.min_spread_px},
          {"rotation_only_R", MatrixToJson(r.rotation_only_R)},
          {"homography_normalized", MatrixToJson(r.homography)},
          {"detail", r.detail}};
}

nlohmann::json PolishResultToJson(const PolishResult& r) {
  return {{"ok", r.ok},
          {"matches", r.num_matches},
          {"median_sampson_before_px", r.median_sampson_before_px},
          {"median_sampson_after_px", r.median_sampson_after_px},
          {"rotation_change_deg", r.rotation_change_deg},
          {"translation_change_deg", r.translation_change_deg},
          {"observability", {r.observability(0), r.observability(1), r.observability(2)}},
          {"refined_directions", r.refined_directions}};
}

nlohmann::json ModelFitToJson(const ModelFitResult& r) {
  const std::string name = ToString(r.model);
  nlohmann::json j = {{"model", name},
                      {"status", r.ok ? "ok" : "failed"},
                      {"num_matches", r.inliers.size()},
                      {"num_inliers", r.num_inliers},
                      {"ransac_iterations", r.iterations},
                      {"local_optimizations", r.num_local_optimizations},
                      {"cost", r.cost},
                      {"median_error_px", r.median_error_px},
                      {"time_ms", r.time_ms}};
  if (r.ok) {
    j[name] = MatrixToJson(r.pixels);
    j[name + "_normalized"] = MatrixToJson(r.normalized);
    if (r.cam1_from_cam0) j["cam1_from_cam0"] = PoseToJson(*r.cam1_from_cam0);
  }
  return j;
}

nlohmann::json MinDepthToJson(const MinDepthResult& r) {
  return {{"d_min", r.d_min},
          {"triangulated_points", r.num_points},
          {"near_outliers", r.num_near_outliers},
          {"median_sparse_depth", r.median_depth}};
}

}  // namespace twoview
