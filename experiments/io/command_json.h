// What every `twoview` command's JSON result has in common: `schema_version` and `command`
// at the top (the schema of each command is docs/schema/<command>.json), cameras in one form,
// and one writer (stdout unless --output names a file).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "geometry/core/camera.h"

namespace twoview {

// Bumped when a key changes meaning or is removed (adding keys keeps the version).
constexpr int kResultSchemaVersion = 1;

// Sets j["schema_version"] and j["command"].
void StampCommandJson(const std::string& command, nlohmann::json* j);

// {"model": "OPENCV", "width", "height", "fx", "fy", "cx", "cy" (OpenCV pixel convention),
//  "distortion": [COLMAP's extra parameters in its order], "colmap": "OPENCV 640 480 ..."
//  (COLMAP's line form and pixel convention)}.
nlohmann::json CameraToJson(const Camera& camera);

// Stamps `j` and writes it (2-space indented) to `path`, or to stdout when `path` is empty.
void WriteCommandJson(const std::string& command, const std::string& path, nlohmann::json j);

}  // namespace twoview
