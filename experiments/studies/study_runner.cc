#include "experiments/studies/study_runner.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <mutex>
#include <thread>

#include <opencv2/core.hpp>

#include "experiments/datasets/options_reader.h"
#include "experiments/io/pose_json.h"
#include "experiments/studies/results_lock.h"
#include "experiments/studies/study_depth.h"
#include "experiments/studies/study_output.h"
#include "experiments/studies/study_progress.h"
#include "geometry/pose/estimate_relative_pose.h"
#include "geometry/synthetic/synthetic_scene.h"
#include "geometry/util/timer.h"

namespace twoview {
namespace {

int DatasetMaxSize(const nlohmann::json& entry) {
  if (!entry.contains("max_size")) return 0;
  const double v = datasets::JsonNumber(entry["max_size"], "dataset option 'max_size'");
  if (!(v >= 0 && v <= 1e6 && v == std::floor(v)))  // converted to int: range first
    throw std::invalid_argument(
        "dataset option 'max_size': must be an integer in 0..1000000, got " + std::to_string(v));
  return static_cast<int>(v);
}

// Pipeline output fields copied into the result line (its "method" object becomes
// "resolved", since "method" is the study's method name here).
void CopyPipelineJson(const nlohmann::json& from, nlohmann::json* to) {
  for (const auto& [k, v] : from.items()) {
    if (k == "method")
      (*to)["resolved"] = v;
    else if (k != "estimator")
      (*to)[k] = v;
  }
}

}  // namespace

std::vector<StudyJob> BuildStudyJobs(const StudyConfig& config,
                                     const std::vector<std::vector<DatasetPair>>& pairs,
                                     std::string* skipped_note) {
  std::vector<StudyJob> jobs;
  int no_intrinsics = 0, synthetic_baseline = 0, no_depth_gt = 0;
  for (size_t d = 0; d < pairs.size(); ++d) {
    const int dataset_max_size = DatasetMaxSize(config.datasets[d]);
    for (const DatasetPair& pair : pairs[d]) {
      if (!pair.intrinsics_known) {
        no_intrinsics += static_cast<int>(config.methods.size());
        continue;
      }
      for (const StudyMethod& m : config.methods) {
        if (pair.synthetic && !m.options.baseline.empty()) {
          ++synthetic_baseline;
          continue;
        }
        if (m.is_depth && !HasDepthGroundTruth(pair)) {
          ++no_depth_gt;
          continue;
        }
        StudyJob job;
        job.dataset_index = static_cast<int>(d);
        job.pair = &pair;
        job.method = &m;
        job.max_size = m.max_size_set ? m.options.max_size : dataset_max_size;
        jobs.push_back(job);
      }
    }
  }
  if (skipped_note) {
    skipped_note->clear();
    if (no_intrinsics)
      *skipped_note +=
          std::to_string(no_intrinsics) + " jobs on pairs without intrinsics left out; ";
    if (synthetic_baseline)
      *skipped_note += std::to_string(synthetic_baseline) +
                       " jobs of baselines on synthetic pairs (no images) left out; ";
    if (no_depth_gt)
      *skipped_note += std::to_string(no_depth_gt) +
                       " jobs of depth methods on pairs without ground-truth depth left out; ";
  }
  return jobs;
}

std::pair<int, int> ParseShard(const std::string& text) {
  const auto slash = text.find('/');
  try {
    if (slash != std::string::npos) {
      size_t a = 0, b = 0;
      const int i = std::stoi(text.substr(0, slash), &a);
      const int n = std::stoi(text.substr(slash + 1), &b);
      if (a == slash && b == text.size() - slash - 1 && n >= 1 && i >= 1 && i <= n) return {i, n};
    }
  } catch (const std::exception&) {
  }
  throw std::invalid_argument("shard '" + text + "': expected i/N with 1 <= i <= N (e.g. 1/4)");
}

std::vector<StudyJob> ShardJobs(const std::vector<StudyJob>& jobs, int index, int count) {
  std::vector<StudyJob> out;
  for (size_t k = 0; k < jobs.size(); ++k)
    if (static_cast<int>(k % count) == index - 1) out.push_back(jobs[k]);
  return out;
}

nlohmann::json RunStudyJob(const StudyConfig& config, const StudyJob& job) {
  const DatasetPair& pair = *job.pair;
  const StudyMethod& method = *job.method;
  nlohmann::json line;
  line["study"] = config.name;
  line["dataset"] = pair.dataset;
  line["dataset_index"] = job.dataset_index;
  line["pair"] = pair.id;
  line["method"] = method.name;
  line["method_index"] = method.index;
  line["params"] = method.params;
  if (!pair.motion.empty()) line["motion"] = pair.motion;
  if (pair.frame0 >= 0) {
    // Sequence pairs: frames and times, so results can be chained into a trajectory.
    line["frame0"] = pair.frame0;
    line["frame1"] = pair.frame1;
    if (pair.stamp0 != 0 || pair.stamp1 != 0) {
      line["stamp0"] = pair.stamp0;
      line["stamp1"] = pair.stamp1;
    }
  }
  if (job.max_size != method.options.max_size) line["params"]["max_size"] = job.max_size;
  Stopwatch t0;
  try {
    if (method.is_depth) {
      RunDepthStudyJob(method, pair, job.max_size, &line);
      if (pair.cam1_from_cam0) line["gt_baseline"] = pair.gt_baseline;
    } else if (pair.synthetic) {
      const SyntheticScene scene = MakeSyntheticScene(*pair.synthetic);
      const PoseResult r = EstimateRelativePose(scene.camera0, scene.camera1, scene.matches,
                                                method.options.estimator);
      line.update(PoseResultToJson(r, scene.gt_cam1_from_cam0));
      line["gt_baseline"] = scene.gt_baseline;
    } else {
      PosePipelineInput input;
      input.image0_path = pair.image0;
      input.image1_path = pair.image1;
      input.camera0 = pair.camera0;
      input.camera1 = pair.camera1;
      input.gt_cam1_from_cam0 = pair.cam1_from_cam0;
      PosePipelineOptions options = method.options;
      options.max_size = job.max_size;
      const PosePipelineOutput out = RunPosePipeline(input, options);
      CopyPipelineJson(out.json, &line);
      if (pair.cam1_from_cam0) line["gt_baseline"] = pair.gt_baseline;
    }
  } catch (const std::exception& e) {
    line["status"] = "error";
    line["detail"] = e.what();
  }
  line["time_ms"] = t0.ElapsedMs();
  return line;
}

StudyRunSummary RunStudy(const StudyConfig& config, const StudyRunOptions& options) {
  if (options.jobs < 1) throw std::invalid_argument("jobs: must be at least 1");
  if (options.output.empty())
    throw std::invalid_argument("output: none given and the config has no 'output'");
  std::vector<std::vector<DatasetPair>> pairs;
  for (const nlohmann::json& entry : config.datasets) {
    pairs.push_back(LoadDataset(entry, config.base_dir));
    const std::string name = pairs.back().empty() ? "" : pairs.back().front().dataset;
    CheckImageFilesExist(pairs.back(), "dataset '" + name + "'");
  }
  std::string note;
  std::vector<StudyJob> jobs = BuildStudyJobs(config, pairs, &note);
  if (!options.shard.empty()) {
    const auto [i, n] = ParseShard(options.shard);
    jobs = ShardJobs(jobs, i, n);
  }
  StudyRunSummary summary;
  summary.total = static_cast<int>(jobs.size());
  // One writer per results file, held from reading the finished lines to the last append.
  std::unique_ptr<ResultsLock> lock;
  if (!options.dry_run) lock = std::make_unique<ResultsLock>(options.output);
  const auto done = ReadFinishedResults(options.output);
  std::vector<StudyJob> pending;
  for (const StudyJob& job : jobs) {
    const auto it = done.find(StudyResultKey(job.pair->dataset, job.pair->id, job.method->name));
    if (it == done.end()) {
      pending.push_back(job);
      continue;
    }
    nlohmann::json expected = job.method->params;
    expected["max_size"] = job.max_size;
    if (it->second != expected)
      throw std::invalid_argument(options.output + " holds results of method '" + job.method->name +
                                  "' with other parameters (" + it->second.dump() + " vs " +
                                  expected.dump() + "): use another `output` or rename the method");
    ++summary.skipped;
  }
  if (!note.empty()) std::cerr << "study: " << note << "\n";
  if (options.dry_run) {
    std::cerr << "study: " << summary.total << " jobs (" << summary.skipped << " done, "
              << pending.size() << " to run) over " << config.methods.size() << " methods\n";
    return summary;
  }
  ResultsAppender appender(options.output, options.fsync);
  // OpenCV's own thread pool would oversubscribe the cores when J workers run.
  const int previous_threads = cv::getNumThreads();
  if (options.jobs > 1) cv::setNumThreads(1);
  std::unique_ptr<StudyProgress> progress;
  if (options.progress)
    progress = std::make_unique<StudyProgress>(static_cast<int>(pending.size()), summary.skipped);
  std::atomic<size_t> next{0};
  std::atomic<int> not_ok{0}, errors{0};
  std::exception_ptr write_error;
  std::mutex error_mutex;
  auto worker = [&] {
    for (size_t k; (k = next.fetch_add(1)) < pending.size();) {
      const nlohmann::json line = RunStudyJob(config, pending[k]);
      const bool ok = line.value("status", "") == "ok";
      if (!ok) ++not_ok;
      if (line.value("status", "") == "error") ++errors;
      try {
        appender.Append(line);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!write_error) write_error = std::current_exception();
        next = pending.size();  // stop taking jobs
        return;
      }
      if (progress) progress->JobDone(ok);
    }
  };
  std::vector<std::thread> threads;
  const int workers = std::min<int>(options.jobs, std::max<size_t>(1, pending.size()));
  for (int w = 0; w < workers; ++w) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  if (options.jobs > 1) cv::setNumThreads(previous_threads);
  if (progress) progress->Finish();
  if (write_error) std::rethrow_exception(write_error);
  summary.ran = static_cast<int>(pending.size());
  summary.not_ok = not_ok;
  summary.errors = errors;
  return summary;
}

}  // namespace twoview
