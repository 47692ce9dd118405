#include "experiments/studies/config_limits.h"

#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "geometry/util/input_error.h"
#include "geometry/util/utf8.h"

namespace twoview {

void CheckYamlExpansion(const YAML::Node& root, const std::string& what) {
  // Depth-first with an explicit stack, so the walk itself cannot overflow the call stack;
  // it stops at the first node over the limit, so it costs at most kMaxStudyConfigNodes steps.
  std::vector<std::pair<YAML::Node, int>> stack = {{root, 0}};
  size_t count = 0;
  while (!stack.empty()) {
    const auto [node, depth] = stack.back();
    stack.pop_back();
    if (++count > kMaxStudyConfigNodes)
      throw InputError(what, "the config expands to more than " +
                                 std::to_string(kMaxStudyConfigNodes) +
                                 " YAML nodes (aliases included)");
    if (depth > kMaxStudyConfigDepth)
      throw InputError(
          what, "the config nests deeper than " + std::to_string(kMaxStudyConfigDepth) + " levels");
    // yaml-cpp can return scalars that are not UTF-8 even for UTF-8 text (a NUL byte inside a
    // plain scalar gave a lone 0xA0), and nlohmann::json cannot dump those.
    if (node.IsScalar() && !IsValidUtf8(node.Scalar()))
      throw InputError(what, "a value near line " + std::to_string(node.Mark().line + 1) +
                                 " is not valid UTF-8");
    if (node.IsMap()) {
      for (const auto& kv : node) {
        stack.emplace_back(kv.first, depth + 1);
        stack.emplace_back(kv.second, depth + 1);
      }
    } else if (node.IsSequence()) {
      for (const auto& v : node) stack.emplace_back(v, depth + 1);
    }
  }
}

size_t CheckGridSize(const nlohmann::ordered_json& entry, size_t methods_so_far,
                     const std::string& what) {
  size_t combos = 1;
  const size_t room = kMaxStudyMethods >= methods_so_far ? kMaxStudyMethods - methods_so_far : 0;
  for (const auto& [key, value] : entry.items()) {
    if (!value.is_array()) continue;
    if (value.empty()) return 0;
    // combos * size > room, without overflow.
    if (value.size() > room / combos)
      throw InputError(what, "the method grid expands to more than " +
                                 std::to_string(kMaxStudyMethods) +
                                 " methods in all; split the study into several configs");
    combos *= value.size();
  }
  return combos;
}

std::string SubstitutePlaceholders(const std::string& name, const nlohmann::ordered_json& combo) {
  std::string out;
  size_t p = 0;
  while (p < name.size()) {
    const size_t open = name.find('{', p);
    const size_t close = open == std::string::npos ? std::string::npos : name.find('}', open + 1);
    if (close == std::string::npos) {
      out.append(name, p, std::string::npos);
      break;
    }
    out.append(name, p, open - p);
    const std::string key = name.substr(open + 1, close - open - 1);
    const auto it = combo.find(key);
    if (it != combo.end()) {
      out += it->is_string() ? it->get<std::string>() : it->dump();
      p = close + 1;
    } else {
      out += '{';  // not a placeholder of this entry: keep it, scan on after the brace
      p = open + 1;
    }
  }
  return out;
}

}  // namespace twoview
