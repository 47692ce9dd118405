#include "experiments/io/result_line.h"

#include <cmath>
#include <sstream>

#include "experiments/io/json_input.h"
#include "geometry/util/input_error.h"

namespace twoview {
namespace {

std::string Short(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

[[noreturn]] void Bad(const std::string& where, const std::string& why) {
  throw InputError(where, why);
}

void CheckNumber(const nlohmann::json& j, const char* key, double lo, double hi, bool null_ok,
                 const std::string& where, const std::string& parent = "") {
  const auto it = j.find(key);
  if (it == j.end() || (null_ok && it->is_null())) return;
  const std::string name = "\"" + parent + key + "\"";
  if (!it->is_number()) Bad(where, name + " must be a number");
  const double v = it->get<double>();
  if (!(v >= lo && v <= hi))
    Bad(where, name + " must be in [" + Short(lo) + ", " + Short(hi) + "], got " + it->dump());
}

void CheckIndex(const nlohmann::json& j, const char* key, const std::string& where) {
  const auto it = j.find(key);
  if (it == j.end()) return;
  if (!it->is_number_integer() || it->get<int64_t>() < 0 || it->get<int64_t>() > (int64_t{1} << 31))
    Bad(where, std::string("\"") + key + "\" must be a non-negative integer");
}

}  // namespace

void ValidateResultLine(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) Bad(where, "a result line must be a JSON object");
  for (const char* key : {"dataset", "pair", "method"}) {
    const auto it = j.find(key);
    if (it == j.end()) Bad(where, "a result line needs \"dataset\", \"pair\" and \"method\"");
    if (!it->is_string()) Bad(where, std::string("\"") + key + "\" must be a string");
  }
  if (j.contains("status") && !j["status"].is_string()) Bad(where, "\"status\" must be a string");
  if (j.contains("params") && !j["params"].is_object()) Bad(where, "\"params\" must be an object");
  for (const char* key : {"dataset_index", "method_index", "frame0", "frame1"})
    CheckIndex(j, key, where);
  constexpr double kHuge = 1e300;
  CheckNumber(j, "time_ms", 0, kHuge, false, where);
  CheckNumber(j, "gt_baseline", 0, kHuge, false, where);
  if (j.contains("errors")) {
    const auto& e = j["errors"];
    if (!e.is_object()) Bad(where, "\"errors\" must be an object");
    for (const char* key : {"rotation_deg", "translation_deg", "pose_deg"})
      CheckNumber(e, key, 0, 180, false, where, "errors.");
  }
  if (j.contains("depth_metrics")) {
    const auto& d = j["depth_metrics"];
    if (!d.is_object()) Bad(where, "\"depth_metrics\" must be an object");
    for (const auto& [key, value] : d.items()) {
      const bool fraction = key == "a1" || key == "a2" || key == "a3" || key == "coverage" ||
                            key == "d1_all" || key.rfind("bad_", 0) == 0;
      const bool used =
          fraction || key == "abs_rel" || key == "sq_rel" || key == "rmse" || key == "rmse_log";
      if (used)
        CheckNumber(d, key.c_str(), 0, fraction ? 1.0 : kHuge, true, where, "depth_metrics.");
    }
  }
}

nlohmann::json ParseResultLine(const std::string& text, const std::string& where) {
  nlohmann::json j = ParseJsonBounded(text, where);
  ValidateResultLine(j, where);
  return j;
}

}  // namespace twoview
