// Summary tables of study results (results.jsonl): per group median rotation / translation
// error, pose AUC@5/10/20 (SuperGlue; failures count as infinite error), failure count and
// median time, as Markdown, LaTeX (booktabs, best value in bold) or CSV. Depth lines (a
// `depth_metrics` object, experiments/studies/study_depth.h) give per-group means of the depth
// metrics over the evaluated pairs; their pose columns stay empty. Statistics carry a bootstrap
// interval over the group's pairs (report_intervals.h); paired comparisons of methods are in
// report_compare.h.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/reports/statistics.h"

namespace twoview {

// Reads result lines from files ("-" = stdin). Blank lines are skipped; a malformed line
// throws std::invalid_argument naming file and line. A (dataset, pair, method) key seen
// twice keeps its first line; `duplicates` (when given) counts the others.
std::vector<nlohmann::json> ReadResultLines(const std::vector<std::string>& paths,
                                            int* duplicates = nullptr);

// Keeps the lines of the listed methods and orders them as listed (method_index = position),
// e.g. to build one table from results of several studies. Throws naming a listed method
// that has no line.
std::vector<nlohmann::json> SelectMethods(const std::vector<nlohmann::json>& lines,
                                          const std::vector<std::string>& methods);

// Like ReadResultLines, for a report: a file (or stdin) without a result line, an empty file
// or one of blank lines only, throws InputError naming it ("results file a.jsonl: no result
// lines").
std::vector<nlohmann::json> ReadReportLines(const std::vector<std::string>& paths,
                                            int* duplicates = nullptr);

// Value of a group-by field of a result line: a top-level field ("dataset", "method",
// "status") or a method parameter ("params.mask"); "-" when absent. "gap" (unless the line has
// such a field) is frame1 - frame0 of a sequence pair, "-" without frames.
std::string GroupField(const nlohmann::json& line, const std::string& field);

// The group-by fields the lines have: dataset, method, status, gap (when a line has frame0 and
// frame1), the other top-level fields with a scalar value, params.<name> of every parameter.
std::vector<std::string> KnownGroupFields(const std::vector<nlohmann::json>& lines);
// Throws InputError(option, "unknown field 'x' (did you mean 'y'?; known: ...)") for a field
// that is neither in KnownGroupFields(lines) nor in `also_known` (a published table's columns).
void CheckGroupBy(const std::vector<nlohmann::json>& lines,
                  const std::vector<std::string>& group_by,
                  const std::vector<std::string>& also_known = {},
                  const std::string& option = "--group-by");

struct GroupSummary {
  std::vector<std::string> key;  // one value per group-by field
  int num_pairs = 0;
  int num_failures = 0;                   // status other than "ok" (or no pose error)
  double median_rotation_deg = 0;         // failures count as +inf
  double median_translation_deg = 0;      // failures count as +inf
  double mean_rotation_deg = 0;           // DeMoN's statistic; failures count as 180 deg
  double mean_translation_deg = 0;        // failures count as 180 deg
  double auc5 = 0, auc10 = 0, auc20 = 0;  // in [0, 1]
  double median_time_ms = 0;
  // Depth lines: mean over the evaluated pairs of abs_rel, sq_rel, rmse, rmse_log, a1, a2,
  // a3, coverage, bad_1..3, d1_all (eval-depth's keys, when present); empty without depth lines.
  std::map<std::string, double> depth_mean;
  // Values by column id that override the computed ones: VO errors (report_trajectory.h) and
  // the numbers of a published row.
  std::map<std::string, double> values;
  bool reported = false;  // a published row (reported_rows.h): only `values`, marked "reported"
  // The per-pair values behind the statistics, for their intervals (report_intervals.h), in
  // (dataset, pair, method) order so that a bootstrap does not depend on the order of the
  // lines: pose errors of every pose line (+inf for a failure) and, per depth_metrics key, the
  // values of the evaluated pairs.
  std::vector<double> rotation_errors, translation_errors, pose_errors;
  std::map<std::string, std::vector<double>> depth_values;
};

// Groups lines by the fields. Groups are ordered field by field: "dataset" and "method" by
// the study's order (the lines' dataset_index / method_index), other fields by text, so the
// table does not depend on the order in which workers finished.
std::vector<GroupSummary> SummarizeResults(const std::vector<nlohmann::json>& lines,
                                           const std::vector<std::string>& group_by);

// Columns (experiments/reports/report_columns.h): rot, trans (medians), rotmean, transmean
// (means), auc5, auc10, auc20, fail, time, n; for depth absrel, sqrel, rmse, rmselog, a1, a2,
// a3, cover, bad1, bad2, bad3 (|disparity error| > N px), d1 (KITTI D1-all), l1inv, scinv,
// l1rel (DeMoN's, at unit baseline); for sequences terr, rerr (KITTI devkit, chained pairs).
// When a row is published (reported), a "source" column says reported / measured.
std::vector<std::string> DefaultReportColumns();
std::vector<std::string>
DefaultDepthReportColumns();  // absrel, sqrel, rmse, rmselog, a1, cover, fail, time
// True when every line is a depth job (its params carry a `depth` method).
bool AllDepthResults(const std::vector<nlohmann::json>& lines);
struct ReportOptions {
  std::string format = "md";  // md | latex | csv
  std::vector<std::string> group_by = {"dataset", "method"};
  std::vector<std::string> columns = DefaultReportColumns();
  // LaTeX: "wide" puts one column block per dataset (the paper's layout) when "dataset" is a
  // group-by field; "long" gives one row per group.
  std::string layout = "wide";
  std::string caption;
  // Intervals of rot, trans, rotmean, transmean, auc5/10/20 and the depth means in brackets,
  // "76.50 [68.10, 84.00]" (CSV: <column>_lo, <column>_hi after the other columns), from a
  // bootstrap over each group's pairs (report_intervals.h); ci_percent 0: none.
  BootstrapSpec intervals;
};
// Throws std::invalid_argument for an unknown format, column or layout, or a bad bootstrap.
std::string FormatReport(const std::vector<GroupSummary>& groups, const ReportOptions& options);

}  // namespace twoview
