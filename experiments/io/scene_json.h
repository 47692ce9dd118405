// scene.json: a two-view matching problem (intrinsics, pixel correspondences, ground truth),
// written by `twoview synth` and read by `twoview solve`.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "geometry/synthetic/synthetic_scene.h"

namespace twoview {

nlohmann::json SceneToJson(const SyntheticScene& scene, const SyntheticSceneOptions& options);
// Throws std::invalid_argument naming `what` when fields are missing or inconsistent.
SyntheticScene SceneFromJson(const nlohmann::json& j, const std::string& what);

}  // namespace twoview
