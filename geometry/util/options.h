// Options declared once. An OptionTable<T> lists the fields of an options struct T, each with
// its key, member, help and validity check; the default is whatever T{} holds. Command-line
// flags (--key-with-dashes), study-config keys, result JSON and Python keyword arguments are
// all read from the table, so an option is written in one place, next to the code it
// configures:
//
//   const OptionTable<RansacOptions>& RansacOptions::Table() {
//     static const auto table = OptionTable<RansacOptions>()
//         .Add("threshold_px", &RansacOptions::threshold_px, "Sampson threshold (pixels)",
//         Positive()) .Add("seed", &RansacOptions::seed, "random seed (same seed, same result)");
//     return table;
//   }
//
// Errors say what is wrong with a value ("must be positive, got -1"); the caller prefixes the
// key the way its user wrote it (a flag, a YAML key in a study, a Python keyword).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace twoview {

enum class OptionType { kBool, kInt, kUInt64, kDouble, kString, kChoice };

// A value that does not parse or fails its check; the message names no key.
class OptionValueError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Text <-> value conversions shared by every table (strict: the whole text must parse).
namespace option_text {
bool ParseBool(const std::string& text);  // true/false, 1/0, yes/no, on/off
int ParseInt(const std::string& text);
uint64_t ParseUInt64(const std::string& text);  // rejects negative numbers
double ParseDouble(const std::string& text);    // finite numbers only
std::string Format(bool v);
std::string Format(int v);
std::string Format(uint64_t v);
std::string Format(double v);  // shortest text that reads back the same
}  // namespace option_text

// A check returns "" when the value is fine, else what is wrong ("must be positive").
template <class V>
using OptionCheck = std::function<std::string(const V&)>;
OptionCheck<double> Positive();
OptionCheck<int> PositiveInt();
OptionCheck<double> NonNegative();
OptionCheck<int> AtLeast(int min);
OptionCheck<int> IntRange(int lo, int hi);  // lo <= v <= hi
OptionCheck<double> AtLeast(double min);
OptionCheck<double> InRange(double lo, double hi);    // lo <= v <= hi
OptionCheck<double> OpenRange(double lo, double hi);  // lo < v < hi

struct OptionInfo {
  std::string key;  // snake_case; the CLI flag is --key-with-dashes
  std::string help;
  OptionType type = OptionType::kString;
  std::vector<std::string> choices;  // kChoice
  std::vector<std::string> aliases;  // other keys accepted when reading (older names)
  std::string default_text;          // the value in T{}
};

// "threshold_px" -> "--threshold-px".
std::string OptionFlag(const std::string& key);

// "help (key1, key2)": a plug-in's help with the keys of its options, so that a registry's help
// text cannot list other keys than its table; `help` alone when there are none.
std::string WithKeys(const std::string& help, const std::vector<OptionInfo>& infos);
template <class T>
class OptionTable;
template <class T>
std::string WithKeys(const std::string& help, const OptionTable<T>& table) {
  return WithKeys(help, table.Infos());
}

template <class T>
class OptionTable {
 public:
  OptionTable& Add(std::string key, bool T::*m, std::string help) {
    return AddField<bool>(std::move(key), OptionType::kBool, m, std::move(help), nullptr,
                          option_text::ParseBool);
  }
  OptionTable& Add(std::string key, int T::*m, std::string help, OptionCheck<int> check = nullptr) {
    return AddField<int>(std::move(key), OptionType::kInt, m, std::move(help), std::move(check),
                         option_text::ParseInt);
  }
  OptionTable& Add(std::string key, uint64_t T::*m, std::string help) {
    return AddField<uint64_t>(std::move(key), OptionType::kUInt64, m, std::move(help), nullptr,
                              option_text::ParseUInt64);
  }
  OptionTable& Add(std::string key, double T::*m, std::string help,
                   OptionCheck<double> check = nullptr) {
    return AddField<double>(std::move(key), OptionType::kDouble, m, std::move(help),
                            std::move(check), option_text::ParseDouble);
  }
  OptionTable& Add(std::string key, std::string T::*m, std::string help,
                   OptionCheck<std::string> check = nullptr) {
    return AddField<std::string>(std::move(key), OptionType::kString, m, std::move(help),
                                 std::move(check), [](const std::string& s) { return s; });
  }
  // An enum (or any value type) written as one of `names`.
  template <class E>
  OptionTable& AddChoice(std::string key, E T::*m, std::vector<std::pair<std::string, E>> names,
                         std::string help) {
    Field f;
    f.info.key = std::move(key);
    f.info.help = std::move(help);
    f.info.type = OptionType::kChoice;
    for (const auto& [n, v] : names) f.info.choices.push_back(n);
    auto table = std::make_shared<std::vector<std::pair<std::string, E>>>(std::move(names));
    f.get = [m, table](const T& o) {
      for (const auto& [n, v] : *table)
        if (v == o.*m) return n;
      return std::string("?");
    };
    f.set = [m, table](T& o, const std::string& text) {
      for (const auto& [n, v] : *table) {
        if (n == text) {
          o.*m = v;
          return;
        }
      }
      std::string known;
      for (const auto& [n, v] : *table) known += (known.empty() ? "" : ", ") + n;
      throw OptionValueError("must be one of " + known + ", got '" + text + "'");
    };
    f.check = [](const T&) { return std::string(); };
    return Push(std::move(f));
  }
  // A key accepted on input for the last field added (e.g. an older name).
  OptionTable& Alias(std::string alias) {
    fields_.back().info.aliases.push_back(std::move(alias));
    return *this;
  }
  // Every field of `sub`, for the member `m` of type S (keys stay flat: they must be unique).
  template <class S>
  OptionTable& Include(S T::*m, const OptionTable<S>& sub) {
    for (const auto& sf : sub.fields_) {
      Field f;
      f.info = sf.info;
      f.get = [m, g = sf.get](const T& o) { return g(o.*m); };
      f.set = [m, s = sf.set](T& o, const std::string& text) { s(o.*m, text); };
      f.check = [m, c = sf.check](const T& o) { return c(o.*m); };
      Push(std::move(f));
    }
    for (const auto& [keys, c] : sub.struct_checks_)
      struct_checks_.emplace_back(keys, [m, c = c](const T& o) { return c(o.*m); });
    return *this;
  }
  // A check across fields; `keys` are the options its message is about (for naming them).
  OptionTable& Require(std::vector<std::string> keys, std::function<std::string(const T&)> check) {
    struct_checks_.emplace_back(std::move(keys), std::move(check));
    return *this;
  }

  const std::vector<OptionInfo>& Infos() const { return infos_; }
  // The canonical key of `key_or_alias`, or nullopt.
  std::optional<std::string> Canonical(const std::string& key_or_alias) const {
    for (const Field& f : fields_) {
      if (f.info.key == key_or_alias) return f.info.key;
      for (const std::string& a : f.info.aliases)
        if (a == key_or_alias) return f.info.key;
    }
    return std::nullopt;
  }
  bool Has(const std::string& key_or_alias) const { return Canonical(key_or_alias).has_value(); }

  // Sets a field from text (key or alias); throws OptionValueError (no key in the message)
  // on a malformed value, std::logic_error on an unknown key (check with Has first).
  void Set(T* o, const std::string& key, const std::string& text) const {
    FieldOf(key).set(*o, text);
  }
  std::string Get(const T& o, const std::string& key) const { return FieldOf(key).get(o); }

  // The first failed check as {key (or the first of a cross-field check's keys), message}.
  std::optional<std::pair<std::string, std::string>> FirstError(const T& o) const {
    for (const Field& f : fields_) {
      std::string why = f.check(o);
      if (!why.empty()) return std::make_pair(f.info.key, why);
    }
    for (const auto& [keys, c] : struct_checks_) {
      std::string why = c(o);
      if (!why.empty()) return std::make_pair(keys.empty() ? std::string() : keys.front(), why);
    }
    return std::nullopt;
  }
  // Throws std::invalid_argument "<name_of(key)>: <message>" on the first failed check.
  void Validate(const T& o, const std::function<std::string(const std::string&)>& name_of) const {
    if (auto e = FirstError(o)) throw std::invalid_argument(name_of(e->first) + ": " + e->second);
  }
  void Validate(const T& o) const {
    Validate(o, [](const std::string& k) { return k; });
  }

 private:
  template <class S>
  friend class OptionTable;

  struct Field {
    OptionInfo info;
    std::function<std::string(const T&)> get;
    std::function<void(T&, const std::string&)> set;
    std::function<std::string(const T&)> check;
  };

  template <class V, class Parse>
  OptionTable& AddField(std::string key, OptionType type, V T::*m, std::string help,
                        OptionCheck<V> check, Parse parse) {
    Field f;
    f.info.key = std::move(key);
    f.info.help = std::move(help);
    f.info.type = type;
    f.get = [m](const T& o) { return FormatValue(o.*m); };
    f.set = [m, parse, check](T& o, const std::string& text) {
      V v = parse(text);
      if (check) {
        const std::string why = check(v);
        if (!why.empty()) throw OptionValueError(why);
      }
      o.*m = std::move(v);
    };
    f.check = [m, check](const T& o) { return check ? check(o.*m) : std::string(); };
    return Push(std::move(f));
  }
  static std::string FormatValue(const std::string& v) { return v; }
  template <class V>
  static std::string FormatValue(const V& v) {
    return option_text::Format(v);
  }

  OptionTable& Push(Field f) {
    if (Has(f.info.key)) throw std::logic_error("option '" + f.info.key + "' declared twice");
    f.info.default_text = f.get(T{});
    fields_.push_back(std::move(f));
    infos_.clear();
    for (const Field& x : fields_) infos_.push_back(x.info);
    return *this;
  }
  const Field& FieldOf(const std::string& key) const {
    const std::optional<std::string> k = Canonical(key);
    for (const Field& f : fields_)
      if (k && f.info.key == *k) return f;
    throw std::logic_error("unknown option '" + key + "'");
  }

  std::vector<Field> fields_;
  std::vector<OptionInfo> infos_;
  std::vector<std::pair<std::vector<std::string>, std::function<std::string(const T&)>>>
      struct_checks_;
};

}  // namespace twoview
