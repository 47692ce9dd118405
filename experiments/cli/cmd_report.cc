// `twoview report`: summary tables of study results (experiments/reports/report_table.h).
#include <algorithm>
#include <iostream>

#include "experiments/cli/command.h"
#include "experiments/io/pose_json.h"
#include "experiments/reports/report_table.h"
#include "experiments/reports/report_trajectory.h"
#include "experiments/reports/reported_rows.h"

namespace twoview::cli {
namespace {

struct Args {
  std::vector<std::string> inputs, methods, reported;
  ReportOptions options;
  std::string output = "-";
  bool columns_given = false;
};

int Run(const Args& a) {
  if (a.inputs.empty() && a.reported.empty())
    throw std::invalid_argument("give results files, --reported tables, or both");
  int duplicates = 0;
  auto lines =
      a.inputs.empty() ? std::vector<nlohmann::json>() : ReadResultLines(a.inputs, &duplicates);
  if (!a.methods.empty() && !lines.empty()) lines = SelectMethods(lines, a.methods);
  if (!a.inputs.empty() && lines.empty())
    throw std::invalid_argument("no result lines in the given results files");
  if (duplicates > 0)
    std::cerr << "twoview report: " << duplicates
              << " repeated (dataset, pair, method) lines ignored\n";
  ReportOptions options = a.options;
  std::vector<GroupSummary> groups;
  std::vector<std::string> reported_columns;
  for (const std::string& spec : a.reported) {
    const ReportedTable table = ReadReportedTable(spec);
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
                 "fields: dataset, method, status, params.<name> (comma-separated)")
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
