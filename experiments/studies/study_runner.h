// The study runner: every (dataset pair, method) of a config is one job; J worker threads
// run them and append one JSON line each to the results file; finished keys are skipped
// (resume); --shard i/N keeps a deterministic, disjoint slice of the job list.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/datasets/dataset.h"
#include "experiments/studies/study_config.h"

namespace twoview {

struct StudyJob {
  int dataset_index = 0;
  const DatasetPair* pair = nullptr;
  const StudyMethod* method = nullptr;
  int max_size = 0;  // effective (method's, else the dataset's)
};

// Jobs in a fixed order: dataset, pair, method. Pairs without known intrinsics and
// (synthetic pair, baseline method) combinations are left out; `skipped_note` (when given)
// says how many and why.
std::vector<StudyJob> BuildStudyJobs(const StudyConfig& config,
                                     const std::vector<std::vector<DatasetPair>>& pairs,
                                     std::string* skipped_note = nullptr);

// "i/N" with 1 <= i <= N; throws std::invalid_argument otherwise.
std::pair<int, int> ParseShard(const std::string& text);
// Jobs k with k mod N == i - 1 (round-robin, so every shard gets a mix of methods).
std::vector<StudyJob> ShardJobs(const std::vector<StudyJob>& jobs, int index, int count);

// Runs one job and returns its result line. Never throws for a failing pair: an exception
// (unreadable image, ...) becomes status "error" with the message in "detail".
nlohmann::json RunStudyJob(const StudyConfig& config, const StudyJob& job);

struct StudyRunOptions {
  int jobs = 1;        // worker threads
  std::string shard;   // "i/N" or empty
  std::string output;  // results file (appended)
  bool fsync = false;
  bool dry_run = false;  // print the job counts only
  bool progress = true;
};

struct StudyRunSummary {
  int total = 0, skipped = 0, ran = 0, not_ok = 0, errors = 0;
};

// Loads the datasets, builds and shards the jobs, skips finished keys (a finished key whose
// params differ from the config's throws: the config changed under the same method name),
// runs the rest. Throws std::invalid_argument on a bad config or dataset.
StudyRunSummary RunStudy(const StudyConfig& config, const StudyRunOptions& options);

}  // namespace twoview
