// `twoview report`: summary tables of study results (experiments/reports/report_table.h).
#include <iostream>

#include "experiments/cli/command.h"
#include "experiments/io/pose_json.h"
#include "experiments/reports/report_table.h"

namespace twoview::cli {
namespace {

struct Args {
  std::vector<std::string> inputs, methods;
  ReportOptions options;
  std::string output = "-";
  bool columns_given = false;
};

int Run(const Args& a) {
  int duplicates = 0;
  auto lines = ReadResultLines(a.inputs, &duplicates);
  if (!a.methods.empty()) lines = SelectMethods(lines, a.methods);
  if (lines.empty()) throw std::invalid_argument("no result lines in the given results files");
  if (duplicates > 0)
    std::cerr << "twoview report: " << duplicates << " repeated (dataset, pair, method) lines ignored\n";
  ReportOptions options = a.options;
  if (!a.columns_given && AllDepthResults(lines)) options.columns = DefaultDepthReportColumns();
  const auto groups = SummarizeResults(lines, options.group_by);
  WriteFileAtomic(a.output, FormatReport(groups, options));
  return 0;
}

CommandRegistrar reg{
    "report", "Tables (Markdown, LaTeX booktabs, CSV) of study results: median errors, AUC, failures",
    [](CLI::App& app) -> std::function<int()> {
      auto a = std::make_shared<Args>();
      app.add_option("results", a->inputs, "results.jsonl files (shards are concatenated)")->required();
      app.add_option("--format", a->options.format, "md | latex | csv")
          ->check(CLI::IsMember({"md", "latex", "csv"}))
          ->capture_default_str();
      app.add_option("--group-by", a->options.group_by,
                     "fields: dataset, method, status, params.<name> (comma-separated)")
          ->delimiter(',')
          ->capture_default_str();
      app.add_option("--columns", a->options.columns,
                     "rot, trans, auc5, auc10, auc20, fail, time, n; depth: absrel, sqrel, rmse, rmselog, a1, a2, "
                     "a3, cover, bad1, bad2, bad3, d1, absrel_v (comma-separated; default for depth-only results: absrel,sqrel,rmse,rmselog,a1,cover,absrel_v,fail,time)")
          ->delimiter(',')
          ->capture_default_str();
      app.add_option("--layout", a->options.layout,
                     "LaTeX: wide (one column block per dataset, as the paper) | long")
          ->check(CLI::IsMember({"wide", "long"}))
          ->capture_default_str();
      app.add_option("--methods", a->methods,
                     "only these methods, in this order (comma-separated)")
          ->delimiter(',');
      app.add_option("--caption", a->options.caption, "LaTeX table caption");
      app.add_option("--output", a->output, "output file (default stdout)");
      CLI::App* sub = &app;
      return [a, sub] {
        a->columns_given = sub->count("--columns") > 0;
        return Run(*a);
      };
    }};

}  // namespace
}  // namespace twoview::cli
