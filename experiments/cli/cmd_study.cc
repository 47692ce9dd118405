// `twoview study`: runs a study config (experiments/studies/study_config.h) over its datasets.
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "experiments/cli/command.h"
#include "experiments/studies/study_runner.h"

namespace twoview::cli {
namespace {

struct Args {
  std::string config, shard, output, data_root;
  int jobs = 1;
  bool fsync = false, dry_run = false, quiet = false;
};

int Run(const Args& a) {
  // ${TWOVIEW_DATA} in dataset paths (experiments/datasets/path_variables.h).
  if (!a.data_root.empty())
    setenv("TWOVIEW_DATA", std::filesystem::absolute(a.data_root).c_str(), 1);
  const StudyConfig config = LoadStudyConfig(a.config);
  StudyRunOptions o;
  o.jobs = a.jobs;
  o.shard = a.shard;
  o.fsync = a.fsync;
  o.dry_run = a.dry_run;
  o.progress = !a.quiet;
  o.output = a.output;
  if (o.output.empty()) {
    // Config's output, else <config stem>.results.jsonl beside the config; shards get their
    // own file unless --output names one.
    std::string base = config.output;
    if (base.empty())
      base = (std::filesystem::path(config.base_dir) /
              (std::filesystem::path(a.config).stem().string() + ".results.jsonl"))
                 .string();
    if (!a.shard.empty()) {
      const auto [i, n] = ParseShard(a.shard);
      const std::filesystem::path p(base);
      base = (p.parent_path() / (p.stem().string() + ".shard-" + std::to_string(i) + "-of-" +
                                 std::to_string(n) + p.extension().string()))
                 .string();
    }
    o.output = base;
  }
  const StudyRunSummary s = RunStudy(config, o);
  if (!a.dry_run) {
    std::cerr << "study: " << s.ran << " jobs run (" << s.not_ok << " not ok, " << s.errors
              << " errors), " << s.skipped << " already done; results in " << o.output << "\n";
  }
  return 0;
}

std::function<int()> SetupStudy(CLI::App& app) {
  auto a = std::make_shared<Args>();
  app.add_option("--config", a->config, "study config (YAML or JSON)")->required();
  app.add_option("--jobs,-j", a->jobs, "worker threads")->capture_default_str();
  app.add_option("--shard", a->shard, "run the i-th of N disjoint slices, i/N with 1 <= i <= N");
  app.add_option("--output,-o", a->output,
                 "results file, appended and resumed (default: the config's output)");
  app.add_option("--data-root", a->data_root,
                 "sets ${TWOVIEW_DATA} in dataset paths (docs/studies/paper/)");
  app.add_flag("--fsync", a->fsync, "fsync after every result line");
  app.add_flag("--dry-run", a->dry_run, "print the number of jobs and exit");
  app.add_flag("--quiet", a->quiet, "no progress output");
  std::string types = "Dataset types (options):";
  for (const std::string& t : DatasetTypes()) types += "\n  " + t;
  app.footer(types + "\nConfig format: docs/experiments.md");
  return [a] { return Run(*a); };
}

TWOVIEW_REGISTER(
    Commands(),
    (CommandEntry{
        "study", "Run a study config: datasets x methods grid, resumable, shardable, JSONL results",
        SetupStudy}))

}  // namespace
}  // namespace twoview::cli
