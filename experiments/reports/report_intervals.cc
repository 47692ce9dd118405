#include "experiments/reports/report_intervals.h"

#include <cstdio>

#include "experiments/reports/report_columns.h"
#include "geometry/metrics/pose_metrics.h"

namespace twoview {
namespace {

bool IsPoseColumn(const std::string& id) {
  return id == "rot" || id == "trans" || id == "rotmean" || id == "transmean" || id == "auc5" ||
         id == "auc10" || id == "auc20";
}

std::vector<double> Pick(const std::vector<double>& v, const std::vector<size_t>& indices) {
  std::vector<double> out;
  out.reserve(indices.size());
  for (size_t i : indices) out.push_back(v[i]);
  return out;
}

// The pose statistics of `columns` on one resample of the group's pose lines.
std::vector<double> PoseStatistics(const GroupSummary& g, const std::vector<std::string>& columns,
                                   const std::vector<size_t>& idx) {
  std::vector<double> rot, trans, auc;
  std::vector<double> out;
  for (const std::string& c : columns) {
    if ((c == "rot" || c == "rotmean") && rot.empty()) rot = Pick(g.rotation_errors, idx);
    if ((c == "trans" || c == "transmean") && trans.empty())
      trans = Pick(g.translation_errors, idx);
    if (c.rfind("auc", 0) == 0 && auc.empty())
      auc = PoseAuc(Pick(g.pose_errors, idx), {5.0, 10.0, 20.0});
    if (c == "rot") out.push_back(Median(rot));
    if (c == "trans") out.push_back(Median(trans));
    if (c == "rotmean") out.push_back(MeanCappedAt(rot, 180));
    if (c == "transmean") out.push_back(MeanCappedAt(trans, 180));
    if (c == "auc5") out.push_back(100 * auc[0]);
    if (c == "auc10") out.push_back(100 * auc[1]);
    if (c == "auc20") out.push_back(100 * auc[2]);
  }
  return out;
}

double Mean(const std::vector<double>& v, const std::vector<size_t>& idx) {
  double sum = 0;
  for (size_t i : idx) sum += v[i];
  return sum / idx.size();
}

}  // namespace

bool HasInterval(const std::string& id) {
  return IsPoseColumn(id) || report::DepthKeys().count(id) > 0;
}

std::vector<std::map<std::string, Interval>> GroupIntervals(const std::vector<GroupSummary>& groups,
                                                            const std::vector<std::string>& columns,
                                                            const BootstrapSpec& spec) {
  std::vector<std::map<std::string, Interval>> out(groups.size());
  if (spec.ci_percent <= 0) return out;
  std::vector<std::string> pose_columns;
  for (const std::string& c : columns)
    if (IsPoseColumn(c)) pose_columns.push_back(c);
  for (size_t i = 0; i < groups.size(); ++i) {
    const GroupSummary& g = groups[i];
    if (g.reported) continue;
    if (!pose_columns.empty() && !g.pose_errors.empty()) {
      const std::vector<Interval> iv = BootstrapIntervals(
          g.pose_errors.size(), spec,
          [&](const std::vector<size_t>& idx) { return PoseStatistics(g, pose_columns, idx); });
      for (size_t k = 0; k < pose_columns.size(); ++k) out[i][pose_columns[k]] = iv[k];
    }
    for (const std::string& c : columns) {
      const auto key = report::DepthKeys().find(c);
      if (key == report::DepthKeys().end()) continue;
      const auto values = g.depth_values.find(key->second);
      if (values == g.depth_values.end() || values->second.empty()) continue;
      const std::vector<double>& v = values->second;
      out[i][c] = BootstrapIntervals(v.size(), spec, [&](const std::vector<size_t>& idx) {
                    return std::vector<double>{Mean(v, idx)};
                  }).front();
    }
  }
  return out;
}

std::string IntervalNote(const BootstrapSpec& spec, const std::string& format) {
  char ci[32];
  std::snprintf(ci, sizeof(ci), "%g", spec.ci_percent);
  const std::string percent =
      format == "latex" ? std::string(ci) + "\\,\\%" : std::string(ci) + " %";
  return "Brackets: " + percent + " percentile bootstrap interval over the pairs of each row (" +
         std::to_string(spec.resamples) + " resamples, seed " + std::to_string(spec.seed) +
         "); a failure counts as an infinite error.";
}

}  // namespace twoview
