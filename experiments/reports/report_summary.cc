// Grouping of result lines into summaries (medians, AUC, failures, depth means).
#include "experiments/reports/report_table.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include "experiments/reports/report_columns.h"
#include "geometry/metrics/pose_metrics.h"

namespace twoview {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double Median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  if (n % 2) return v[n / 2];
  // Mean of the middle two; inf when either is inf (more than half the pairs failed).
  if (std::isinf(v[n / 2 - 1]) || std::isinf(v[n / 2])) return kInf;
  return 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double NumberOr(const nlohmann::json& j, const char* key, double fallback) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : fallback;
}

using report::DepthKeys;

bool IsDepthLine(const nlohmann::json& line) { return GroupField(line, "params.depth") != "-"; }

// Mean of pose errors where a failure (+inf) counts as 180 deg, the largest possible error.
double MeanCappedAt180(const std::vector<double>& v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0;
  for (double x : v) sum += std::min(x, 180.0);
  return sum / v.size();
}

// One group's values as the lines arrive.
struct Accumulator {
  std::vector<std::string> key;
  std::vector<std::pair<double, std::string>> order;  // per field: (study index, text)
  std::vector<double> rot, trans, pose, time;
  int failures = 0, lines = 0;
  std::map<std::string, std::vector<double>> depth;  // depth_metrics key -> values
};

// A group sorts by the study's order of its datasets and methods (their smallest index), then
// by text.
void UpdateOrder(const nlohmann::json& line, const std::vector<std::string>& group_by,
                 Accumulator* a) {
  const bool first = a->order.empty();
  for (size_t i = 0; i < group_by.size(); ++i) {
    double index = kInf;
    if (group_by[i] == "dataset") index = NumberOr(line, "dataset_index", kInf);
    if (group_by[i] == "method") index = NumberOr(line, "method_index", kInf);
    if (first)
      a->order.emplace_back(index, a->key[i]);
    else
      a->order[i].first = std::min(a->order[i].first, index);
  }
}

void AddDepthLine(const nlohmann::json& line, Accumulator* a) {
  const auto dm = line.find("depth_metrics");
  if (GroupField(line, "status") != "ok" || dm == line.end() || !dm->is_object()) {
    ++a->failures;
    return;
  }
  for (const auto& [id, key] : DepthKeys()) {
    const bool nested = key.rfind("valid_only.", 0) == 0;
    const nlohmann::json* sub = &*dm;
    if (nested) {
      const auto vo = dm->find("valid_only");
      if (vo == dm->end() || !vo->is_object()) continue;
      sub = &*vo;
    }
    const auto v = sub->find(nested ? key.substr(11) : key);
    if (v != sub->end() && v->is_number()) a->depth[key].push_back(v->get<double>());
  }
}

// A pose line: its errors, or +inf for each when the pair failed.
void AddPoseLine(const nlohmann::json& line, Accumulator* a) {
  const auto errors = line.find("errors");
  const bool ok = GroupField(line, "status") == "ok" && errors != line.end() && errors->is_object();
  if (!ok) {
    ++a->failures;
    a->rot.push_back(kInf);
    a->trans.push_back(kInf);
    a->pose.push_back(kInf);
    return;
  }
  const double r = NumberOr(*errors, "rotation_deg", kInf);
  const double t = NumberOr(*errors, "translation_deg", kInf);
  a->rot.push_back(r);
  a->trans.push_back(t);
  a->pose.push_back(NumberOr(*errors, "pose_deg", PoseErrorDeg(r, t)));
}

GroupSummary Summarize(const Accumulator& a) {
  GroupSummary g;
  g.key = a.key;
  g.num_pairs = a.lines;
  g.num_failures = a.failures;
  g.median_rotation_deg = Median(a.rot);
  g.median_translation_deg = Median(a.trans);
  g.mean_rotation_deg = MeanCappedAt180(a.rot);
  g.mean_translation_deg = MeanCappedAt180(a.trans);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  g.auc5 = g.auc10 = g.auc20 = nan;  // no pose lines (depth only): empty cells
  if (!a.pose.empty()) {
    const std::vector<double> auc = PoseAuc(a.pose, {5.0, 10.0, 20.0});
    g.auc5 = auc[0];
    g.auc10 = auc[1];
    g.auc20 = auc[2];
  }
  for (const auto& [key, v] : a.depth) {
    double sum = 0;
    for (double x : v) sum += x;
    g.depth_mean[key] = sum / v.size();
  }
  g.median_time_ms = Median(a.time);
  return g;
}

}  // namespace

std::vector<GroupSummary> SummarizeResults(const std::vector<nlohmann::json>& lines,
                                           const std::vector<std::string>& group_by) {
  if (group_by.empty()) throw std::invalid_argument("--group-by needs at least one field");
  std::map<std::string, Accumulator> acc;
  for (const nlohmann::json& line : lines) {
    std::vector<std::string> key;
    std::string joined;
    for (const std::string& f : group_by) {
      key.push_back(GroupField(line, f));
      joined += key.back() + "\x1f";
    }
    Accumulator& a = acc[joined];
    if (a.key.empty()) a.key = key;
    UpdateOrder(line, group_by, &a);
    ++a.lines;
    if (IsDepthLine(line))
      AddDepthLine(line, &a);
    else
      AddPoseLine(line, &a);
    const double t = NumberOr(line, "time_ms", std::numeric_limits<double>::quiet_NaN());
    if (!std::isnan(t)) a.time.push_back(t);
  }
  std::vector<const Accumulator*> sorted;
  for (const auto& [k, a] : acc) sorted.push_back(&a);
  std::sort(sorted.begin(), sorted.end(),
            [](const Accumulator* x, const Accumulator* y) { return x->order < y->order; });
  std::vector<GroupSummary> out;
  for (const Accumulator* a : sorted) out.push_back(Summarize(*a));
  return out;
}

bool AllDepthResults(const std::vector<nlohmann::json>& lines) {
  if (lines.empty()) return false;
  for (const auto& line : lines)
    if (!IsDepthLine(line)) return false;
  return true;
}

}  // namespace twoview
