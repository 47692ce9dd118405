// Options tables as keyword arguments, docstrings and `twoview.options(name)`.
#include "options.h"

#include <cmath>
#include <deque>
#include <map>
#include <sstream>

#include "experiments/pipelines/depth_pipeline.h"
#include "experiments/pipelines/pose_pipeline.h"
#include "extra_tables.h"
#include "geometry/pose/relative_pose_options.h"

namespace twoview::python {
namespace {

struct NamedTable {
  std::string cxx_struct;
  std::vector<OptionInfo> infos;
};

std::map<std::string, NamedTable>& Tables() {
  static std::map<std::string, NamedTable> tables;
  return tables;
}

// function -> table names, read by gen_stubs.py.
std::map<std::string, std::vector<std::string>>& Functions() {
  static std::map<std::string, std::vector<std::string>> functions;
  return functions;
}

const char* TypeName(OptionType t) {
  switch (t) {
    case OptionType::kBool:
      return "bool";
    case OptionType::kInt:
    case OptionType::kUInt64:
      return "int";
    case OptionType::kDouble:
      return "float";
    default:
      return "str";
  }
}

bool IsBool(const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return true;
  const py::object np_bool = py::module_::import("numpy").attr("bool_");
  return py::isinstance(v, np_bool);
}

// An integer (int, numpy integer; not bool) as text, or "" when `v` is not one.
std::string IntegerText(const py::handle& v) {
  if (IsBool(v)) return "";
  if (py::isinstance<py::int_>(v) || py::hasattr(v, "__index__")) {
    if (py::isinstance<py::float_>(v)) return "";
    try {
      return py::str(py::module_::import("operator").attr("index")(v));
    } catch (const py::error_already_set&) {
      return "";
    }
  }
  return "";
}

std::string Repr(const py::handle& v) { return py::repr(v); }

// Levenshtein distance for "did you mean".
size_t Distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

py::object TypedValue(const OptionInfo& info, const std::string& text) {
  switch (info.type) {
    case OptionType::kBool:
      return py::bool_(option_text::ParseBool(text));
    case OptionType::kInt:
      return py::int_(option_text::ParseInt(text));
    case OptionType::kUInt64:
      return py::int_(option_text::ParseUInt64(text));
    case OptionType::kDouble:
      return py::float_(option_text::ParseDouble(text));
    default:
      return py::str(text);
  }
}

std::string DefaultRepr(const OptionInfo& info) {
  return Repr(TypedValue(info, info.default_text));
}

py::list InfoList(const std::vector<OptionInfo>& infos) {
  py::list out;
  for (const OptionInfo& i : infos) {
    py::dict d;
    d["key"] = i.key;
    d["type"] = TypeName(i.type);
    d["default"] = TypedValue(i, i.default_text);
    d["help"] = i.help;
    d["choices"] = i.choices;
    d["aliases"] = i.aliases;
    out.append(MakeRecord("Option", d));
  }
  return out;
}

}  // namespace

std::string OptionText(const OptionInfo& info, const py::handle& value) {
  const std::string& key = info.key;
  switch (info.type) {
    case OptionType::kBool:
      if (!IsBool(value)) ThrowValue(key + ": must be True or False, got " + Repr(value));
      return value.cast<bool>() ? "true" : "false";
    case OptionType::kInt:
    case OptionType::kUInt64: {
      const std::string text = IntegerText(value);
      if (text.empty()) ThrowValue(key + ": must be an integer, got " + Repr(value));
      return text;
    }
    case OptionType::kDouble: {
      if (IsBool(value)) ThrowValue(key + ": must be a number, got " + Repr(value));
      double v = 0;
      try {
        v = py::float_(py::reinterpret_borrow<py::object>(value));  // int, float, numpy scalars
      } catch (const py::error_already_set&) {
        ThrowValue(key + ": must be a number, got " + Repr(value));
      }
      if (!std::isfinite(v)) ThrowValue(key + ": must be a finite number, got " + Repr(value));
      return option_text::Format(v);
    }
    default:
      if (py::isinstance<py::str>(value)) return value.cast<std::string>();
      if (py::hasattr(value, "__fspath__"))
        return py::str(py::module_::import("os").attr("fspath")(value));
      ThrowValue(key + ": must be a string, got " + Repr(value));
  }
}

void UnknownOption(const std::string& where, const std::string& key,
                   const std::vector<OptionInfo>& infos) {
  std::string known, close;
  size_t best = 3;  // suggest only near misses
  for (const OptionInfo& i : infos) {
    known += (known.empty() ? "" : ", ") + i.key;
    const size_t d = Distance(key, i.key);
    if (d < best) best = d, close = i.key;
  }
  ThrowValue(where + ": unknown option '" + key + "'" +
             (close.empty() ? "" : " (did you mean '" + close + "'?)") + "; known: " + known);
}

py::object OptionDefault(const std::vector<OptionInfo>& infos, const std::string& key) {
  for (const OptionInfo& i : infos)
    if (i.key == key) return TypedValue(i, i.default_text);
  throw std::logic_error("OptionDefault: no option '" + key + "'");
}

py::dict OptionsDict(const std::vector<OptionInfo>& infos,
                     const std::function<std::string(const std::string&)>& get) {
  py::dict d;
  for (const OptionInfo& i : infos) d[py::str(i.key)] = TypedValue(i, get(i.key));
  return d;
}

std::string OptionsDoc(const std::vector<OptionInfo>& infos, const std::string& title) {
  std::ostringstream s;
  s << title << " (keyword arguments):\n";
  for (const OptionInfo& i : infos) {
    s << "    " << i.key << ": " << TypeName(i.type) << " = " << DefaultRepr(i) << "\n        "
      << i.help;
    if (!i.choices.empty()) {
      s << " (one of:";
      for (const std::string& c : i.choices) s << " " << c;
      s << ")";
    }
    s << "\n";
  }
  return s.str();
}

const char* DocWithOptions(const std::string& function, const std::string& summary,
                           const std::vector<std::string>& table_names,
                           const std::string& extra_keywords) {
  static std::deque<std::string> docs;  // stable addresses
  Functions()[function] = table_names;
  std::string doc = summary;
  if (!extra_keywords.empty()) doc += "\n\n" + extra_keywords;
  for (const std::string& name : table_names) {
    const NamedTable& t = Tables().at(name);
    doc += "\n\n" + OptionsDoc(t.infos, "Options of " + t.cxx_struct);
  }
  docs.push_back(doc);
  return docs.back().c_str();
}

void RegisterTable(const std::string& name, const std::string& cxx_struct,
                   std::vector<OptionInfo> infos) {
  Tables()[name] = NamedTable{cxx_struct, std::move(infos)};
}

const std::vector<OptionInfo>& TableInfos(const std::string& name) {
  return Tables().at(name).infos;
}

std::string SpecWithParams(const std::string& spec, const py::kwargs& params,
                           const std::string& name) {
  if (params.empty()) return spec;
  std::string text = spec;
  char sep = spec.find(':') == std::string::npos ? ':' : ',';
  for (const auto& [k, v] : params) {
    const std::string key = py::cast<std::string>(k);
    std::string value;
    if (IsBool(v)) {
      value = v.cast<bool>() ? "1" : "0";
    } else if (!IntegerText(v).empty()) {
      value = IntegerText(v);
    } else if (py::isinstance<py::float_>(v)) {
      value = option_text::Format(v.cast<double>());
    } else if (py::isinstance<py::str>(v)) {
      value = v.cast<std::string>();
    } else {
      ThrowValue(name + ": parameter " + key + ": must be a number, a bool or a string, got " +
                 Repr(v));
    }
    if (value.find_first_of(",:+") != std::string::npos)
      ThrowValue(name + ": parameter " + key + ": value '" + value +
                 "' may not hold ',', ':' or '+'");
    text += sep + key + "=" + value;
    sep = ',';
  }
  return text;
}

void RegisterOptions(py::module_& m) {
  RegisterTable("relative_pose", "RelativePoseOptions", RelativePoseOptions::Table().Infos());
  RegisterTable("ransac", "RansacOptions", RansacOptions::Table().Infos());
  RegisterTable("refine", "RefineOptions", RefineOptions::Table().Infos());
  RegisterTable("degeneracy", "DegeneracyOptions", DegeneracyOptions::Table().Infos());
  RegisterTable("pose_pipeline", "PosePipelineOptions", PosePipelineOptions::Table().Infos());
  RegisterTable("depth_pipeline", "DepthPipelineOptions", DepthPipelineOptions::Table().Infos());
  RegisterExtraTables();

  m.def(
      "options",
      [](const std::string& name) {
        if (!Tables().count(name)) {
          std::string known;
          for (const auto& [n, t] : Tables()) known += (known.empty() ? "" : ", ") + n;
          ThrowValue("options: unknown table '" + name + "' (known: " + known + ")");
        }
        return InfoList(Tables().at(name).infos);
      },
      py::arg("name"),
      "The options of a table (keyword arguments of the functions it configures): a list of\n"
      "records with key, type, default, help, choices and aliases. `option_tables()` names them.");
  m.def(
      "option_tables",
      [] {
        py::dict d;
        for (const auto& [n, t] : Tables()) d[py::str(n)] = t.cxx_struct;
        return d;
      },
      "Names of the options tables -> the C++ struct each one configures.");
  // Read by gen_stubs.py after every Register* ran (see module.cc).
  m.def("_option_functions", [] {
    py::dict d;
    for (const auto& [f, names] : Functions()) d[py::str(f)] = names;
    return d;
  });
}

}  // namespace twoview::python
