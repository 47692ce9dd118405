// scene.json: a two-view matching problem (intrinsics, pixel correspondences, ground truth),
// written by `twoview synth` and read by `twoview solve`.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "geometry/synthetic/synthetic_scene.h"

namespace twoview {

// The record of a synthetic scene (docs/schema/synth.json without its stamp): "scene" (the
// options), "camera0", "camera1", "x0", "x1", "is_inlier", "gt_cam1_from_cam0", "gt_baseline".
nlohmann::json SceneToJson(const SyntheticScene& scene, const SyntheticSceneOptions& options);
// Throws std::invalid_argument naming `what` when fields are missing or inconsistent.
SyntheticScene SceneFromJson(const nlohmann::json& j, const std::string& what);

// [[x, y], ...].
nlohmann::json PointsToJson(const Vec2List& points);

}  // namespace twoview
