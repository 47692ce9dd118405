// Command-line flags from an options table (geometry/util/options.h): every field becomes
// --key-with-dashes (a bool also gets --no-key), grouped under `group` in --help, with the
// default shown. Values are applied after parsing, so a malformed or invalid value is one
// error naming the flag as the user wrote it.
#pragma once

#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

#include "geometry/util/options.h"

namespace twoview::cli {

template <class T>
class OptionFlags {
 public:
  // Adds the table's flags to `app`; `skip` lists keys the command does not offer.
  OptionFlags(CLI::App& app, const OptionTable<T>& table, const std::string& group,
              std::set<std::string> skip = {})
      : table_(table), values_(std::make_shared<std::map<std::string, std::string>>()) {
    for (const OptionInfo& info : table.Infos()) {
      if (skip.count(info.key)) continue;
      const std::string flag = OptionFlag(info.key);
      std::string names = flag;  // an alias (an older key) is an older flag
      for (const std::string& alias : info.aliases) names += "," + OptionFlag(alias);
      auto values = values_;
      const std::string key = info.key;
      if (info.type == OptionType::kBool) {
        app.add_flag_function(
               names + ",!--no-" + flag.substr(2),
               [values, key](int64_t n) { (*values)[key] = n > 0 ? "true" : "false"; },
               info.help + " (default " + info.default_text + ")")
            ->group(group);
      } else {
        std::string help = info.help;
        if (info.type == OptionType::kChoice) {
          std::string choices;
          for (const std::string& c : info.choices) choices += (choices.empty() ? "" : "|") + c;
          help += ": " + choices;
        }
        app.add_option_function<std::string>(
               names, [values, key](const std::string& v) { (*values)[key] = v; }, help)
            ->default_str(info.default_text)
            ->type_name(TypeName(info.type))
            ->group(group);
      }
    }
  }

  bool Given(const std::string& key) const { return values_->count(key) > 0; }

  // Writes the given flags into *target and validates it; throws std::invalid_argument
  // "--flag: what is wrong".
  void Apply(T* target) const {
    for (const auto& [key, text] : *values_) {
      try {
        table_.Set(target, key, text);
      } catch (const OptionValueError& e) {
        throw std::invalid_argument(OptionFlag(key) + ": " + e.what());
      }
    }
    table_.Validate(*target, [](const std::string& key) { return OptionFlag(key); });
  }

 private:
  static const char* TypeName(OptionType t) {
    switch (t) {
      case OptionType::kInt:
      case OptionType::kUInt64:
        return "INT";
      case OptionType::kDouble:
        return "FLOAT";
      case OptionType::kChoice:
        return "NAME";
      default:
        return "TEXT";
    }
  }

  const OptionTable<T>& table_;
  std::shared_ptr<std::map<std::string, std::string>> values_;
};

}  // namespace twoview::cli
