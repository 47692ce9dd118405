#include "experiments/datasets/path_variables.h"

#include <cctype>
#include <cstdlib>
#include <stdexcept>

namespace twoview::datasets {

std::string ExpandVariables(const std::string& text, const std::string& what) {
  std::string out;
  for (size_t i = 0; i < text.size();) {
    if (text.compare(i, 2, "${") != 0) {
      out += text[i++];
      continue;
    }
    const size_t close = text.find('}', i + 2);
    if (close == std::string::npos)
      throw std::invalid_argument(what + ": unclosed '${' in '" + text + "'");
    const std::string name = text.substr(i + 2, close - i - 2);
    bool valid = !name.empty() && !std::isdigit(static_cast<unsigned char>(name[0]));
    for (char c : name) valid = valid && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
    if (!valid)
      throw std::invalid_argument(what + ": bad variable name '${" + name + "}' in '" + text + "'");
    const char* value = std::getenv(name.c_str());
    if (!value || !*value)
      throw std::invalid_argument(
          what + ": ${" + name + "} is not set" +
          (name == "TWOVIEW_DATA" ? " (give the data root as `data_root`, or export TWOVIEW_DATA)"
                                  : " (export it)"));
    out += value;
    i = close + 1;
  }
  return out;
}

nlohmann::json ExpandVariablesIn(const nlohmann::json& value, const std::string& what) {
  if (value.is_string()) return ExpandVariables(value.get<std::string>(), what);
  if (!value.is_object() && !value.is_array()) return value;
  nlohmann::json out = value;
  for (auto& item : out) item = ExpandVariablesIn(item, what);
  return out;
}

}  // namespace twoview::datasets
