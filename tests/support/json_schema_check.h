// The subset of JSON Schema that docs/schema/*.json use: type (one or a list), required,
// properties, patternProperties, additionalProperties (false or a schema), items, minItems,
// maxItems, enum, const and local "$ref": "#/$defs/NAME". Returns the problems found, each
// with the JSON path; empty when the value conforms. tests/python/schema_check.py is the same
// checker for the Python records.
#pragma once

#include <algorithm>
#include <regex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace twoview::testing {

inline bool HasJsonType(const nlohmann::json& v, const std::string& type) {
  if (type == "object") return v.is_object();
  if (type == "array") return v.is_array();
  if (type == "string") return v.is_string();
  if (type == "boolean") return v.is_boolean();
  if (type == "null") return v.is_null();
  if (type == "integer") return v.is_number_integer();
  if (type == "number") return v.is_number();
  return false;
}

inline void CheckSchema(const nlohmann::json& schema, const nlohmann::json& root,
                        const nlohmann::json& v, const std::string& path,
                        std::vector<std::string>* problems) {
  if (schema.contains("$ref")) {
    const std::string ref = schema["$ref"];
    const std::string prefix = "#/$defs/";
    if (ref.rfind(prefix, 0) != 0 || !root["$defs"].contains(ref.substr(prefix.size()))) {
      problems->push_back(path + ": unresolved $ref " + ref);
      return;
    }
    CheckSchema(root["$defs"][ref.substr(prefix.size())], root, v, path, problems);
    return;
  }
  if (schema.contains("type")) {
    const nlohmann::json types =
        schema["type"].is_array() ? schema["type"] : nlohmann::json::array({schema["type"]});
    bool ok = false;
    for (const auto& t : types) ok = ok || HasJsonType(v, t.get<std::string>());
    if (!ok) {
      problems->push_back(path + ": expected type " + types.dump() + ", got " +
                          v.dump().substr(0, 80));
      return;
    }
  }
  if (schema.contains("const") && v != schema["const"])
    problems->push_back(path + ": expected " + schema["const"].dump() + ", got " + v.dump());
  if (schema.contains("enum") &&
      std::find(schema["enum"].begin(), schema["enum"].end(), v) == schema["enum"].end())
    problems->push_back(path + ": " + v.dump() + " not in " + schema["enum"].dump());
  if (v.is_object()) {
    for (const auto& key : schema.value("required", nlohmann::json::array()))
      if (!v.contains(key.get<std::string>()))
        problems->push_back(path + ": missing required key " + key.dump());
    const nlohmann::json none = nlohmann::json::object();
    const nlohmann::json& properties = schema.contains("properties") ? schema["properties"] : none;
    const nlohmann::json& patterns =
        schema.contains("patternProperties") ? schema["patternProperties"] : none;
    for (const auto& [key, value] : v.items()) {
      bool known = false;
      if (properties.contains(key)) {
        known = true;
        CheckSchema(properties[key], root, value, path + "." + key, problems);
      }
      for (const auto& [pattern, sub] : patterns.items()) {
        if (!std::regex_search(key, std::regex(pattern))) continue;
        known = true;
        CheckSchema(sub, root, value, path + "." + key, problems);
      }
      if (known || !schema.contains("additionalProperties")) continue;
      const nlohmann::json& extra = schema["additionalProperties"];
      if (extra.is_boolean() && !extra.get<bool>())
        problems->push_back(path + ": key \"" + key + "\" is not in the schema");
      else if (extra.is_object())
        CheckSchema(extra, root, value, path + "." + key, problems);
    }
  }
  if (v.is_array()) {
    if (schema.contains("minItems") && v.size() < schema["minItems"].get<size_t>())
      problems->push_back(path + ": fewer than " + schema["minItems"].dump() + " items");
    if (schema.contains("maxItems") && v.size() > schema["maxItems"].get<size_t>())
      problems->push_back(path + ": more than " + schema["maxItems"].dump() + " items");
    if (schema.contains("items"))
      for (size_t i = 0; i < v.size(); ++i)
        CheckSchema(schema["items"], root, v[i], path + "[" + std::to_string(i) + "]", problems);
  }
}

inline std::vector<std::string> SchemaProblems(const nlohmann::json& schema,
                                               const nlohmann::json& value) {
  std::vector<std::string> problems;
  CheckSchema(schema, schema, value, "$", &problems);
  return problems;
}

}  // namespace twoview::testing
