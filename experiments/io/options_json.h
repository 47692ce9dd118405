// Options tables (geometry/util/options.h) to and from JSON: result files record every
// option of a method with its type (numbers as numbers, flags as booleans), and study
// configs set options by key.
#pragma once

#include <set>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "geometry/util/options.h"

namespace twoview {

// {key: value} for every field of the table.
template <class T>
nlohmann::json OptionsToJson(const OptionTable<T>& table, const T& options) {
  nlohmann::json j = nlohmann::json::object();
  for (const OptionInfo& info : table.Infos()) {
    const std::string text = table.Get(options, info.key);
    switch (info.type) {
      case OptionType::kBool:
        j[info.key] = option_text::ParseBool(text);
        break;
      case OptionType::kInt:
        j[info.key] = option_text::ParseInt(text);
        break;
      case OptionType::kUInt64:
        j[info.key] = option_text::ParseUInt64(text);
        break;
      case OptionType::kDouble:
        j[info.key] = option_text::ParseDouble(text);
        break;
      default:
        j[info.key] = text;
    }
  }
  return j;
}

// The text of a JSON scalar as an option reads it (strings as they are, numbers and booleans
// as JSON writes them).
inline std::string OptionTextOf(const nlohmann::json& v) {
  return v.is_string() ? v.get<std::string>() : v.dump();
}

// Sets the fields of `table` that `object` names (keys or aliases) and records them in *used;
// other keys are left to the caller. Errors read "<what>: <key>: <what is wrong>", with the
// key as written.
template <class T>
void OptionsFromJson(const OptionTable<T>& table, const nlohmann::json& object, T* options,
                     const std::string& what, std::set<std::string>* used = nullptr) {
  for (const auto& [key, value] : object.items()) {
    if (!table.Has(key)) continue;
    if (!value.is_primitive() || value.is_null())
      throw std::invalid_argument(what + ": " + key + ": must be a single value");
    try {
      table.Set(options, key, OptionTextOf(value));
    } catch (const OptionValueError& e) {
      throw std::invalid_argument(what + ": " + key + ": " + e.what());
    }
    if (used) used->insert(key);
  }
  table.Validate(*options, [&](const std::string& key) { return what + ": " + key; });
}

}  // namespace twoview
