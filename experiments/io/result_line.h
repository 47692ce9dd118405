// Result lines of a study (results.jsonl) as read back by `twoview report`, by the study's
// resume and by `eval-trajectory --results`: the fields they use are checked for type and
// range, so a hand-edited or foreign line is an error naming its file and line rather than
// a wrong table (a "pose_deg" of -5 gave an AUC@5 of 117.8 %) or an internal type error.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace twoview {

// Throws InputError(where, ...) unless `line` is an object with string "dataset", "pair" and
// "method"; and, where present: a string "status"; an object "params"; non-negative integer
// "dataset_index", "method_index", "frame0", "frame1"; a finite non-negative "time_ms";
// "errors" with rotation_deg, translation_deg, pose_deg in [0, 180]; "depth_metrics" with
// numbers >= 0 (or null), fractions (a1..a3, coverage, bad_*, d1_all) in [0, 1].
void ValidateResultLine(const nlohmann::json& line, const std::string& where);

// One line of a results file: ParseJsonBounded + ValidateResultLine.
nlohmann::json ParseResultLine(const std::string& text, const std::string& where);

}  // namespace twoview
