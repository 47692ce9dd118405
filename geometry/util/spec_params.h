// Parsing of the small "name:key=value,key=value" specs used by matchers and masks.
#pragma once

#include <map>
#include <set>
#include <string>

namespace twoview {

struct SpecParams {
  std::string name;                           // part before ':'
  std::map<std::string, std::string> values;  // key -> value as written
  std::string text;                           // the whole spec, for error messages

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

}  // namespace twoview
