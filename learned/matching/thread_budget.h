// One thread budget for the process: OpenCV's pool (cv::setNumThreads) is set to it for the
// lifetime of the guard and restored afterwards, and the matching stage schedules its own
// concurrent work (learned/matching/compute_matches.h) within the same budget.
#pragma once

namespace twoview {

// threads > 0: OpenCV's pool gets `threads` until the guard ends. threads == 0: the process's
// current setting is kept (the cores by default; 1 inside `twoview study --jobs N`, N > 1).
// Throws std::invalid_argument "threads: must be >= 0" for a negative value.
class ScopedThreadBudget {
 public:
  explicit ScopedThreadBudget(int threads);
  ~ScopedThreadBudget();
  ScopedThreadBudget(const ScopedThreadBudget&) = delete;
  ScopedThreadBudget& operator=(const ScopedThreadBudget&) = delete;
  int threads() const { return threads_; }  // the budget in force (>= 1)

 private:
  int previous_ = -1;
  int threads_ = 1;
};

// The budget in force: cv::getNumThreads(), at least 1.
int CurrentThreadBudget();

}  // namespace twoview
