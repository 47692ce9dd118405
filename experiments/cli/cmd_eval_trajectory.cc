// `twoview eval-trajectory`: KITTI devkit t_err / r_err and ATE RMSE of an estimated
// trajectory against the ground truth (geometry/trajectory/trajectory_metrics.h has the protocol).
#include <cmath>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "experiments/cli/command.h"
#include "experiments/cli/option_flags.h"
#include "experiments/cli/trajectory_stats.h"
#include "experiments/io/command_json.h"
#include "experiments/io/metric_records.h"
#include "experiments/io/pose_json.h"
#include "experiments/reports/report_table.h"
#include "experiments/studies/study_trajectory.h"
#include "geometry/trajectory/trajectory_metrics.h"
#include "geometry/util/file_write.h"
#include "geometry/util/input_error.h"

namespace twoview::cli {
namespace {

struct Args {
  std::string gt, est, format = "kitti", output = "-";
  std::vector<std::string> results;  // study results to chain instead of --est
  std::string dataset, method, write_est;
  TrajectoryEvalOptions options;
  std::unique_ptr<OptionFlags<TrajectoryEvalOptions>> flags;
  int rpe_delta = 1;
};

int Run(Args& a) {
  a.flags->Apply(&a.options);
  const TrajectoryEvalOptions& options = a.options;
  for (double l : options.segment_lengths)
    if (!(l > 0)) throw std::invalid_argument("--segment-lengths must be positive");
  if (!a.write_est.empty()) CheckOutputFile(a.write_est, "--write-est " + a.write_est);
  if (!a.output.empty() && a.output != "-") CheckOutputFile(a.output, "--output " + a.output);
  const Trajectory gt = ReadTrajectory(a.gt, a.format);
  if (a.est.empty() == a.results.empty())
    throw std::invalid_argument("give either --est or --results (with --dataset and --method)");
  Trajectory est;
  if (!a.est.empty()) {
    est = ReadTrajectory(a.est, a.format);
  } else {
    if (a.dataset.empty() || a.method.empty())
      throw std::invalid_argument("--results needs --dataset and --method");
    est = ChainStudyResults(ReadResultLines(a.results), a.dataset, a.method, a.format == "tum");
  }
  // Alignment and relative errors need two poses; name the file that has fewer.
  const std::string est_name = a.est.empty() ? "--results " + a.results.front() : "--est " + a.est;
  const std::vector<std::pair<const Trajectory*, std::string>> inputs = {{&gt, "--gt " + a.gt},
                                                                         {&est, est_name}};
  for (const auto& [t, name] : inputs) {
    if (t->size() < 2)
      throw InputError(name, "trajectory has " + std::to_string(t->size()) +
                                 (t->size() == 1 ? " pose" : " poses") + "; at least 2 are needed");
    if (t->repeated_stamps > 0)
      std::cerr << "twoview eval-trajectory: " << name << ": " << t->repeated_stamps
                << " repeated timestamp(s), the later line of each kept\n";
  }
  const TrajectoryErrors e = a.format == "kitti" ? EvaluateKittiTrajectory(gt, est, options)
                                                 : EvaluateTumTrajectory(gt, est, options);
  // alignment, the segment errors, ATE, num_matched, alignment_scale (Python's eval_trajectory).
  nlohmann::json j = TrajectoryErrorsToJson(e, options.alignment);
  j["format"] = a.format;
  j["num_gt"] = gt.size();
  j["num_est"] = est.size();
  j["repeated_stamps"] = {{"gt", gt.repeated_stamps}, {"est", est.repeated_stamps}};
  if (a.format == "tum") j["max_dt"] = options.max_dt;
  if (a.rpe_delta < 1) throw std::invalid_argument("--rpe-delta must be at least 1");
  // evo-style ATE and RPE statistics (trajectory_stats.h) next to the devkit's numbers.
  j.update(EvoStyleErrors(gt, est, AssociatedPoses(gt, est, a.format == "tum", options.max_dt),
                          options.alignment, a.rpe_delta));
  // Written only once the evaluation succeeded, so a failing run leaves no estimate behind.
  if (!a.write_est.empty())
    WriteFileAtomic(a.write_est,
                    a.format == "kitti" ? KittiTrajectoryText(est) : TumTrajectoryText(est));
  WriteCommandJson("eval-trajectory", a.output, j);
  return 0;
}

std::function<int()> SetupEvalTrajectory(CLI::App& app) {
  auto a = std::make_shared<Args>();
  app.add_option("--gt", a->gt, "ground-truth trajectory file")->required();
  app.add_option("--est", a->est, "estimated trajectory file");
  app.add_option("--results", a->results,
                 "study results (JSONL) whose consecutive pairs are chained, scaled by the GT "
                 "baseline of each pair");
  app.add_option("--dataset", a->dataset, "with --results: the sequence dataset's name");
  app.add_option("--method", a->method, "with --results: the method's name");
  app.add_option("--write-est", a->write_est, "write the (chained) estimate in --format");
  app.add_option("--format", a->format, "kitti (3x4 rows, optional frame index) | tum")
      ->check(CLI::IsMember({"kitti", "tum"}))
      ->capture_default_str();
  app.add_option("--segment-lengths", a->options.segment_lengths, "segment lengths in metres")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--rpe-delta", a->rpe_delta,
                 "RPE between associated poses this many frames apart (evo's --delta)")
      ->capture_default_str();
  app.add_option("--output", a->output, "JSON output file (default stdout)");
  a->flags = std::make_unique<OptionFlags<TrajectoryEvalOptions>>(
      app, TrajectoryEvalOptions::Table(), "Metrics");
  return [a] { return Run(*a); };
}

TWOVIEW_REGISTER(
    Commands(),
    (CommandEntry{
        "eval-trajectory",
        "KITTI odometry t_err/r_err and ATE RMSE of an estimated trajectory vs ground truth",
        SetupEvalTrajectory}))

}  // namespace
}  // namespace twoview::cli
