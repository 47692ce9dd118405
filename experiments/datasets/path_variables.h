// ${NAME} variables in dataset entries of study configs, so that one config serves every
// machine: `path: ${TWOVIEW_DATA}/kitti_raw` takes the data root from the environment
// (`twoview study --data-root DIR` sets TWOVIEW_DATA to DIR, made absolute).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace twoview::datasets {

// Replaces every ${NAME} (NAME: letters, digits, '_') of `text` by the environment variable's
// value. Throws std::invalid_argument naming `what` and the variable when it is unset or
// empty, or when a "${" is not closed.
std::string ExpandVariables(const std::string& text, const std::string& what);
// The same for every string value of a JSON object or array, recursively.
nlohmann::json ExpandVariablesIn(const nlohmann::json& value, const std::string& what);

}  // namespace twoview::datasets
