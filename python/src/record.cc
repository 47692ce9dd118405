// twoview.Record: the small read-only result objects of the module (a flow, a triangulation,
// a dataset summary, ...): attribute access to named fields, a repr that lists them with
// arrays shown by shape, `as_dict()`, `keys()`, `[key]` and pickling. Records of results
// (MakeRecord with a RecordKind) also keep their JSON record and answer the deprecated names
// of their keys.
#include <sstream>

#include "bindings.h"

namespace twoview::python {
namespace {

struct Record {
  std::string kind;
  py::dict fields;
  py::dict aliases;             // deprecated name -> key
  std::string record = "null";  // the JSON record the fields were made from (results only)
};

std::string Short(const py::handle& v) {
  if (py::isinstance<py::array>(v)) {
    const py::array a = py::reinterpret_borrow<py::array>(v);
    if (a.size() <= 4 && a.ndim() <= 1) return py::repr(v);
    std::ostringstream s;
    s << "array(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) s << (i ? "x" : "") << a.shape(i);
    s << " " << std::string(py::str(a.dtype())) << ")";
    return s.str();
  }
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v) || py::isinstance<py::dict>(v)) {
    const size_t n = py::len(v);
    std::string r = py::repr(v);
    if (r.size() <= 60) return r;
    return std::string(py::str(py::type::of(v).attr("__name__"))) + " of " + std::to_string(n);
  }
  std::string r = py::repr(v);
  return r.size() <= 80 ? r : r.substr(0, 77) + "...";
}

// A field by its name or by a deprecated name (with a DeprecationWarning); null when neither.
py::object Field(const Record& r, const std::string& name) {
  if (r.fields.contains(name)) return r.fields[py::str(name)];
  if (r.aliases.contains(name)) {
    const std::string key = py::cast<std::string>(r.aliases[py::str(name)]);
    WarnDeprecated(r.kind, name, key);
    return r.fields[py::str(key)];
  }
  return py::object();
}

}  // namespace

py::object MakeRecord(const std::string& kind, py::dict fields) {
  return py::cast(Record{kind, std::move(fields), py::dict(), "null"});
}

py::object MakeRecord(const RecordKind& kind, const nlohmann::json& record, py::dict values) {
  py::dict aliases;
  for (const auto& [old, key] : kind.aliases) aliases[py::str(old)] = key;
  return py::cast(
      Record{kind.name, RecordFields(kind, record, values), std::move(aliases), record.dump()});
}

void RegisterRecord(py::module_& m) {
  py::class_<Record>(
      m, "Record",
      "A read-only result: its fields are attributes (`r.depth`), also reachable as r['depth'];\n"
      "`as_dict()` gives them as a dict. Picklable.")
      .def("__getattr__",
           [](const Record& r, const std::string& name) -> py::object {
             py::object v = Field(r, name);
             if (v) return v;
             throw py::attribute_error(r.kind + " has no field '" + name + "'");
           })
      .def("__getitem__",
           [](const Record& r, const std::string& name) -> py::object {
             py::object v = Field(r, name);
             if (v) return v;
             throw py::key_error(name);
           })
      .def("__contains__",
           [](const Record& r, const std::string& name) { return r.fields.contains(name); })
      .def("__dir__",
           [](const Record& r) {
             py::list names;
             for (const auto& kv : r.fields) names.append(kv.first);
             names.append("as_dict");
             names.append("keys");
             names.append("kind");
             return names;
           })
      .def("keys", [](const Record& r) { return py::list(r.fields.attr("keys")()); })
      .def(
          "as_dict", [](const Record& r) { return py::dict(r.fields); },
          "The fields as a new dict.")
      .def_property_readonly(
          "kind",
          [](const Record& r) -> py::object {
            py::object field = Field(r, "kind");  // a field of that name is what r.kind reads
            return field ? field : py::str(r.kind);
          },
          "What the record holds (its field `kind` where it has one, e.g. a ground-truth map's).")
      .def(
          "_record", [](const Record& r) { return JsonLoads(r.record); },
          "The JSON record the fields were made from (None for a listing).")
      .def("__repr__",
           [](const Record& r) {
             std::string s = r.kind + "(";
             bool first = true;
             for (const auto& [k, v] : r.fields) {
               s += (first ? "" : ", ") + std::string(py::str(k)) + "=" + Short(v);
               first = false;
             }
             return s + ")";
           })
      .def(py::pickle(
          [](const Record& r) { return py::make_tuple(r.kind, r.fields, r.aliases, r.record); },
          [](const py::tuple& t) {
            if (t.size() == 2)  // pickled before records kept their JSON
              return Record{t[0].cast<std::string>(), t[1].cast<py::dict>(), py::dict(), "null"};
            if (t.size() != 4) throw std::runtime_error("Record: bad pickle state");
            return Record{t[0].cast<std::string>(), t[1].cast<py::dict>(), t[2].cast<py::dict>(),
                          t[3].cast<std::string>()};
          }));
}

}  // namespace twoview::python
