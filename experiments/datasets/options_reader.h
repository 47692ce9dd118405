// Typed access to the options of a config entry (JSON; values from YAML configs arrive as
// strings, so numbers and booleans are also accepted in string form). Unknown keys are an
// error so that a typo in a config does not silently fall back to a default.
#pragma once

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/io/options_json.h"

namespace twoview::datasets {

class OptionsReader {
 public:
  // `what` names the entry in error messages, e.g. "dataset 'tum' (study.yaml)".
  OptionsReader(const nlohmann::json& object, std::string what);

  bool Has(const std::string& key) const;
  std::string String(const std::string& key, const std::string& fallback);
  double Number(const std::string& key, double fallback);
  int Int(const std::string& key, int fallback);
  // A random seed: an integer in [0, 2^53) (exact in the double a YAML or JSON number is
  // read as); a negative seed would wrap to 2^64 - 1.
  uint64_t Seed(const std::string& key, uint64_t fallback);
  bool Bool(const std::string& key, bool fallback);
  // The keys of `table` that the entry sets, read into *options and marked as known; then
  // the whole struct is validated. Errors name the entry and the key.
  template <class T>
  void ReadTable(const OptionTable<T>& table, T* options) {
    OptionsFromJson(table, object_, options, what_);
    for (const OptionInfo& info : table.Infos()) {
      used_.insert(info.key);
      used_.insert(info.aliases.begin(), info.aliases.end());
    }
  }
  // A list: a sequence (`[a, b]`) or one string of comma-separated items ("a,b"); items are
  // strings as JsonString gives them.
  std::vector<std::string> List(const std::string& key, const std::vector<std::string>& fallback);
  // Marks a key as known without reading it.
  void Ignore(const std::string& key) { used_.insert(key); }
  // Throws std::invalid_argument naming the first key that was never read.
  void RejectUnknown() const;

  const std::string& what() const { return what_; }

 private:
  const nlohmann::json* Find(const std::string& key);
  [[noreturn]] void Bad(const std::string& key, const std::string& why) const;

  const nlohmann::json& object_;
  std::string what_;
  std::set<std::string> used_;
};

// The entry's "path" resolved against the config's folder (empty when absent and not required;
// throws naming the entry when required and absent).
std::string DatasetPath(OptionsReader& o, const std::string& base_dir, bool required = true);

// Number / bool parsing of a JSON value that may be a string; throws naming `what`.
double JsonNumber(const nlohmann::json& v, const std::string& what);
bool JsonBool(const nlohmann::json& v, const std::string& what);
std::string JsonString(const nlohmann::json& v);  // strings as-is, other scalars dumped

}  // namespace twoview::datasets
