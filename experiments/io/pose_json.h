// JSON form of pose results and ground truth files shared by commands and the study runner.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "geometry/core/types.h"

namespace twoview {

// The ground truth's noise floor of a result (the pose pipeline's, computed from its matches
// and the ground truth): held in PoseResult::counts under this key and written as
// errors.noise_floor_deg (not under counts) when the record has a ground truth.
inline constexpr const char* kNoiseFloorCount = "gt_noise_floor_deg";

// The record of a PoseResult (docs/schema/solve.json without its stamp): {"status", "detail"
// (when not empty), "cam1_from_cam0": {"R", "t"}, "num_matches", "num_inliers",
// "ransac_iterations", "timings_ms", "counts" (when not empty), and with a ground truth
// "errors" and "gt_cam1_from_cam0"}. `twoview solve`, `twoview pose`, the study's result lines
// and Python's PoseResult are all made from it.
nlohmann::json PoseResultToJson(const PoseResult& result,
                                const std::optional<RelativePose>& gt = std::nullopt);
// {"rotation_deg", "translation_deg", "pose_deg"} of `est` against `gt` (the "errors" of a
// pose record, Python's pose_errors).
// The pose's uncertainty: method, sigma_rotation_deg, sigma_translation_deg (1-sigma RMS
// angular bounds), residual_sigma_px, num_matches, the 5 x 5 tangent covariance (rotation,
// translation direction; radians^2) and the translation's tangent basis (3 x 2).
nlohmann::json PoseCovarianceToJson(const PoseCovariance& covariance);
nlohmann::json PoseErrorsToJson(const RelativePose& gt, const RelativePose& est);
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
