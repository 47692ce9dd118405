// `twoview report`: summary tables of study results (experiments/reports/report_table.h).
#include <algorithm>
#include <iostream>

#include "experiments/cli/command.h"
#include "experiments/io/pose_json.h"
#include "experiments/reports/report_compare.h"
#include "experiments/reports/report_table.h"
#include "experiments/reports/report_trajectory.h"
#include "experiments/reports/reported_rows.h"
#include "geometry/util/input_error.h"

namespace twoview::cli {
namespace {

struct Args {
  std::vector<std::string> inputs, methods, reported, compare;
  std::string reference;
  ReportOptions options;
  CompareOptions compare_options;
  std::string output = "-";
  bool columns_given = false;
};

// --compare A,B | --compare all --reference NAME | --reference NAME: the paired comparison
// instead of the table.
std::string Comparison(const Args& a, const std::vector<nlohmann::json>& lines) {
  CompareOptions o = a.compare_options;
  o.bootstrap = a.options.intervals;
  const bool all = a.compare.size() == 1 && a.compare[0] == "all";
  if (!a.reported.empty())
    throw InputError("--compare/--reference", "compares measured results; drop --reported");
  if (!a.reference.empty()) {
    if (!a.compare.empty() && !all)
      throw InputError("--compare " + a.compare[0],
                       "with --reference NAME give --compare all (or no --compare)");
    return FormatComparisons(CompareWithReference(lines, a.reference, o), o, a.options.format,
                             true);
  }
  if (all) throw InputError("--compare all", "needs --reference NAME");
  if (a.compare.size() != 2)
    throw InputError("--compare",
                     "expected two method names, --compare A,B, or --compare all "
                     "--reference NAME");
  return FormatComparisons(CompareMethods(lines, a.compare[0], a.compare[1], o), o,
                           a.options.format, false);
}

int Run(const Args& a) {
  if (a.inputs.empty() && a.reported.empty())
    throw std::invalid_argument("give results files, --reported tables, or both");
  CheckBootstrapSpec(a.options.intervals);
  int duplicates = 0;
  auto lines =
      a.inputs.empty() ? std::vector<nlohmann::json>() : ReadReportLines(a.inputs, &duplicates);
  if (!a.methods.empty() && !lines.empty()) lines = SelectMethods(lines, a.methods);
  if (!a.inputs.empty() && lines.empty())
    throw std::invalid_argument("no result lines in the given results files");
  if (duplicates > 0)
    std::cerr << "twoview report: " << duplicates
              << " repeated (dataset, pair, method) lines ignored\n";
  if (!a.compare.empty() || !a.reference.empty()) {
    WriteFileAtomic(a.output, Comparison(a, lines));
    return 0;
  }
  ReportOptions options = a.options;
  std::vector<GroupSummary> groups;
  std::vector<std::string> reported_columns, reported_fields;
  for (const std::string& spec : a.reported) {
    const ReportedTable table = ReadReportedTable(spec);
    for (const ReportedRow& row : table.rows)
      for (const auto& kv : row.fields) reported_fields.push_back(kv.first);
    for (const std::string& c : table.metric_columns)
      if (std::find(reported_columns.begin(), reported_columns.end(), c) == reported_columns.end())
        reported_columns.push_back(c);
    for (GroupSummary& g : ReportedGroups(table, options.group_by)) groups.push_back(std::move(g));
  }
  // Without --columns: the published table's columns, else the defaults of the lines' kind.
  if (!a.columns_given) {
    if (!reported_columns.empty())
      options.columns = reported_columns;
    else if (AllDepthResults(lines))
      options.columns = DefaultDepthReportColumns();
  }
  CheckGroupBy(lines, options.group_by, reported_fields);
  if (!lines.empty()) {
    std::vector<GroupSummary> measured = SummarizeResults(lines, options.group_by);
    const auto& c = options.columns;
    if (std::find(c.begin(), c.end(), "terr") != c.end() ||
        std::find(c.begin(), c.end(), "rerr") != c.end())
      AddTrajectoryErrors(lines, options.group_by, &measured);
    for (GroupSummary& g : measured) groups.push_back(std::move(g));
  }
  WriteFileAtomic(a.output, FormatReport(groups, options));
  return 0;
}

std::function<int()> SetupReport(CLI::App& app) {
  auto a = std::make_shared<Args>();
  app.add_option("results", a->inputs, "results.jsonl files (shards are concatenated)");
  app.add_option("--reported", a->reported,
                 "published rows beside the measured ones: paper:kitti_depth | paper:demon | "
                 "paper:kitti_vo | "
                 "paper:pose_from_flow | paper:depth_scale | a CSV file (docs/paper/README.md)")
      ->delimiter(',');
  app.add_option("--format", a->options.format, "md | latex | csv")
      ->check(CLI::IsMember({"md", "latex", "csv"}))
      ->capture_default_str();
  app.add_option("--group-by", a->options.group_by,
                 "fields: dataset, method, status, gap (frame1 - frame0), another top-level field "
                 "of the lines, params.<name> (comma-separated)")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option(
         "--columns", a->options.columns,
         "rot, trans, rotmean, transmean, auc5, auc10, auc20, fail, time, n; depth: absrel, sqrel, "
         "rmse, "
         "rmselog, a1, a2, a3, cover, bad1, bad2, bad3, d1, absrel_v, l1inv, scinv, l1rel; VO: "
         "terr, rerr "
         "(comma-separated; default: the --reported table's columns, for depth-only results "
         "absrel,sqrel,rmse,rmselog,a1,cover,absrel_v,fail,time)")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--layout", a->options.layout,
                 "LaTeX: wide (one column block per dataset, as the paper) | long")
      ->check(CLI::IsMember({"wide", "long"}))
      ->capture_default_str();
  app.add_option("--methods", a->methods, "only these methods, in this order (comma-separated)")
      ->delimiter(',');
  app.add_option("--caption", a->options.caption, "LaTeX table caption");
  app.add_option("--ci", a->options.intervals.ci_percent,
                 "confidence level in % of the intervals in brackets (rot, trans, rotmean, "
                 "transmean, auc5/10/20, depth means; --compare: the AUC differences), from a "
                 "bootstrap over pairs; 0: no intervals")
      ->capture_default_str();
  app.add_option("--bootstrap", a->options.intervals.resamples, "bootstrap resamples")
      ->capture_default_str();
  app.add_option("--seed", a->options.intervals.seed, "seed of the bootstrap")
      ->capture_default_str();
  app.add_option("--compare", a->compare,
                 "A,B: paired comparison of two methods on their common pairs (per dataset: "
                 "wins/ties/losses, AUC differences with paired-bootstrap intervals, Wilcoxon "
                 "signed-rank p, verdict) instead of the table; all: every method against "
                 "--reference")
      ->delimiter(',');
  app.add_option("--reference", a->reference,
                 "compare every other method with this one (Holm-adjusted p-values)");
  app.add_option("--alpha", a->compare_options.alpha,
                 "significance level of the comparison's verdict")
      ->capture_default_str();
  app.add_option("--output", a->output, "output file (default stdout)");
  CLI::App* sub = &app;
  return [a, sub] {
    a->columns_given = sub->count("--columns") > 0;
    return Run(*a);
  };
}

TWOVIEW_REGISTER(
    Commands(),
    (CommandEntry{
        "report",
        "Tables (Markdown, LaTeX booktabs, CSV) of study results: median errors, AUC, failures",
        SetupReport}))

}  // namespace
}  // namespace twoview::cli
