#include "experiments/reports/result_errors.h"

#include <limits>

#include "experiments/reports/report_table.h"
#include "geometry/metrics/pose_metrics.h"

namespace twoview {
namespace {

double NumberOr(const nlohmann::json& j, const char* key, double fallback) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : fallback;
}

}  // namespace

LinePoseErrors PoseErrorsOf(const nlohmann::json& line) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  LinePoseErrors e;
  const auto errors = line.find("errors");
  if (GroupField(line, "status") != "ok" || errors == line.end() || !errors->is_object()) {
    e.failed = true;
    e.rotation_deg = e.translation_deg = e.pose_deg = kInf;
    return e;
  }
  e.rotation_deg = NumberOr(*errors, "rotation_deg", kInf);
  e.translation_deg = NumberOr(*errors, "translation_deg", kInf);
  e.pose_deg = NumberOr(*errors, "pose_deg", PoseErrorDeg(e.rotation_deg, e.translation_deg));
  return e;
}

}  // namespace twoview
