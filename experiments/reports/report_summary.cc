// Grouping of result lines into summaries (medians, AUC, failures, depth means).
#include "experiments/reports/report_table.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <stdexcept>

#include "experiments/reports/report_columns.h"
#include "experiments/reports/result_errors.h"
#include "experiments/reports/statistics.h"
#include "geometry/metrics/pose_metrics.h"

namespace twoview {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Quantiles of the chi-square distribution with 5 degrees of freedom (the pose's tangent
// space): the 68.27 % (1 sigma) and 95 % bounds.
constexpr double kChiSquare5Dof68 = 5.8876;
constexpr double kChiSquare5Dof95 = 11.0705;

double NumberOr(const nlohmann::json& j, const char* key, double fallback) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : fallback;
}

// A field's text as a number, +inf when it is none ("-").
double NumberOrInf(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  return end != text.c_str() && *end == '\0' ? v : kInf;
}

using report::DepthKeys;

bool IsDepthLine(const nlohmann::json& line) { return GroupField(line, "params.depth") != "-"; }

// One group's values as the lines arrive.
struct Accumulator {
  std::vector<std::string> key;
  std::vector<std::pair<double, std::string>> order;  // per field: (study index, text)
  // Per pair: its (dataset, pair, method) key, to sort by, and its errors.
  std::vector<std::pair<std::string, LinePoseErrors>> pose;
  std::vector<double> time;
  // Of the ok pose lines with an uncertainty: the 1-sigma bounds, and the squared Mahalanobis
  // distance of the true pose error (5 dof) where the line has a ground truth.
  std::vector<double> sigma_rotation, sigma_translation, mahalanobis_sq;
  std::vector<double> noise_floor;  // errors.noise_floor_deg of the lines that have one
  int failures = 0, lines = 0;
  // depth_metrics key -> (pair key, value) of the evaluated pairs
  std::map<std::string, std::vector<std::pair<std::string, double>>> depth;
};

std::string PairKey(const nlohmann::json& line) {
  return GroupField(line, "dataset") + "\x1f" + GroupField(line, "pair") + "\x1f" +
         GroupField(line, "method");
}

// A group sorts by the study's order of its datasets and methods (their smallest index), then
// by text.
void UpdateOrder(const nlohmann::json& line, const std::vector<std::string>& group_by,
                 Accumulator* a) {
  const bool first = a->order.empty();
  for (size_t i = 0; i < group_by.size(); ++i) {
    double index = kInf;
    if (group_by[i] == "dataset") index = NumberOr(line, "dataset_index", kInf);
    if (group_by[i] == "method") index = NumberOr(line, "method_index", kInf);
    if (group_by[i] == "gap") index = NumberOrInf(a->key[i]);  // 2 before 10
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
    if (v != sub->end() && v->is_number())
      a->depth[key].emplace_back(PairKey(line), v->get<double>());
  }
}

// A pose line: its errors, or +inf for each when the pair failed.
void AddPoseLine(const nlohmann::json& line, Accumulator* a) {
  const LinePoseErrors e = PoseErrorsOf(line);
  if (e.failed) ++a->failures;
  a->pose.emplace_back(PairKey(line), e);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto errors = line.find("errors");
  if (errors != line.end() && errors->is_object()) {
    const double floor = NumberOr(*errors, "noise_floor_deg", nan);
    if (std::isfinite(floor)) a->noise_floor.push_back(floor);
  }
  const auto u = line.find("uncertainty");
  if (e.failed || u == line.end() || !u->is_object()) return;
  const double sr = NumberOr(*u, "sigma_rotation_deg", nan);
  const double st = NumberOr(*u, "sigma_translation_deg", nan);
  if (std::isfinite(sr)) a->sigma_rotation.push_back(sr);
  if (std::isfinite(st)) a->sigma_translation.push_back(st);
  if (errors != line.end() && errors->is_object()) {
    const double m = NumberOr(*errors, "pose_mahalanobis_sq", nan);
    if (!std::isnan(m)) a->mahalanobis_sq.push_back(m);
  }
}

// The percentage of squared Mahalanobis distances (5 dof) below the chi-square quantile of
// `quantile`; NaN without any.
double CoveragePercent(const std::vector<double>& d2, double quantile) {
  if (d2.empty()) return std::numeric_limits<double>::quiet_NaN();
  int inside = 0;
  for (double d : d2) inside += d <= quantile;
  return 100.0 * inside / d2.size();
}

GroupSummary Summarize(Accumulator a) {
  GroupSummary g;
  g.key = a.key;
  g.num_pairs = a.lines;
  g.num_failures = a.failures;
  std::sort(a.pose.begin(), a.pose.end(),
            [](const auto& x, const auto& y) { return x.first < y.first; });
  for (const auto& [k, e] : a.pose) {
    g.rotation_errors.push_back(e.rotation_deg);
    g.translation_errors.push_back(e.translation_deg);
    g.pose_errors.push_back(e.pose_deg);
  }
  g.median_rotation_deg = Median(g.rotation_errors);
  g.median_translation_deg = Median(g.translation_errors);
  g.mean_rotation_deg = MeanCappedAt(g.rotation_errors, 180);
  g.mean_translation_deg = MeanCappedAt(g.translation_errors, 180);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  g.auc5 = g.auc10 = g.auc20 = nan;  // no pose lines (depth only): empty cells
  if (!g.pose_errors.empty()) {
    const std::vector<double> auc = PoseAuc(g.pose_errors, {5.0, 10.0, 20.0});
    g.auc5 = auc[0];
    g.auc10 = auc[1];
    g.auc20 = auc[2];
  }
  for (auto& [key, v] : a.depth) {
    std::sort(v.begin(), v.end());
    std::vector<double>& values = g.depth_values[key];
    for (const auto& kv : v) values.push_back(kv.second);
    double sum = 0;
    for (double x : values) sum += x;
    g.depth_mean[key] = sum / values.size();
  }
  g.median_time_ms = Median(a.time);
  if (!a.noise_floor.empty()) g.values["floor"] = Median(a.noise_floor);
  if (!a.sigma_rotation.empty()) g.values["sigR"] = Median(a.sigma_rotation);
  if (!a.sigma_translation.empty()) g.values["sigt"] = Median(a.sigma_translation);
  if (!a.mahalanobis_sq.empty()) {
    g.values["in68"] = CoveragePercent(a.mahalanobis_sq, kChiSquare5Dof68);
    g.values["in95"] = CoveragePercent(a.mahalanobis_sq, kChiSquare5Dof95);
  }
  return g;
}

}  // namespace

std::vector<GroupSummary> SummarizeResults(const std::vector<nlohmann::json>& lines,
                                           const std::vector<std::string>& group_by) {
  if (group_by.empty()) throw std::invalid_argument("group_by: needs at least one field");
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
  std::vector<Accumulator*> sorted;
  for (auto& [k, a] : acc) sorted.push_back(&a);
  std::sort(sorted.begin(), sorted.end(),
            [](const Accumulator* x, const Accumulator* y) { return x->order < y->order; });
  std::vector<GroupSummary> out;
  for (Accumulator* a : sorted) out.push_back(Summarize(std::move(*a)));
  return out;
}

bool AllDepthResults(const std::vector<nlohmann::json>& lines) {
  if (lines.empty()) return false;
  for (const auto& line : lines)
    if (!IsDepthLine(line)) return false;
  return true;
}

}  // namespace twoview
