// Keyword arguments from the library's options tables (geometry/util/options.h): every key of
// a table is a keyword argument of the functions it configures, checked by the table itself,
// so a new option (or a new solver name, mask, matcher) appears in Python with no binding code.
// Docstrings and the .pyi stubs list the same keys with their defaults (OptionsDoc,
// `_option_tables`).
#pragma once

#include <functional>
#include <set>
#include <string>
#include <vector>

#include "bindings.h"
#include "geometry/util/options.h"

namespace twoview::python {

// The text an options table parses from a Python value of an option of `info`'s type; raises
// ValueError "<key>: must be ..., got ..." (TypeError-like mistakes too: the spec of the
// module is "a bad value raises ValueError naming the keyword").
std::string OptionText(const OptionInfo& info, const py::handle& value);

// Raises ValueError "<where>: unknown option '<key>' (did you mean ...?; known: ...)".
[[noreturn]] void UnknownOption(const std::string& where, const std::string& key,
                                const std::vector<OptionInfo>& infos);

// Sets the fields of `table` named in `kwargs` on *options; keys in `extra` are left to the
// caller, any other key raises. The whole struct is then validated ("<key>: ...").
template <class T>
void SetOptions(const OptionTable<T>& table, const py::kwargs& kwargs, T* options,
                const std::string& where, const std::set<std::string>& extra = {}) {
  for (const auto& [k, v] : kwargs) {
    const std::string key = py::cast<std::string>(k);
    if (extra.count(key)) continue;
    if (!table.Has(key)) UnknownOption(where, key, table.Infos());
    const auto canonical = *table.Canonical(key);
    const OptionInfo* info = nullptr;
    for (const OptionInfo& i : table.Infos())
      if (i.key == canonical) info = &i;
    const std::string text = OptionText(*info, v);
    try {
      table.Set(options, key, text);
    } catch (const OptionValueError& e) {
      ThrowValue(key + ": " + e.what());
    }
  }
  if (auto e = table.FirstError(*options)) ThrowValue(e->first + ": " + e->second);
}

template <class T>
T OptionsFrom(const OptionTable<T>& table, const py::kwargs& kwargs, const std::string& where,
              const std::set<std::string>& extra = {}, T options = T{}) {
  SetOptions(table, kwargs, &options, where, extra);
  return options;
}

// The default of option `key` (its struct's initializer) as a typed Python value: the default
// of a keyword argument that an options table also declares, so that it is written once.
py::object OptionDefault(const std::vector<OptionInfo>& infos, const std::string& key);
template <class T>
py::object OptionDefault(const OptionTable<T>& table, const std::string& key) {
  return OptionDefault(table.Infos(), key);
}

// {key: value} of every field, typed (bool, int, float, str).
py::dict OptionsDict(const std::vector<OptionInfo>& infos,
                     const std::function<std::string(const std::string&)>& get);
template <class T>
py::dict OptionsDict(const OptionTable<T>& table, const T& options) {
  return OptionsDict(table.Infos(),
                     [&](const std::string& key) { return table.Get(options, key); });
}

// The "Options" section of a docstring: one entry per key with its type, default, choices
// and help.
std::string OptionsDoc(const std::vector<OptionInfo>& infos, const std::string& title = "Options");
// Docstring = summary + the options of `table_names` (registered with RegisterTable), and
// records `function -> table_names` for the .pyi generator (`_twoview._option_functions`).
// The text lives as long as the module (pybind11 keeps the pointer).
const char* DocWithOptions(const std::string& function, const std::string& summary,
                           const std::vector<std::string>& table_names,
                           const std::string& extra_keywords = "");

// A named table for docstrings, `twoview.options(name)` and the stubs.
void RegisterTable(const std::string& name, const std::string& cxx_struct,
                   std::vector<OptionInfo> infos);
const std::vector<OptionInfo>& TableInfos(const std::string& name);

// kwargs of a spec component ("dis", preset="fast") -> "dis:preset=fast"; values formatted
// as the component's own table parses them.
std::string SpecWithParams(const std::string& spec, const py::kwargs& params,
                           const std::string& name);

}  // namespace twoview::python
