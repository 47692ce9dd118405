// JSON form of pose results and ground truth files shared by commands and the study runner.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "geometry/core/types.h"

namespace twoview {

// {"status", "detail", "cam1_from_cam0": {"R", "t"}, "num_matches", "num_inliers",
//  "timings_ms", "counts", "errors"?}
nlohmann::json PoseResultToJson(const PoseResult& result,
                                const std::optional<RelativePose>& gt = std::nullopt);
nlohmann::json PoseToJson(const RelativePose& pose);
// Throws std::invalid_argument naming `what` when the object is malformed.
RelativePose PoseFromJson(const nlohmann::json& j, const std::string& what);

// Reads 16 numbers (row-major 4x4 T_0to1, X1 = R X0 + t); throws naming the file.
RelativePose ReadPoseFile(const std::string& path);
// A pose given as text: a file of 16 numbers (ReadPoseFile), or the 16 numbers themselves
// separated by commas or spaces. Throws naming `what`.
RelativePose ParsePoseArgument(const std::string& text, const std::string& what);
// The pose of a row-major 4x4 T_0to1 (16 values): last row 0 0 0 1, R a rotation, finite.
RelativePose PoseFromMatrixValues(const std::vector<double>& values, const std::string& what);
// Parses a JSON file; throws std::invalid_argument naming the file on failure.
nlohmann::json ReadJsonFile(const std::string& path);
// Writes text to path atomically (temporary file + rename). "-" or empty writes to stdout.
void WriteFileAtomic(const std::string& path, const std::string& text);

}  // namespace twoview
