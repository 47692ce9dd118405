// Parsing of the small "name:key=value,key=value" specs used by matchers and masks.
#pragma once

#include <map>
#include <set>
#include <stdexcept>
#include <string>

#include "geometry/util/options.h"

namespace twoview {

struct SpecParams {
  std::string name;                           // part before ':'
  std::map<std::string, std::string> values;  // key -> value as written
  std::string text;                           // the whole spec, for error messages
  std::string argument;                       // for "name:PATH" entries: everything after ':'

  // Throws std::invalid_argument naming the spec when a key is not in `allowed`.
  void CheckKeys(const std::set<std::string>& allowed) const;
  bool Has(const std::string& key) const { return values.count(key) > 0; }
  // Typed getters; throw std::invalid_argument naming the spec and key on a malformed value.
  double GetDouble(const std::string& key, double fallback) const;
  int GetInt(const std::string& key, int fallback) const;
};

// "fb:tau=1.5" -> {name "fb", values {tau: "1.5"}}; "grid" -> {name "grid"}.
// `what` names the input in error messages (e.g. "--mask").
SpecParams ParseSpecParams(const std::string& text, const std::string& what);

// The options of a spec component from its key=value pairs, read through the component's
// options table, starting from `options` (SpecOptions: from T{}). Unknown keys and bad values throw
// std::invalid_argument
// "<what> '<spec>': ..." naming the key and the allowed ones.
template <class T>
T SpecOptionsFrom(const OptionTable<T>& table, const SpecParams& spec, const std::string& what,
                  T options) {
  for (const auto& [key, value] : spec.values) {
    if (!table.Has(key)) {
      std::string allowed;
      for (const OptionInfo& info : table.Infos())
        allowed += (allowed.empty() ? "" : ", ") + info.key;
      throw std::invalid_argument(what + " '" + spec.text + "': unknown parameter '" + key +
                                  "' for '" + spec.name +
                                  "' (allowed: " + (allowed.empty() ? "none" : allowed) + ")");
    }
    try {
      table.Set(&options, key, value);
    } catch (const OptionValueError& e) {
      throw std::invalid_argument(what + " '" + spec.text + "': " + key + " " + e.what());
    }
  }
  table.Validate(options,
                 [&](const std::string& key) { return what + " '" + spec.text + "': " + key; });
  return options;
}

template <class T>
T SpecOptions(const OptionTable<T>& table, const SpecParams& spec, const std::string& what) {
  return SpecOptionsFrom(table, spec, what, T{});
}

// "name:key=value,..." with every field of the table (as result files record a component).
template <class T>
std::string SpecText(const std::string& name, const OptionTable<T>& table, const T& options) {
  std::string text = name;
  char sep = ':';
  for (const OptionInfo& info : table.Infos()) {
    text += sep + info.key + "=" + table.Get(options, info.key);
    sep = ',';
  }
  return text;
}

}  // namespace twoview
