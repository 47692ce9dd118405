// Result records as Python values: the JSON record of a result (experiments/io/*) becomes the
// fields of a twoview.Record (or a PoseResult) key by key, arrays of numbers as numpy arrays
// and poses as twoview.Pose where the record's kind says so. The keys are the record's, so
// Python names a number as the CLI's JSON does (docs/schema/*.json, "x-python").
#include <cmath>
#include <deque>

#include "bindings.h"

namespace twoview::python {
namespace {

std::deque<RecordKind>& Kinds() {
  static std::deque<RecordKind> kinds;  // stable addresses
  return kinds;
}

[[noreturn]] void BadRecord(const RecordKind& kind, const std::string& key,
                            const std::string& why) {
  throw std::logic_error(kind.name + " record: \"" + key + "\" " + why);
}

double Number(const nlohmann::json& v, const RecordKind& kind, const std::string& key) {
  if (v.is_null()) return NAN;  // a value that was not finite
  if (!v.is_number()) BadRecord(kind, key, "holds a non-number");
  return v.get<double>();
}

py::object JsonVector(const nlohmann::json& v, const RecordKind& kind, const std::string& key) {
  if (!v.is_array()) BadRecord(kind, key, "is not an array");
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  double* p = a.mutable_data();
  for (const auto& x : v) *p++ = Number(x, kind, key);
  return std::move(a);
}

// Rows of equal length; `cols` when there is no row (an empty N x cols array).
py::object JsonMatrix(const nlohmann::json& v, int cols, const RecordKind& kind,
                      const std::string& key) {
  if (!v.is_array()) BadRecord(kind, key, "is not an array");
  const size_t n = v.empty() ? 0 : v[0].size();
  py::array_t<double> a({static_cast<py::ssize_t>(v.size()),
                         static_cast<py::ssize_t>(v.empty() ? cols : static_cast<int>(n))});
  double* p = a.mutable_data();
  for (const auto& row : v) {
    if (!row.is_array() || row.size() != n) BadRecord(kind, key, "has rows of unequal length");
    for (const auto& x : row) *p++ = Number(x, kind, key);
  }
  return std::move(a);
}

py::object JsonBools(const nlohmann::json& v, const RecordKind& kind, const std::string& key) {
  if (!v.is_array()) BadRecord(kind, key, "is not an array");
  py::array_t<bool> a(static_cast<py::ssize_t>(v.size()));
  bool* p = a.mutable_data();
  for (const auto& x : v) *p++ = x.get<bool>();
  return std::move(a);
}

py::object JsonPose(const nlohmann::json& v, const RecordKind& kind, const std::string& key) {
  if (v.is_null()) return py::none();
  RelativePose pose;
  const nlohmann::json &R = v.at("R"), &t = v.at("t");
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) pose.R(r, c) = Number(R.at(r).at(c), kind, key);
    pose.t[r] = Number(t.at(r), kind, key);
  }
  return PoseObject(pose);
}

py::object JsonPairs(const nlohmann::json& v) {
  py::list out;
  for (const auto& p : v) out.append(py::make_tuple(JsonToPython(p.at(0)), JsonToPython(p.at(1))));
  return std::move(out);
}

py::object Convert(const RecordKind& kind, const std::string& key, const nlohmann::json& v) {
  const auto it = kind.types.find(key);
  if (it == kind.types.end()) {
    if (kind.null_is_nan && v.is_null()) return py::float_(NAN);
    return JsonToPython(v);
  }
  if (v.is_null()) return py::none();
  switch (it->second) {
    case FieldType::kPose:
      return JsonPose(v, kind, key);
    case FieldType::kVector:
      return JsonVector(v, kind, key);
    case FieldType::kPoints:
      return JsonMatrix(v, 2, kind, key);
    case FieldType::kMatrix:
      return JsonMatrix(v, 0, kind, key);
    case FieldType::kBools:
      return JsonBools(v, kind, key);
    case FieldType::kPairs:
      return JsonPairs(v);
  }
  return JsonToPython(v);
}

}  // namespace

py::object JsonToPython(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(j.get<int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(j.get<uint64_t>());
    case nlohmann::json::value_t::number_float:
      return py::float_(j.get<double>());
    case nlohmann::json::value_t::string:
      return py::str(j.get_ref<const std::string&>());
    case nlohmann::json::value_t::array: {
      py::list out;
      for (const auto& v : j) out.append(JsonToPython(v));
      return std::move(out);
    }
    case nlohmann::json::value_t::object: {
      py::dict out;
      for (const auto& [k, v] : j.items()) out[py::str(k)] = JsonToPython(v);
      return std::move(out);
    }
    default:
      return py::none();
  }
}

const RecordKind& DeclareRecordKind(RecordKind kind) {
  for (const RecordKind& k : Kinds())
    if (k.name == kind.name) throw std::logic_error("record kind " + kind.name + " declared twice");
  Kinds().push_back(std::move(kind));
  return Kinds().back();
}

py::dict RecordFields(const RecordKind& kind, const nlohmann::json& record,
                      const py::dict& values) {
  if (!record.is_object()) throw std::logic_error(kind.name + " record: not a JSON object");
  py::dict fields;
  for (const auto& [key, v] : record.items()) fields[py::str(key)] = Convert(kind, key, v);
  // A default is the value itself (a NaN stays NaN, null is None).
  for (const auto& [key, v] : kind.defaults)
    if (!record.contains(key))
      fields[py::str(key)] = kind.types.count(key) ? Convert(kind, key, v) : JsonToPython(v);
  for (const auto& [k, v] : values) {
    const std::string key = py::cast<std::string>(k);
    const bool extra = std::find(kind.extras.begin(), kind.extras.end(), key) != kind.extras.end();
    // An undeclared attribute would be a Python name the schema does not know of.
    if (!extra && !record.contains(key)) BadRecord(kind, key, "is neither a key nor an extra");
    fields[k] = v;
  }
  return fields;
}

void WarnDeprecated(const std::string& kind, const std::string& old, const std::string& key) {
  const std::string message =
      kind + "." + old + " is deprecated: use ." + key + " (the key of the JSON result)";
  if (PyErr_WarnEx(PyExc_DeprecationWarning, message.c_str(), 1) < 0) throw py::error_already_set();
}

void RegisterRecordKinds(py::module_& m) {
  // The declared kinds, for the tests that hold them against docs/schema.
  m.def("_record_kinds", [] {
    py::dict out;
    for (const RecordKind& k : Kinds()) {
      py::dict d;
      d["schema"] = k.schema;
      d["extras"] = k.extras;
      d["aliases"] = k.aliases;
      py::dict defaults;
      for (const auto& [key, v] : k.defaults) defaults[py::str(key)] = JsonToPython(v);
      d["defaults"] = defaults;
      out[py::str(k.name)] = d;
    }
    return out;
  });
}

}  // namespace twoview::python
