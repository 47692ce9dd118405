// Progress of a study on stderr: a bar with ETA redrawn in place on a terminal, plain lines
// (every few percent or every 30 s) otherwise, e.g. in a Slurm log.
#pragma once

#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>

namespace twoview {

class StudyProgress {
 public:
  // `total` jobs to run now; `skipped` were already in the results (resume).
  StudyProgress(int total, int skipped, FILE* stream = stderr);
  // Called once per finished job; `ok` tells whether the pose status was "ok".
  void JobDone(bool ok);
  void Finish();
  // "1h02m", "3m05s", "12s".
  static std::string FormatDuration(double seconds);

 private:
  void Draw(bool final_line);

  int total_, skipped_, done_ = 0, failed_ = 0;
  FILE* stream_;
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_print_;
  int last_percent_printed_ = -1, last_done_printed_ = 0;
  std::mutex mutex_;
};

}  // namespace twoview
